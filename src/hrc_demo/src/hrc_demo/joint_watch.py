"""Whether the robot's joint states are fresh enough to act on.

The executive plans every motion from the newest /joint_states and judges a motion's end by
them. When they stop (driver or simulator gone, the topic remapped away) it would go on
planning from where the robot was, so the node holds the robot when they are older than
`timeout` and starts over (a fresh executive from the current subtask) when they return.
"""


class JointWatch:
    def __init__(self, timeout):
        if not timeout > 0:
            raise ValueError(f"joint_timeout must be > 0 s, got {timeout!r}")
        self.timeout = float(timeout)
        self.last = None           # time of the newest joint state
        self.stale = False

    def seen(self, now):
        self.last = float(now)

    def age(self, now):
        return float("inf") if self.last is None else float(now) - self.last

    def check(self, now):
        """'stale' when the joint states just went stale, 'fresh' when they just came back,
        else None. Before the first joint state nothing is stale (nothing was moving)."""
        if self.last is None:
            return None
        old = self.age(now) > self.timeout
        if old == self.stale:
            return None
        self.stale = old
        return "stale" if old else "fresh"
