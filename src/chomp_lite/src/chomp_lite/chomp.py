"""CHOMP core (Ratliff et al. 2009; Zucker et al., IJRR 2013), independent of robot and world.

A trajectory is K = n + 2 waypoints with fixed ends; the n interior waypoints xi (n, dof) are
optimised. The smoothness functional is the velocity one, f_s = 1/2 sum ||(q_{t+1}-q_t)/dt||^2 dt
with dt = 1/(n+1), whose Hessian is the metric A_dt = (n+1) A (A = tridiag(-1, 2, -1)). The
update is the covariant gradient step

    xi <- xi - learning_rate * A_dt^-1 (w_s grad f_s + w_o grad f_obs)

so that learning_rate = 1 without obstacles lands on the straight line, and an obstacle push on
one waypoint is spread smoothly over the trajectory. Joint limits are kept by Zucker's
projection through the same metric (violations removed with a smooth correction), then a final
clip. The obstacle functional and its gradient come from a callable, so the core knows nothing
about kinematics or collision geometry.
"""

import time

import numpy as np

STALL_PROGRESS = 0.002     # m of slack an attempt must gain per stall window
TREND_WINDOW = 2           # iterations over which ``horizon`` measures the slack's pace


def smoothness_metric(n, ridge=0.0):
    """A (n x n) = K^T K of the first-order finite difference K, plus ridge * I."""
    A = 2.0 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    return A + ridge * np.eye(n)


class Metric:
    """The metric A_dt, its inverse and a factor of the inverse for smooth random perturbations."""

    def __init__(self, n, ridge=0.0):
        self.n = n
        self.scale = n + 1.0
        self.A = smoothness_metric(n, ridge) * self.scale
        self.Ainv = np.linalg.inv(self.A)
        L = np.linalg.cholesky(self.Ainv)
        self.noise_factor = L / np.sqrt(np.diag(self.Ainv).max())   # max per-waypoint std 1

    def smoothness(self, xi, q0, q1):
        """Cost and gradient of the velocity smoothness functional."""
        full = np.vstack([q0, xi, q1])
        v = np.diff(full, axis=0) * self.scale
        cost = 0.5 * (v * v).sum() / self.scale
        grad = (v[:-1] - v[1:])                       # d cost / d xi
        return cost, grad


def initial_trajectory(q0, q1, n, method="linear"):
    """Interior waypoints (n, dof) from q0 to q1: straight line, uniform or quintic spacing."""
    s = np.arange(1, n + 1) / (n + 1.0)
    if method == "quintic-spline":
        s = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
    return q0 + s[:, None] * (q1 - q0)


def resample(path, n):
    """A path (M, dof) resampled at n + 2 points uniformly in joint-space arc length."""
    path = np.asarray(path, float)
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.r_[0.0, np.cumsum(seg)]
    if s[-1] < 1e-12:
        return np.repeat(path[:1], n + 2, axis=0)
    u = np.linspace(0.0, s[-1], n + 2)
    return np.stack([np.interp(u, s, path[:, j]) for j in range(path.shape[1])], axis=1)


def warm_interior(previous, q0, q1, n):
    """Interior waypoints from a previous trajectory, with its ends moved onto q0 and q1 by a
    linear blend (the old trajectory's shape is kept)."""
    P = resample(previous, n)
    s = np.linspace(0.0, 1.0, n + 2)[:, None]
    P = P + (1 - s) * (q0 - P[0]) + s * (q1 - P[-1])
    return P[1:-1]


def project_limits(xi, lower, upper, Ainv, rounds=10):
    """Keep waypoints in [lower, upper]: smooth corrections through A^-1, then a clip."""
    for _ in range(rounds):
        v = np.minimum(xi - lower, 0.0) + np.maximum(xi - upper, 0.0)   # signed violation
        if not np.any(v):
            break
        for j in np.nonzero(np.any(v != 0, axis=0))[0]:
            c = Ainv @ v[:, j]
            k = np.argmax(np.abs(v[:, j]))
            if abs(c[k]) > 1e-12:
                xi[:, j] -= c * (v[k, j] / c[k])
    return np.clip(xi, lower, upper)


def optimize(xi, q0, q1, obstacle_fn, metric, params, lower, upper, deadline=None,
             extra_after_clear=None, iterations=None, horizon=None):
    """Run CHOMP from interior waypoints ``xi``.

    ``obstacle_fn(full (K, dof)) -> (cost, grad (n, dof), slack)`` where slack is the smallest
    margin of the sphere model above its required clearance (>= 0 means clear).
    ``extra_after_clear`` overrides params.max_iterations_after_collision_free, ``iterations``
    params.max_iterations.
    An attempt whose slack has not risen by ``STALL_PROGRESS`` for ``params.stall_iterations``
    iterations is stopped (a local minimum: the time goes to the next initialisation).
    With ``horizon`` h it is also stopped when, at the pace its slack rose over the last
    ``TREND_WINDOW`` iterations, it would need more than h more iterations to clear.
    Returns (xi, iterations, clear, slack)."""
    xi = np.array(xi, float)
    extra = 0
    n_extra = params.max_iterations_after_collision_free if extra_after_clear is None else extra_after_clear
    it = 0
    slack = -np.inf
    best, since = -np.inf, 0
    stall = getattr(params, "stall_iterations", 0)
    history = []
    for it in range(1, (params.max_iterations if iterations is None else iterations) + 1):
        full = np.vstack([q0, xi, q1])
        ocost, ograd, slack = obstacle_fn(full)
        history.append(slack)
        if horizon and slack < 0 and len(history) > TREND_WINDOW:
            pace = (slack - history[-1 - TREND_WINDOW]) / TREND_WINDOW
            if pace <= 0 or -slack / pace > horizon:
                return xi, it - 1, False, slack
        if slack >= 0:
            if extra >= n_extra:
                return xi, it - 1, True, slack
            extra += 1
        elif slack > best + STALL_PROGRESS:
            best, since = slack, 0
        else:
            since += 1
            if stall and since >= stall:
                return xi, it - 1, False, slack
        _, sgrad = metric.smoothness(xi, q0, q1)
        g = params.smoothness_cost_weight * sgrad + params.obstacle_cost_weight * ograd
        step = params.learning_rate * (metric.Ainv @ g)
        m = np.abs(step).max()
        if m > params.joint_update_limit:
            step *= params.joint_update_limit / m
        xi = project_limits(xi - step, lower, upper, metric.Ainv)
        if deadline is not None and time.perf_counter() > deadline:
            break
    full = np.vstack([q0, xi, q1])
    _, _, slack = obstacle_fn(full)
    return xi, it, slack >= 0, slack
