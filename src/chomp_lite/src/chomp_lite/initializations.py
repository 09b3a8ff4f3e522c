"""CHOMP's initial paths in different homotopy classes around the person's obstacle.

CHOMP is a local method: from the straight joint-space line it slides to whichever side of the
obstacle the gradient points, and a reach across the line can hold it in a local minimum. The
portfolio gives it starts on every side:

- ``via_inits``: paths q0 -> q_via -> q1 through one via configuration each, placed from the
  obstacle's geometry and the arm's kinematics: the tcp at the middle of the straight path is
  moved over the person's obstacle (above its top), around either side (perpendicular to the
  tcp's travel, beyond the obstacle's extent), or retracted toward the base and up; the via
  configuration is the IK of that point with the middle configuration's orientation, seeded
  from the middle configuration (elbow and wrists stay in their branch).
- ``sampled_via_inits``: the fallback, a small sampling planner: random via configurations
  around the middle of the path (smooth in joint space, up to ``spread`` rad per joint) kept
  when the sphere model finds them clear of every obstacle, best first by the obstacle cost of
  the two-segment path they make. CHOMP then smooths the one it is given.

Both return interior waypoints (n, dof) ready for chomp.optimize, with labels.
"""

import numpy as np

from .chomp import resample


def via_path(q0, qv, q1, n):
    """Interior waypoints (n, dof) of the path q0 -> qv -> q1 resampled uniformly in arc length."""
    return resample(np.vstack([q0, qv, q1]), n)[1:-1]


def _obstacle_extent(spheres):
    """Centre and radius of a sphere enclosing the person's spheres."""
    c = np.array([s.center for s in spheres], float)
    r = np.array([s.radius for s in spheres], float)
    centre = c.mean(axis=0)
    return centre, float((np.linalg.norm(c - centre, axis=1) + r).max())


def via_inits(kin, q0, q1, spheres, n, margin=0.12, ik_iterations=60):
    """[(label, interior)] over / left / right / retract of the person's spheres (empty if none)."""
    spheres = [s for s in spheres if getattr(s, "group", "person") != "static"]
    if not spheres:
        return []
    qm = 0.5 * (q0 + q1)
    Tm = kin.link_pose(qm, "tcp")
    pm = Tm[:3, 3]
    centre, radius = _obstacle_extent(spheres)
    travel = kin.link_pose(q1, "tcp")[:3, 3] - kin.link_pose(q0, "tcp")[:3, 3]
    side = np.cross([0.0, 0.0, 1.0], travel)
    side = side / max(np.linalg.norm(side), 1e-9)
    radial = np.array([pm[0], pm[1], 0.0])
    radial = radial / max(np.linalg.norm(radial), 1e-9)
    targets = {
        "over": np.array([pm[0], pm[1], max(pm[2], centre[2] + radius + margin)]),
        "left": pm + side * (np.dot(centre - pm, side) + radius + margin),
        "right": pm + side * (np.dot(centre - pm, side) - radius - margin),
        "retract": pm - radial * (radius + margin) + np.array([0.0, 0.0, 0.5 * (radius + margin)]),
    }
    T = np.repeat(Tm[None], len(targets), axis=0)
    T[:, :3, 3] = list(targets.values())
    Qv, _ = kin.ik_many(T, np.repeat(qm[None], len(targets), axis=0), iterations=ik_iterations)
    # an unconverged via configuration is still a start
    return [(label, via_path(q0, qv, q1, n)) for label, qv in zip(targets, Qv)]


def sampled_via_inits(q0, q1, n, cost, rng, lower, upper, count=3, samples=24, spread=1.0):
    """[(label, interior)] of the ``count`` lowest-cost two-segment paths through random via
    configurations around the middle of the path (``cost``: the ObstacleCost, scored by its
    ``value``)."""
    qm = 0.5 * (q0 + q1)
    Q = np.clip(qm + rng.uniform(-spread, spread, (samples, len(qm))), lower, upper)
    scored = []
    for qv in Q:
        xi = via_path(q0, qv, q1, n)
        c, slack = cost.value(np.vstack([q0, xi, q1]))
        scored.append((-min(slack, 0.0), c, xi))
    scored.sort(key=lambda t: (t[0], t[1]))
    return [("sampled", xi) for _, _, xi in scored[:count]]
