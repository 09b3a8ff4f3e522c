"""bi_intent.ros.pending_frames and source_counts: messages waiting for their transform never
hold up another frame's, and what each source lost is counted and reported."""
from diagnostic_msgs.msg import DiagnosticStatus

from bi_intent.ros.pending_frames import LATE, NEVER, OVERFLOW, READY, WAIT, PendingFrames
from bi_intent.ros.source_counts import PARKED, PUBLISHED, RECEIVED, SourceCounts


def test_a_frame_without_its_transform_does_not_hold_up_another_frame():
    have = {"cam": True, "late": False}
    lookup = lambda item: (READY, "T") if have[item[0]] else (WAIT, None)   # noqa: E731
    q = PendingFrames(max_wait=0.05, max_per_frame=5)
    q.push("late", ("late", 1), 0.0)
    q.push("cam", ("cam", 1), 0.0)
    ready, dropped = q.drain(lookup, 0.01)
    assert ready == [(("cam", 1), "T")] and dropped == []
    assert q.waiting("late") and not q.waiting("cam") and len(q) == 1
    have["late"] = True                                          # its transform arrived
    ready, dropped = q.drain(lookup, 0.02)
    assert ready == [(("late", 1), "T")] and len(q) == 0


def test_waiting_too_long_or_a_full_queue_drops_with_the_reason_and_keeps_order():
    q = PendingFrames(max_wait=0.05, max_per_frame=3)
    dropped = []
    for k in range(5):
        dropped += q.push("late", k, k * 0.01)
    assert dropped == [(0, OVERFLOW), (1, OVERFLOW)]
    ready, late = q.drain(lambda item: (WAIT, None), 0.075)     # 2 arrived at 0.02: too long
    assert ready == [] and late == [(2, LATE)]
    ready, _ = q.drain(lambda item: (READY, item), 0.076)
    assert [r[0] for r in ready] == [3, 4]                       # in arrival order


def test_a_frame_that_can_never_be_transformed_is_dropped_at_once():
    q = PendingFrames(max_wait=10, max_per_frame=3)
    q.push("nosuch", 1, 0.0)
    ready, dropped = q.drain(lambda item: (NEVER, "no transform"), 0.0)
    assert ready == [] and dropped == [(1, "no transform")] and len(q) == 0


def test_source_counts_report_drops_per_source_and_warn_only_while_losing():
    c = SourceCounts()
    for _ in range(3):
        c.count("/good frame cam", RECEIVED)
        c.count("/good frame cam", PUBLISHED)
    c.count("/good frame cam", PARKED)                           # waited: not a loss
    for _ in range(4):
        c.count("/bad frame nosuch", RECEIVED)
        c.count("/bad frame nosuch", "no transform")
    assert c.snapshot()["/bad frame nosuch"]["dropped"] == 4
    assert c.snapshot()["/good frame cam"]["dropped"] == 0
    arr = c.diagnostics(0, "/intent_node", {"received": 7})
    by = {s.name: s for s in arr.status}
    bad = by["/intent_node: keypoints from /bad frame nosuch"]
    assert bad.level == DiagnosticStatus.WARN and {kv.key: kv.value for kv in bad.values}["dropped"] == "4"
    assert by["/intent_node: keypoints from /good frame cam"].level == DiagnosticStatus.OK
    again = {s.name: s for s in c.diagnostics(0, "/intent_node", {}).status}
    assert again["/intent_node: keypoints from /bad frame nosuch"].level == DiagnosticStatus.OK
