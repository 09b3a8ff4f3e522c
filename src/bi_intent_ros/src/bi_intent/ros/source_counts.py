"""What happened to the keypoints of each source (publisher node and frame), and its
diagnostics: one diagnostic_msgs/DiagnosticStatus per source with its counters (received,
published and every reason a message was dropped), WARN while the source loses messages, and one
status for the node as a whole. Published by intent_node on `diagnostics` (the standard topic
that rqt_robot_monitor and diagnostic_aggregator read). No ROS master needed."""
from collections import Counter

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

PUBLISHED = "published"
RECEIVED = "received"
PARKED = "parked"            # waited for its transform (not a drop)
NOT_DROPS = (RECEIVED, PUBLISHED, PARKED)


def source_name(callerid, frame):
    return f"{callerid or '?'} frame {frame or '(empty)'}"


class SourceCounts:
    def __init__(self):
        self.counts = {}          # source -> Counter
        self._reported = {}       # source -> dropped at the last report

    def count(self, source, outcome):
        """outcome: RECEIVED, PUBLISHED, PARKED or the reason a message was dropped."""
        self.counts.setdefault(source, Counter())[outcome] += 1

    def dropped(self, source):
        c = self.counts.get(source, Counter())
        return sum(v for k, v in c.items() if k not in NOT_DROPS)

    def snapshot(self):
        """{source: {outcome: n, 'dropped': n}} (for the stats service)."""
        return {s: dict(c, dropped=self.dropped(s)) for s, c in self.counts.items()}

    def diagnostics(self, stamp, node, node_counts):
        """DiagnosticArray: the node's status (its pipeline counters) then one per source;
        a source is WARN when it lost messages since the previous call."""
        arr = DiagnosticArray()
        arr.header.stamp = stamp
        status = DiagnosticStatus(level=DiagnosticStatus.OK, name=f"{node}: keypoints",
                                  message="running", hardware_id="")
        status.values = [KeyValue(str(k), str(v)) for k, v in sorted(node_counts.items())]
        arr.status.append(status)
        for source in sorted(self.counts):
            c = self.counts[source]
            lost = self.dropped(source)
            new = lost - self._reported.get(source, 0)
            self._reported[source] = lost
            st = DiagnosticStatus(name=f"{node}: keypoints from {source}", hardware_id="")
            if new > 0:
                st.level = DiagnosticStatus.WARN
                st.message = f"{new} messages dropped since the last report ({lost} in all)"
            else:
                st.level = DiagnosticStatus.OK
                st.message = f"ok ({lost} dropped in all)"
            st.values = [KeyValue("dropped", str(lost))] + [
                KeyValue(str(k), str(v)) for k, v in sorted(c.items())]
            arr.status.append(st)
        return arr
