"""A bound on the number of obstacle spheres the planner works with, whatever it is given.

The planner's bounds and FCL queries cost time in proportion to the number of obstacles, so
2000 or 10000 spheres took it 1.3 s and 5.3 s against a 0.5 s limit. Above the budget the
spheres are merged conservatively: they are grouped on a grid (the cell grown until the
occupied cells fit the budget), and each group becomes one sphere that encloses all of its
members (centre = their mean, radius = the farthest member surface from it). The union of the
merged spheres contains the union of the originals, so a path clear of the merged spheres by a
clearance is clear of the originals by at least as much; the price is a larger obstacle.
Spheres of different groups (person, static) are never merged together. Plain numpy.
"""
import math

import numpy as np

from .geometry import SphereObstacle


def sphere_arrays(spheres):
    """(centres (N, 3), radii (N,), names, groups) of SphereObstacle or (centre, radius) items,
    validated in bulk; ValueError names the first bad item like geometry.check_sphere."""
    spheres = list(spheres)
    if not spheres:
        return np.zeros((0, 3)), np.zeros(0), [], []
    names, groups, cs, rs = [], [], [], []
    for i, s in enumerate(spheres):
        if isinstance(s, SphereObstacle):
            cs.append(s.center), rs.append(s.radius), names.append(s.name), groups.append(s.group)
        else:
            cs.append(s[0]), rs.append(s[1]), names.append(f"spheres[{i}]"), groups.append("person")
    try:
        c = np.array(cs, float).reshape(len(spheres), 3)
    except (TypeError, ValueError):
        c = None
    if c is None or not np.all(np.isfinite(c)):
        bad = next(i for i, x in enumerate(cs)
                   if np.asarray(x, float).shape != (3,) or not np.all(np.isfinite(np.asarray(x, float))))
        raise ValueError(f"{names[bad]}: center must be 3 finite numbers, got {cs[bad]!r}")
    try:
        r = np.array(rs, float)
    except (TypeError, ValueError):
        raise ValueError(f"sphere radii must be numbers, got {rs[:3]!r}...") from None
    bad = np.flatnonzero(~(np.isfinite(r) & (r > 0)))
    if len(bad):
        raise ValueError(f"{names[bad[0]]}: radius must be a finite number > 0, got {rs[bad[0]]!r}")
    return c, r, names, groups


def merge_spheres(centers, radii, budget):
    """(centres, radii, members) of at most `budget` spheres enclosing the given ones;
    members[k] are the indices merged into sphere k. Unchanged when already within budget."""
    centers, radii = np.asarray(centers, float), np.asarray(radii, float)
    n = len(radii)
    if n <= budget:
        return centers, radii, [[i] for i in range(n)]
    lo = centers.min(axis=0)
    span = float(np.ptp(centers, axis=0).max()) or 1e-9
    k = max(1, int(math.ceil(budget ** (1 / 3))))
    while True:
        h = span / k * (1 + 1e-9)
        keys = np.floor((centers - lo) / h).astype(np.int64)
        _, inverse = np.unique(keys, axis=0, return_inverse=True)
        inverse = inverse.reshape(-1)
        m = int(inverse.max()) + 1
        if m <= budget or k == 1:
            break
        k = max(1, int(k * 0.85))
    count = np.bincount(inverse, minlength=m)
    mean = np.zeros((m, 3))
    np.add.at(mean, inverse, centers)
    mean /= count[:, None]
    reach = np.linalg.norm(centers - mean[inverse], axis=1) + radii
    rad = np.zeros(m)
    np.maximum.at(rad, inverse, reach)
    members = [[] for _ in range(m)]
    for i, g in enumerate(inverse):
        members[g].append(i)
    return mean, rad, members


def within_budget(spheres, budget):
    """SphereObstacle list of at most `budget` spheres (per group, shares in proportion to the
    group's size) enclosing `spheres`; merged ones are named after their first member and the
    count ("spheres[7]+41")."""
    c, r, names, groups = sphere_arrays(spheres)
    out = []
    if len(r) <= budget:
        return [SphereObstacle(c[i], float(r[i]), names[i], groups[i]) for i in range(len(r))]
    for g in sorted(set(groups)):
        idx = [i for i, x in enumerate(groups) if x == g]
        share = max(1, int(budget * len(idx) / len(r)))
        mc, mr, members = merge_spheres(c[idx], r[idx], share)
        for k, mem in enumerate(members):
            first = names[idx[mem[0]]]
            out.append(SphereObstacle(mc[k], float(mr[k]),
                                      first if len(mem) == 1 else f"{first}+{len(mem) - 1}", g))
    return out
