"""Pairing of the wrist (from /person/keypoints) with the intent posterior of the same frame.

The two arrive on separate connections, in either order: the posterior of a frame is computed
from that frame's keypoints, so it carries their stamp, but it may reach the obstacle node
before or after the keypoints themselves. The pairer decides, for each arrival, which
(stamp, wrist, top, p_top) the obstacle policy must be asked about now:

- keypoints with no posterior within ``posterior_timeout`` of their stamp: decide at once with
  no intent (the hand is protected without waiting for an intent that may never come);
- a posterior whose keypoints came already: decide with that frame's wrist;
- a posterior newer than every wrist seen: wait for its keypoints (its own keypoints release
  it; keypoints newer than a waiting posterior release it with their wrist). Several
  posteriors can wait at once: when the keypoints connection lags, the posteriors of two
  frames can both arrive before the first frame's keypoints (keeping only the last one
  dropped the first frame's obstacle);
- a posterior older than the newest wrist: the newest wrist if it is within
  ``posterior_timeout`` of the posterior, else no wrist.

Stamps are seconds (float). ROS-free; the node holds the lock.
"""
import collections
from dataclasses import dataclass

HISTORY = 90          # wrists (and waiting posteriors) kept by stamp (3 s at 30 Hz)


@dataclass(frozen=True)
class Decision:
    stamp: float          # s, the stamp the obstacle is stamped with
    wrist: object         # (3,) base-frame wrist, or None (not seen / no transform)
    top: str              # the posterior's most likely object, "" for none
    p_top: float          # its probability, 0.0 for none


class StampPairer:
    def __init__(self, posterior_timeout, history=HISTORY):
        if not posterior_timeout >= 0:
            raise ValueError(f"posterior_timeout must be >= 0 s, got {posterior_timeout!r}")
        self.posterior_timeout = float(posterior_timeout)
        self.history = int(history)
        self.wrists = collections.OrderedDict()    # stamp -> wrist or None, in arrival order
        self.posterior = None                      # (stamp, top, p_top) of the last posterior
        self.waiting = collections.OrderedDict()   # stamp -> (top, p_top): posteriors newer
                                                   # than every wrist seen, oldest first

    def on_wrist(self, stamp, wrist):
        """A keypoints message's wrist (None when missing or untransformable): the decision to
        make now, or None."""
        self.wrists[stamp] = wrist
        while len(self.wrists) > self.history:
            self.wrists.popitem(last=False)
        released = None
        while self.waiting and next(iter(self.waiting)) <= stamp:
            released = self.waiting.popitem(last=False)     # the newest at or before `stamp`
        if released is not None:
            return Decision(stamp, wrist, *released[1])
        if self.posterior is None or abs(stamp - self.posterior[0]) > self.posterior_timeout:
            return Decision(stamp, wrist, "", 0.0)
        return None

    def on_posterior(self, stamp, top, p_top):
        """A posterior (its stamp is its keypoints'): the decision to make now, or None when it
        waits for its keypoints."""
        self.posterior = (stamp, top, p_top)
        latest = next(reversed(self.wrists)) if self.wrists else None
        if stamp in self.wrists:
            wrist = self.wrists[stamp]
        elif latest is not None and stamp > latest:
            self.waiting[stamp] = (top, p_top)
            while len(self.waiting) > self.history:
                self.waiting.popitem(last=False)
            return None
        elif latest is not None and abs(latest - stamp) <= self.posterior_timeout:
            wrist = self.wrists[latest]
        else:
            wrist = None
        return Decision(stamp, wrist, top, p_top)
