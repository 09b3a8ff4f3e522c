"""hrc_demo.link: the posterior latency summary and the camera host's heartbeat watch."""
import pytest

from hrc_demo.link import LatencyLog, LinkWatch


def test_latency_log_summarises_arrival_minus_stamp():
    log = LatencyLog()
    assert log.summary()["n"] == 0 and log.summary()["median_ms"] is None
    for k, d in enumerate([0.001, 0.002, 0.003, 0.010]):
        log.add(10.0 + k, 10.0 + k + d)
    s = log.summary()
    assert s["n"] == 4
    assert s["median_ms"] == pytest.approx(2.5)
    assert s["max_ms"] == pytest.approx(10.0)
    assert s["median_ms"] <= s["p90_ms"] <= s["p99_ms"] <= s["max_ms"]


def test_link_watch_loss_and_return_but_not_the_first_heartbeat():
    w = LinkWatch(0.5)
    assert w.update(0.0) == (LinkWatch.UNKNOWN, False)     # camera host not started yet
    w.heartbeat(1.0)
    assert w.update(1.1) == (LinkWatch.UP, False)          # the first heartbeat: no "back"
    assert w.update(1.4) == (LinkWatch.UP, False)
    assert w.update(1.6) == (LinkWatch.DOWN, True) and w.down and w.losses == 1
    assert w.update(2.0) == (LinkWatch.DOWN, False)
    w.heartbeat(2.5)
    assert w.update(2.5) == (LinkWatch.UP, True) and not w.down
    assert w.losses == 1


def test_link_watch_rejects_a_zero_timeout():
    with pytest.raises(ValueError, match="timeout"):
        LinkWatch(0.0)
