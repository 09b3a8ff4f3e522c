"""Pair colour and depth messages by stamp (message_filters is not in this environment).

Stamps are integer nanoseconds. A pair is emitted when a colour and a depth message lie within
`slop_ns` of each other (slop 0 = exact match); the closest partner wins. Each stream must be
monotonic: a message older than or equal to the newest one already seen on its stream is
dropped and counted in `dropped_out_of_order`. Messages that
never find a partner fall out of the bounded queues (`dropped_unmatched`). A jump back in
time larger than `reset_after_ns` (a looping bag, a restarted camera) is not "out of order":
the matcher starts afresh and counts it in `resets`.
"""
import collections


class StampMatcher:
    STREAMS = ("colour", "depth")

    def __init__(self, slop_ns=0, queue_size=10, reset_after_ns=3 * 10**9):
        self.slop_ns = int(slop_ns)
        self.queue_size = int(queue_size)
        self.reset_after_ns = reset_after_ns
        self.resets = 0
        self._queues = {s: collections.deque() for s in self.STREAMS}
        self._last_seen = {s: None for s in self.STREAMS}
        self.dropped_out_of_order = 0
        self.dropped_unmatched = 0
        self.pairs = 0

    def add(self, stream, stamp_ns, msg):
        """Offer one message; returns (stamp_ns_colour, colour_msg, depth_msg) or None."""
        if stream not in self._queues:
            raise ValueError("stream must be one of %s, not %r" % (self.STREAMS, stream))
        stamp_ns = int(stamp_ns)
        last = self._last_seen[stream]
        if last is not None and self.reset_after_ns is not None and \
                last - stamp_ns > self.reset_after_ns:
            self.resets += 1
            for q in self._queues.values():
                q.clear()
            self._last_seen = {s: None for s in self.STREAMS}
            last = None
        if last is not None and stamp_ns <= last:
            self.dropped_out_of_order += 1
            return None
        self._last_seen[stream] = stamp_ns
        q = self._queues[stream]
        q.append((stamp_ns, msg))
        while len(q) > self.queue_size:
            q.popleft()
            self.dropped_unmatched += 1
        return self._try_match(stream, stamp_ns, msg)

    def _try_match(self, stream, stamp_ns, msg):
        other = "depth" if stream == "colour" else "colour"
        oq = self._queues[other]
        if not oq:
            return None
        best = min(oq, key=lambda e: abs(e[0] - stamp_ns))
        if abs(best[0] - stamp_ns) > self.slop_ns:
            return None
        colour, depth = ((stamp_ns, msg), best) if stream == "colour" else (best, (stamp_ns, msg))
        # Each stream is consumed up to its paired message: older leftovers can never pair
        # without going back in time.
        for s, used in (("colour", colour), ("depth", depth)):
            q = self._queues[s]
            while q and q[0][0] <= used[0]:
                if q[0][0] != used[0]:  # stamps are unique within a stream
                    self.dropped_unmatched += 1
                q.popleft()
        self.pairs += 1
        return colour[0], colour[1], depth[1]
