"""Which detected hand is the working hand.

Policies: 'right' or 'left' (the person's own hand, fixed), or 'nearest': the hand whose wrist
is closest in 3-D to any scene object (objects and wrists in the same frame). 'nearest' falls
back to `fallback` ('right' or 'left') when no object is known or no hand has a valid wrist.
"""
import math

POLICIES = ("right", "left", "nearest")


def _best_with_label(hands, label):
    same = [h for h in hands if h.label == label]
    return max(same, key=lambda h: h.score) if same else None


def choose_hand(hands, policy="right", wrists_3d=None, objects=None, fallback="right"):
    """Return (hand or None, label) for the working hand.

    hands: [HandDetection]; wrists_3d: per hand, its deprojected wrist (x, y, z) or None;
    objects: iterable of (x, y, z) object positions in the same frame as wrists_3d.
    The label is the one the message reports, also when no hand is found (then the hand points
    are invalid).
    """
    if policy not in POLICIES:
        raise ValueError("hand policy '%s' unknown (use one of %s)" % (policy, ", ".join(POLICIES)))
    if fallback not in ("right", "left"):
        raise ValueError("fallback hand '%s' must be right or left" % fallback)
    if policy in ("right", "left"):
        return _best_with_label(hands, policy), policy
    objects = [tuple(map(float, o)) for o in (objects or ())]
    wrists_3d = list(wrists_3d) if wrists_3d is not None else [None] * len(hands)
    best, best_d = None, math.inf
    if objects:
        for hand, w in zip(hands, wrists_3d):
            if w is None:
                continue
            d = min(math.dist(w, o) for o in objects)
            if d < best_d:
                best, best_d = hand, d
    if best is not None:
        return best, best.label
    hand = _best_with_label(hands, fallback)
    if hand is None and hands:  # only the other hand is in view: it is the working one
        hand = max(hands, key=lambda h: h.score)
    return hand, (hand.label if hand is not None else fallback)
