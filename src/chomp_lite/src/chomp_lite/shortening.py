"""Shortening a clear CHOMP result toward the straight joint-space line.

CHOMP stops a few iterations after its sphere model is clear, and from a via path (over,
around or retracted from the person) it keeps most of the via's detour. Its result xi deviates
from the straight line by d = xi - line; the paths line + a d (0 <= a < 1) keep the result's
shape (smooth, the same side of every obstacle) with a smaller detour. ``shrink`` picks the
smallest a a short bisection finds whose waypoints keep sphere-model slack >= 0
(``ObstacleCost.config_slack``, one batch per step). The planner then runs its
dense FCL check on the shrunk path and keeps the result unchanged if that check fails: this
module only proposes paths, it never certifies one.

Never longer: the length L(a) of line + a d is convex in a (a sum of norms of affine
functions) and L(0) is the straight line's, the shortest, so L(a) <= L(1) for a in [0, 1].
"""

import numpy as np

SHRINK_LOW = 0.5        # the smallest shrink factor tried (few results clear below it)
SHRINK_TRIALS = 3       # bisection steps over [SHRINK_LOW, 1]: a resolution of 1/16


def path_length(traj):
    """Joint-space length (rad, Euclidean over the joints) of waypoints traj (K, dof)."""
    traj = np.asarray(traj, float)
    return float(np.linalg.norm(np.diff(traj, axis=0), axis=1).sum()) if len(traj) > 1 else 0.0


def shrink(xi, line, config_slack, trials=SHRINK_TRIALS, low=SHRINK_LOW):
    """(interior waypoints, factor a): line + a (xi - line) for the smallest a that a bisection
    of ``trials`` steps over [low, 1] finds with ``config_slack(waypoints (n, dof)) >= 0`` at
    every interior waypoint; (xi, 1.0) when none is.

    xi, line: interior waypoints (n, dof) of the result and of the straight line between the
    same fixed ends (never moved), the same n. Only the waypoints are screened, not the
    motion between them: the caller's dense check decides."""
    xi = np.asarray(xi, float)
    line = np.asarray(line, float)
    d = xi - line
    best, best_a = xi, 1.0
    lo, hi = float(low), 1.0
    for _ in range(trials):
        a = 0.5 * (lo + hi)
        cand = line + a * d
        if np.all(config_slack(cand) >= 0):
            best, best_a, hi = cand, a, a
        else:
            lo = a
    return best, best_a
