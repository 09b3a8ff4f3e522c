"""JointWatch: joint states older than the timeout are stale once, fresh again once."""
import pytest

from hrc_demo.joint_watch import JointWatch


def test_stale_and_fresh_are_reported_once_each():
    w = JointWatch(0.5)
    assert w.check(10.0) is None and not w.stale        # nothing seen yet: nothing moving
    w.seen(10.0)
    assert w.check(10.4) is None and not w.stale
    assert w.check(10.6) == "stale" and w.stale
    assert w.check(11.0) is None and w.stale            # reported once
    assert w.age(11.0) == pytest.approx(1.0)
    w.seen(11.1)
    assert w.check(11.1) == "fresh" and not w.stale
    assert w.check(11.2) is None


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan")])
def test_a_bad_timeout_is_named(bad):
    with pytest.raises(ValueError, match="joint_timeout"):
        JointWatch(bad)
