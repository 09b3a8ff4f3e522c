from bi_keypoints.sync import StampMatcher

MS = 10**6


def test_exact_pairs_in_either_arrival_order():
    m = StampMatcher(slop_ns=0)
    assert m.add("colour", 100 * MS, "c1") is None
    assert m.add("depth", 100 * MS, "d1") == (100 * MS, "c1", "d1")
    assert m.add("depth", 133 * MS, "d2") is None
    assert m.add("colour", 134 * MS, "c2") is None  # 1 ms apart: not exact
    assert m.add("colour", 166 * MS, "c3") is None
    assert m.add("depth", 166 * MS, "d3") == (166 * MS, "c3", "d3")
    assert m.pairs == 2 and m.dropped_unmatched == 2 and m.dropped_out_of_order == 0


def test_approximate_takes_closest_within_slop():
    m = StampMatcher(slop_ns=10 * MS)
    m.add("depth", 95 * MS, "d0")
    m.add("depth", 99 * MS, "d1")
    assert m.add("colour", 100 * MS, "c1") == (100 * MS, "c1", "d1")
    assert m.dropped_unmatched == 1  # d0 can never pair now
    assert m.add("colour", 133 * MS, "c2") is None
    assert m.add("depth", 150 * MS, "d2") is None  # 17 ms away
    assert m.add("colour", 152 * MS, "c3") == (152 * MS, "c3", "d2")


def test_out_of_order_and_duplicates_are_dropped_and_counted():
    m = StampMatcher(slop_ns=0)
    m.add("colour", 200 * MS, "c2")
    assert m.add("colour", 150 * MS, "c1") is None      # older than the newest colour
    assert m.add("colour", 200 * MS, "c2 again") is None
    assert m.dropped_out_of_order == 2
    assert m.add("depth", 200 * MS, "d2") == (200 * MS, "c2", "d2")
    assert m.add("depth", 150 * MS, "d1") is None
    assert m.dropped_out_of_order == 3


def test_queue_bound_and_reset_on_large_jump_back():
    m = StampMatcher(slop_ns=0, queue_size=3, reset_after_ns=2000 * MS)
    for k in range(5):
        m.add("colour", (10 + k) * 1000 * MS, k)
    assert m.dropped_unmatched == 2
    # a bag loops back 14 s: start afresh rather than drop everything from now on
    assert m.add("colour", 500 * MS, "c") is None and m.resets == 1
    assert m.add("depth", 500 * MS, "d") == (500 * MS, "c", "d")
    assert m.dropped_out_of_order == 0
