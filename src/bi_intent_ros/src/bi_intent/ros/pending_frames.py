"""Keypoints messages waiting for their camera->base transform, one queue per source frame,
without ever blocking: the node looks a transform up with no wait; a message whose transform is
not there yet but may come (the frame is known, tf has not reached the stamp) is parked here, and
retried when the next message arrives or the node's retry timer fires. Messages of one frame
stay in their order; a frame that never gets its transform only fills its own queue, so it
cannot hold up the frames of another source.

`lookup(item)` returns (status, value) with status READY (value = the transform), WAIT (try
again later) or NEVER (drop now: the frame is unknown or not connected to the base). Dropped
messages come back with their reason: `LATE` (waited longer than max_wait), `OVERFLOW` (its
frame's queue was full; the oldest goes). Plain Python; the node supplies tf2 and the clock.
"""
from collections import deque

READY, WAIT, NEVER = "ready", "wait", "never"
LATE = "transform late"
OVERFLOW = "pending overflow"


class PendingFrames:
    def __init__(self, max_wait, max_per_frame):
        """max_wait: s a message may wait for its transform; max_per_frame: queue length."""
        self.max_wait = float(max_wait)
        self.max_per_frame = max(1, int(max_per_frame))
        self.queues = {}

    def __len__(self):
        return sum(len(q) for q in self.queues.values())

    def waiting(self, frame):
        return bool(self.queues.get(frame))

    def push(self, frame, item, now):
        """Park `item` of `frame` at time `now` (s, monotonic). Returns [(item, OVERFLOW)] for
        what had to make room."""
        q = self.queues.setdefault(frame, deque())
        q.append((now, item))
        dropped = []
        while len(q) > self.max_per_frame:
            dropped.append((q.popleft()[1], OVERFLOW))
        return dropped

    def drain(self, lookup, now):
        """Retry the head of every queue, in order, until one must wait. Returns
        (ready [(item, transform)], dropped [(item, reason)]) in arrival order per frame."""
        ready, dropped = [], []
        for frame in list(self.queues):
            q = self.queues[frame]
            while q:
                t, item = q[0]
                status, value = lookup(item)
                if status == READY:
                    q.popleft()
                    ready.append((item, value))
                elif status == NEVER or now - t > self.max_wait:
                    q.popleft()
                    dropped.append((item, value if status == NEVER else LATE))
                else:
                    break
            if not q:
                del self.queues[frame]
        return ready, dropped
