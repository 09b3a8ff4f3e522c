"""The link between the camera host and the robot host, without ROS.

- `LatencyLog`: how long a stamped message took to arrive (arrival time minus its stamp), with
  the summary `make demo-two-hosts` reports as `link_latency_ms` (one log on each host, so the
  cross-link figure has its loopback peer in the same run).
- `LinkWatch`: the camera host's heartbeat as the robot host sees it. The link is up while a
  heartbeat came within `timeout` seconds (local arrival times, so a camera clock offset does
  not fake a loss), down after that; `update` says when it changes so the executive can hold
  the arm on a loss and resume on the return (src/hrc_demo/README.md, two hosts).
"""
import numpy as np


class LatencyLog:
    def __init__(self):
        self.delays = []

    def add(self, stamp, rx):
        """A message stamped `stamp` (s) arrived at `rx` (s, the same clock)."""
        self.delays.append(float(rx) - float(stamp))

    def summary(self):
        """{"n", "median_ms", "p90_ms", "p99_ms", "max_ms"} (None figures without messages)."""
        d = 1000.0 * np.asarray(self.delays, dtype=float)
        if d.size == 0:
            return {"n": 0, "median_ms": None, "p90_ms": None, "p99_ms": None, "max_ms": None}
        return {"n": int(d.size), "median_ms": float(np.median(d)),
                "p90_ms": float(np.percentile(d, 90)), "p99_ms": float(np.percentile(d, 99)),
                "max_ms": float(d.max())}


class LinkWatch:
    UP, DOWN, UNKNOWN = "up", "down", "unknown"

    def __init__(self, timeout):
        if not timeout > 0:
            raise ValueError(f"link timeout must be > 0 s, got {timeout}")
        self.timeout = float(timeout)
        self.last_rx = None
        self.state = self.UNKNOWN     # no heartbeat ever: the camera host is not started yet
        self.losses = 0

    def heartbeat(self, rx):
        self.last_rx = float(rx)

    def update(self, now):
        """The state at local time `now`; returns (state, changed), changed only for a loss
        (up -> down) and a return (down -> up), not for the first heartbeat."""
        if self.last_rx is None:
            return self.state, False
        new = self.UP if now - self.last_rx <= self.timeout else self.DOWN
        changed = new != self.state and self.state != self.UNKNOWN
        if new == self.DOWN and self.state != self.DOWN:
            self.losses += 1
            changed = True
        self.state = new
        return new, changed

    @property
    def down(self):
        return self.state == self.DOWN
