"""bi_conversions.clock.StampClock: a remote clock's offset found from stamps and arrival times."""
import pytest

from bi_conversions.clock import StampClock


def feed(clock, offset, delays, t0=100.0, period=1 / 30):
    """Messages stamped by a clock `offset` s ahead of ours, arriving `delays` s later."""
    notes = []
    for k, d in enumerate(delays):
        t_remote = t0 + k * period + offset
        note = clock.observe(t_remote, t0 + k * period + d)
        if note:
            notes.append(note)
    return notes


def test_synchronised_clocks_with_jittery_delay_are_not_flagged():
    c = StampClock("camera", tolerance=0.1, window=10)
    # most messages a millisecond late, some 80 ms (a loaded machine): still no offset
    notes = feed(c, 0.0, [0.001, 0.08, 0.002, 0.09] * 10)
    assert notes == [] and not c.skewed
    assert abs(c.offset) < 0.01
    assert c.remote_now(5.0) == 5.0


def test_a_clock_ahead_is_found_on_the_first_message():
    c = StampClock("camera", tolerance=0.1, window=10)
    notes = feed(c, 2.0, [0.001])
    assert c.skewed and len(notes) == 1
    assert "ahead of" in notes[0] and "1.999" in notes[0] and "chrony" in notes[0]
    assert c.offset == pytest.approx(1.999, abs=1e-6)
    # the age of a fresh stamp is its delay, not -2 s
    assert c.age(102.0, 100.0 + 0.01) == pytest.approx(0.009, abs=1e-6)


def test_a_clock_behind_needs_a_full_window_then_is_found():
    c = StampClock("camera", tolerance=0.1, window=10)
    assert feed(c, -2.0, [0.001] * 9) == [] and not c.skewed
    notes = feed(c, -2.0, [0.001] * 10, t0=200.0)
    assert c.skewed and "behind" in notes[0] and "that late" in notes[0]
    assert c.offset == pytest.approx(-2.001, abs=1e-6)
    # without the correction every stamp would look 2 s old; with it, its delay
    assert c.age(198.0, 200.001) == pytest.approx(0.0, abs=1e-6)


def test_back_within_tolerance_is_said_once():
    c = StampClock("camera", tolerance=0.1, window=5)
    feed(c, 1.0, [0.001] * 5)
    assert c.skewed
    notes = feed(c, 0.0, [0.001] * 5, t0=300.0)
    assert not c.skewed and len(notes) == 1 and "back within" in notes[0]


@pytest.mark.parametrize("kwargs", [{"tolerance": 0.0}, {"window": 0}])
def test_bad_settings_name_the_source(kwargs):
    with pytest.raises(ValueError, match="camera"):
        StampClock("camera", **kwargs)


def test_an_offset_that_moves_is_reported_again():
    c = StampClock("camera", tolerance=0.1, window=5)
    feed(c, -2.0, [0.001] * 5)
    assert c.skewed and c.offset < 0
    notes = feed(c, 2.0, [0.001] * 3, t0=300.0)      # now 2 s ahead: known at once
    assert len(notes) == 1 and "ahead of" in notes[0]
    assert feed(c, 2.0, [0.002] * 10, t0=400.0) == []   # the same offset: not repeated


@pytest.mark.parametrize("offset", [-2.0, 0.0, 2.0])
def test_safe_now_is_never_ahead_of_the_remote_clock_from_the_first_message(offset):
    """An expiry against safe_now comes late, never early: before the window is full (a clock
    behind not confirmed yet) too, and with jittery delays."""
    c = StampClock("camera", tolerance=0.1, window=10)
    assert c.safe_now(50.0) == 50.0
    delays = [0.004, 0.08, 0.002, 0.09, 0.03]
    for k, d in enumerate(delays):
        t_local = 100.0 + k / 30
        c.observe(t_local + offset, t_local + d)
        remote_then = t_local + d + offset          # the remote clock at the arrival
        assert c.safe_now(t_local + d) <= remote_then + 1e-9
        # and no later than the smallest delay seen so far behind it
        assert c.safe_now(t_local + d) >= remote_then - min(delays[:k + 1]) - 1e-9
    if offset < 0:
        assert not c.skewed                        # behind: not confirmed yet, still safe


def test_typical_offset_is_the_median_one_far_stamp_does_not_move_it():
    c = StampClock("s")
    assert c.typical_offset() == 0.0
    for k in range(9):
        c.observe(10.0 + k + 2.0, 10.0 + k + 0.001)       # 2 s ahead, 1 ms delay
    c.observe(4000.0, 19.0)                              # one stamp an hour ahead
    assert abs(c.typical_offset() - 1.999) < 1e-9
    assert c.offset > 3000                               # the minimum age is moved by it
