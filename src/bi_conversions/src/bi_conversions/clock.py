"""Stamps made by another host's clock, checked against this host's clock.

On two computers each node stamps with its own clock. Without a time-sync daemon (chrony, see
the top-level README) the clocks drift apart, and a node that compares a remote stamp with its
own `now` (an age gate, an expiry) then decides on a wrong age: a camera clock 2 s behind makes
every keypoint look 2 s old, one 2 s ahead makes them never age.

`StampClock` estimates the offset from what it sees: for each message `now - stamp` is the
transport delay minus the offset (remote clock minus local clock); the minimum over the last
`window` messages is the smallest delay minus the offset, and the smallest delay on a LAN or on
loopback is well under a millisecond. So `offset = -min(now - stamp)` over the window, and:

- a stamp from the future by more than `tolerance` is a clock offset at once (no delay makes a
  message arrive before it was stamped);
- a minimum age above `tolerance` over a full window is either a clock behind or a source whose
  every message is late by that much: both are reported (the caller cannot tell them apart);
- reported again when the offset moves by more than the tolerance, and once when it is back
  within the tolerance.

`remote_now(now)` is this host's time on the remote clock (the offset applied while it is beyond
the tolerance, `now` otherwise). `safe_now(now)` is for a safety-relevant expiry (a hand's
obstacle kept until its stamp is old): `now` minus the smallest age in the window, from the
first message on and whatever the verdict, i.e. the remote clock less the smallest delay seen.
It is never ahead of the remote clock, so an expiry against it comes late (by that smallest
delay, about a millisecond with synchronised clocks), never early, also while a clock behind is
not yet confirmed by a full window.
"""
from collections import deque

DEFAULT_TOLERANCE = 0.1      # s; chrony on a LAN keeps hosts within ~1 ms of each other
DEFAULT_WINDOW = 15          # messages (half a second of a 30 Hz camera)


class StampClock:
    def __init__(self, source, tolerance=DEFAULT_TOLERANCE, window=DEFAULT_WINDOW):
        if not tolerance > 0:
            raise ValueError(f"clock tolerance for {source} must be > 0 s, got {tolerance}")
        if int(window) < 1:
            raise ValueError(f"clock window for {source} must be >= 1 message, got {window}")
        self.source = source
        self.tolerance = float(tolerance)
        self.ages = deque(maxlen=int(window))
        self.offset = 0.0            # remote clock minus local clock, s (estimate)
        self.skewed = False
        self.reported = None         # the offset last reported

    def observe(self, stamp, now):
        """One message stamped `stamp` (remote clock, s) received at `now` (local clock, s).
        Returns a log line when the verdict changes (offset found, moved by more than the
        tolerance, or back within it), else None."""
        self.ages.append(float(now) - float(stamp))
        self.offset = -min(self.ages)
        ahead = self.offset > self.tolerance                   # certain after one message
        behind = (-self.offset > self.tolerance and len(self.ages) == self.ages.maxlen)
        skewed = ahead or behind if not self.skewed else abs(self.offset) > self.tolerance
        moved = (skewed and self.skewed and abs(self.offset - self.reported) > self.tolerance
                 and (ahead or behind))
        if skewed == self.skewed and not moved:
            return None
        self.skewed = skewed
        self.reported = self.offset if skewed else None
        if skewed:
            side = "ahead of" if self.offset > 0 else "behind"
            return (f"clock offset: {self.source} stamps are {abs(self.offset):.3f} s {side} "
                    f"this host's clock (tolerance {self.tolerance:g} s"
                    + ("" if self.offset > 0 else "; or every message that late") +
                    "): synchronise the clocks (chrony); ages of its stamps are corrected by "
                    "the offset meanwhile")
        return (f"clock offset: {self.source} stamps are back within {self.tolerance:g} s of "
                f"this host's clock")

    def typical_offset(self):
        """Remote clock minus local clock by the median age over the window (0 before any
        message): what one stamp far off does not move, unlike `offset` (the minimum)."""
        if not self.ages:
            return 0.0
        ages = sorted(self.ages)
        n = len(ages)
        return -(ages[n // 2] if n % 2 else 0.5 * (ages[n // 2 - 1] + ages[n // 2]))

    def remote_now(self, now):
        """`now` (local, s) on the remote clock: for ages and expiries of the remote stamps."""
        return float(now) + self.offset if self.skewed else float(now)

    def safe_now(self, now):
        """`now` (local, s) on the remote clock less the smallest delay seen: never ahead of the
        remote clock (`now` itself before any message)."""
        return float(now) - min(self.ages) if self.ages else float(now)

    def age(self, stamp, now):
        """Age (s) of a remote stamp at local time `now`, the offset corrected when skewed."""
        return self.remote_now(now) - float(stamp)
