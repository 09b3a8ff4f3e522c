"""A bound on the number of obstacles the planner works with, whatever it is given.

The planner's bounds and FCL queries cost time in proportion to the number of obstacles, so
2000 or 10000 spheres took it 1.3 s and 5.3 s, 2000 small boxes 4.7 s, against a 0.5 s limit.
Above the budget the obstacles are merged conservatively: they are grouped on a grid (the cell
grown until the occupied cells fit the budget), and each group becomes one obstacle that
encloses all of its members: a sphere (centre = their mean, radius = the farthest member
surface from it) or an axis-aligned box (around every corner of its members). The union of the
merged obstacles contains the union of the originals, so a path clear of them by a clearance
is clear of the originals by at least as much; the price is a larger obstacle. Obstacles of
different groups (person, static) are never merged together. Plain numpy.
"""
import math

import numpy as np

from .geometry import BoxObstacle, SphereObstacle, check_box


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


def grid_groups(centers, budget):
    """(group index of each centre (N,), number of groups <= budget): a grid over the centres,
    its cell grown until the occupied cells fit the budget."""
    centers = np.asarray(centers, float)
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
    return inverse, m


def merge_spheres(centers, radii, budget):
    """(centres, radii, members) of at most `budget` spheres enclosing the given ones;
    members[k] are the indices merged into sphere k. Unchanged when already within budget."""
    centers, radii = np.asarray(centers, float), np.asarray(radii, float)
    n = len(radii)
    if n <= budget:
        return centers, radii, [[i] for i in range(n)]
    inverse, m = grid_groups(centers, budget)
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


def box_obstacles(boxes):
    """BoxObstacle list of BoxObstacle or (centre, size[, rotation]) items, validated in bulk
    (geometry.check_box one at a time costs ~40 us a box); ValueError names the first bad item
    like check_box does."""
    items = []
    for i, b in enumerate(boxes):
        if isinstance(b, BoxObstacle):
            items.append((b.center, b.size, b.rotation, b.name, b.group))
        else:
            items.append((b[0], b[1], b[2] if len(b) > 2 else np.eye(3), f"boxes[{i}]", "static"))
    if not items:
        return []
    try:
        c = np.array([x[0] for x in items], float).reshape(len(items), 3)
        s = np.array([x[1] for x in items], float).reshape(len(items), 3)
        R = np.array([x[2] for x in items], float).reshape(len(items), 3, 3)
    except (TypeError, ValueError):
        c = None
    if c is not None:
        orth = np.abs(R @ R.transpose(0, 2, 1) - np.eye(3)).max(axis=(1, 2)) <= 1e-6
        ok = (np.isfinite(c).all(axis=1) & np.isfinite(s).all(axis=1) & (s > 0).all(axis=1)
              & np.isfinite(R).all(axis=(1, 2)) & orth & (np.linalg.det(R) >= 0))
    if c is None or not ok.all():
        # the first bad one, with check_box's own message
        for center, size, rot, name, _ in items:
            check_box(center, size, rot, name)
    return [BoxObstacle(c[i], s[i], R[i], items[i][3], items[i][4]) for i in range(len(items))]


def boxes_within_budget(boxes, budget):
    """BoxObstacle list of at most `budget` boxes (per group, shares in proportion) enclosing
    the given (validated) boxes: each merged one the axis-aligned box around every corner of
    its members, named after its first member and the count ("boxes[3]+17")."""
    boxes = list(boxes)
    if len(boxes) <= budget:
        return boxes
    signs = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    out = []
    for g in sorted({b.group for b in boxes}):
        mine = [b for b in boxes if b.group == g]
        share = max(1, int(budget * len(mine) / len(boxes)))
        if len(mine) <= share:
            out += mine
            continue
        centers = np.array([b.center for b in mine], float)
        sizes = np.array([b.size for b in mine], float)
        rots = np.array([b.rotation for b in mine], float)
        # corner k of box n: centre + R_n (sign_k * size_n)
        corners = centers[:, None, :] + np.einsum("nij,nkj->nki", rots, signs[None] * sizes[:, None, :])
        inverse, m = grid_groups(centers, share)
        for k in range(m):
            idx = np.flatnonzero(inverse == k)
            pts = corners[idx].reshape(-1, 3)
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            first = mine[idx[0]].name
            out.append(BoxObstacle((lo + hi) / 2, hi - lo, np.eye(3),
                                   first if len(idx) == 1 else f"{first}+{len(idx) - 1}", g))
    return out
