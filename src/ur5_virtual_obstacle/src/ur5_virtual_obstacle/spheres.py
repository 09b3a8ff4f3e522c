"""Sphere primitives whose union covers the virtual ellipsoid, with a certified bounded excess.

Work in the ellipsoid's standard-position frame with the semi-axes sorted a >= b >= c (c is the
thin axis) and scaled so a = 1. Every sphere is centred in the a-b mid-plane z' = 0.

Construction, for an n_x x n_y grid:
1. Split the rectangle [-a, a] x [-b, b] into n_x x n_y equal cells. Drop a cell when its point
   nearest the origin has x^2/a^2 + y^2/b^2 > 1 (the cell misses the ellipse).
2. Shrink each kept cell Q to a box K that still holds Q's part of the ellipse: a point of the
   ellipse has |x| <= a sqrt(1 - y_m^2/b^2), y_m = min |y| over K's y-range, and symmetrically for
   y; the two clips are applied alternately three times. Hence Q ∩ ellipse ⊆ K.
3. Centre p = (p_x, p_y, 0) inside the ellipse (s = f(p) <= 1, f below) on the segment from K's
   centre to K's point nearest the origin (9 candidates, the one with the smallest excess bound
   of step "Excess"), and radius
       R^2 = max over the 4 corners (x, y) of K of  g(x, y),
       g(x, y) = (x - p_x)^2 + (y - p_y)^2 + c^2 (1 - x^2/a^2 - y^2/b^2).

Covering (proof). Let v = (x, y, z) be in the ellipsoid. (x, y) lies in the ellipse
x^2/a^2 + y^2/b^2 <= 1, so in a cell Q of the grid, and Q was kept (its point nearest the origin
scores at most what (x, y) scores, <= 1), and (x, y) in K by step 2. The ellipsoid inequality gives
z^2 <= c^2 (1 - x^2/a^2 - y^2/b^2), so |v - p|^2 = (x - p_x)^2 + (y - p_y)^2 + z^2 <= g(x, y).
g is quadratic with Hessian diag(2 (1 - c^2/a^2), 2 (1 - c^2/b^2)), positive semidefinite since c
is the smallest semi-axis, so g is convex and its maximum over the box K is at a corner:
g(x, y) <= R^2, i.e. v is in the sphere (p, R). So the union covers the ellipsoid. (Radii carry a
relative slack of 1e-9, and the cached layout is built for ratios b/a, c/a rounded up at 1e-12,
i.e. for a marginally larger ellipsoid, so rounding cannot open a gap.)

Excess (certificate). With A = diag(1/a^2, 1/b^2, 1/c^2) and f(u) = sqrt(u^T A u) (<= 1 inside),
for any d: f(p + d)^2 = s^2 + 2 (A p).d + d^T A d <= s^2 + 2 |A p| |d| + |d|^2 / c^2, which is <= 1
for |d| <= rho = c^2 (sqrt(|A p|^2 + (1 - s^2) / c^2) - |A p|). So the ball (p, rho) lies in the
ellipsoid and every point of the sphere (p, R) is within R - rho of it: the excess of that sphere
is at most R - rho. A grid is accepted only when R - rho <= c for all its spheres: no sphere point
is farther from the ellipsoid than the semi-minor axis.

Choice of grid. The sphere count is bounded by ``max_spheres`` (default 24). Among all grids
(1 <= n_y <= n_x) that pass the certificate with at most max_spheres spheres, the one whose union
has the smallest volume (Monte Carlo, fixed seed) is used; too small a budget raises ValueError
naming the least that works. The layout depends only on b/a and c/a and scales with a, and the
ellipsoid keeps its ratios (ellipsoid.py), so it is computed once per (r_b, r_c, max_spheres)
and cached. No ROS imports.
"""

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

MAX_SPHERES_DEFAULT = 24
_SLACK = 1e-9
_SELECT_SAMPLES = 20_000
_SELECT_SEED = 20240605


@dataclass(frozen=True)
class SphereSet:
    centers: np.ndarray       # (N, 3) base frame, m
    radii: np.ndarray         # (N,) m
    excess_bound: float       # certified max distance of a sphere point from the ellipsoid, m

    def __len__(self):
        return len(self.radii)

    def contains(self, points):
        """True per point (M, 3) that lies in at least one sphere."""
        p = np.asarray(points, float)
        inside = np.zeros(len(p), bool)
        for center, r in zip(self.centers, self.radii):
            inside |= ((p - center) ** 2).sum(axis=1) <= r * r
        return inside


def _grid(beta, gamma, nx, ny):
    """Mid-plane centres (k, 2), radii (k,) and excess bounds (k,) for semi-axes (1, beta, gamma)."""
    a, b, c = 1.0, beta, gamma
    hx, hy = a / nx, b / ny
    cx, cy = [m.ravel() for m in np.meshgrid(-a + (2 * np.arange(nx) + 1) * hx,
                                              -b + (2 * np.arange(ny) + 1) * hy, indexing="ij")]
    lx, ux, ly, uy = cx - hx, cx + hx, cy - hy, cy + hy
    keep = (np.clip(0.0, lx, ux) / a) ** 2 + (np.clip(0.0, ly, uy) / b) ** 2 <= 1.0
    lx, ux, ly, uy = lx[keep], ux[keep], ly[keep], uy[keep]
    for _ in range(3):                                   # step 2: K ⊇ Q ∩ ellipse
        x_lim = a * np.sqrt(np.maximum(0.0, 1.0 - (np.clip(0.0, ly, uy) / b) ** 2))
        lx, ux = np.maximum(lx, -x_lim), np.minimum(ux, x_lim)
        y_lim = b * np.sqrt(np.maximum(0.0, 1.0 - (np.clip(0.0, lx, ux) / a) ** 2))
        ly, uy = np.maximum(ly, -y_lim), np.minimum(uy, y_lim)
    kx, ky = (lx + ux) / 2, (ly + uy) / 2
    qx, qy = np.clip(0.0, lx, ux), np.clip(0.0, ly, uy)
    corners = [(lx, ly), (lx, uy), (ux, ly), (ux, uy)]
    best = None
    for t in np.linspace(0.0, 1.0, 9):                   # step 3: candidate centres
        px, py = kx + t * (qx - kx), ky + t * (qy - ky)
        s2 = (px / a) ** 2 + (py / b) ** 2
        r2 = np.max([(x - px) ** 2 + (y - py) ** 2 + c * c * (1 - (x / a) ** 2 - (y / b) ** 2)
                     for x, y in corners], axis=0)
        r = np.sqrt(np.maximum(r2, 0.0)) * (1 + _SLACK) + _SLACK
        ap = np.hypot(px / a ** 2, py / b ** 2)
        rho = c * c * (np.sqrt(ap ** 2 + np.maximum(0.0, 1 - s2) / c ** 2) - ap)
        excess = np.where(s2 <= 1.0, r - rho, np.inf)
        cand = (excess, r, px, py)
        if best is None:
            best = cand
        else:
            better = excess < best[0]
            best = tuple(np.where(better, new, old) for new, old in zip(cand, best))
    excess, r, px, py = best
    return np.column_stack([px, py]), r, excess


def _union_volume_2d(centers2, radii, samples, seed):
    centers = np.column_stack([centers2, np.zeros(len(radii))])
    return union_volume_mc(SphereSet(centers, radii, 0.0), samples, seed)[0]


@lru_cache(maxsize=64)
def _layout(beta, gamma, max_spheres):
    """Best certified grid within the budget for semi-axes (1, beta, gamma), beta >= gamma."""
    candidates = []
    least = None
    for nx in range(1, max_spheres + 1):
        for ny in range(1, nx + 1):
            centers, radii, excess = _grid(beta, gamma, nx, ny)
            if not np.all(excess <= gamma - 3e-12):
                continue
            if least is None or len(radii) < least:
                least = len(radii)
            if len(radii) <= max_spheres:
                candidates.append((centers, radii, float(excess.max())))
    if not candidates:
        raise ValueError(
            f"max_spheres={max_spheres} is too few to cover an ellipsoid with axis ratios "
            f"1 : {beta:.4g} : {gamma:.4g} within the excess bound (the semi-minor axis); "
            f"it needs at least {least if least is not None else 'more than ' + str(max_spheres)}")
    volumes = [_union_volume_2d(c, r, _SELECT_SAMPLES, _SELECT_SEED) for c, r, _ in candidates]
    centers, radii, bound = candidates[int(np.argmin(volumes))]
    centers.setflags(write=False)
    radii.setflags(write=False)
    return centers, radii, bound


def _ceil12(x):
    return float(np.ceil(x * 1e12) / 1e12)


def decompose(ellipsoid, max_spheres=MAX_SPHERES_DEFAULT):
    """The spheres (base frame) covering an ``Ellipsoid`` of ellipsoid.py; see the module doc."""
    max_spheres = int(max_spheres)
    if max_spheres < 1:
        raise ValueError(f"max_spheres must be >= 1, got {max_spheres}")
    axes = np.asarray(ellipsoid.semi_axes, float)
    if not (np.all(np.isfinite(axes)) and np.all(axes > 0)):
        raise ValueError(f"semi_axes must be finite and > 0, got {axes.tolist()}")
    order = np.argsort(-axes, kind="stable")      # long, middle, thin
    a, b, c = axes[order]
    centers2, radii, bound = _layout(min(1.0, _ceil12(b / a)), min(1.0, _ceil12(c / a)),
                                     max_spheres)
    local = np.zeros((len(radii), 3))
    local[:, order[0]] = centers2[:, 0] * a
    local[:, order[1]] = centers2[:, 1] * a
    world = np.asarray(ellipsoid.center, float) + local @ np.asarray(ellipsoid.rotation, float).T
    # The layout's ellipsoid is at most ~1.5e-12 a larger than this one (ratios rounded up),
    # inside the 3e-12 margin of the certificate, so bound * a still holds here.
    return SphereSet(centers=world, radii=np.asarray(radii) * a, excess_bound=bound * a)


def union_volume_mc(spheres, samples=400_000, seed=0):
    """Monte Carlo volume of a union of spheres (m^3) and its standard error, seeded."""
    lo = (spheres.centers - spheres.radii[:, None]).min(axis=0)
    hi = (spheres.centers + spheres.radii[:, None]).max(axis=0)
    rng = np.random.default_rng(seed)
    box = float(np.prod(hi - lo))
    hits, done, chunk = 0, 0, 100_000
    while done < samples:
        k = min(chunk, samples - done)
        hits += int(spheres.contains(lo + rng.random((k, 3)) * (hi - lo)).sum())
        done += k
    frac = hits / samples
    return box * frac, box * np.sqrt(frac * (1 - frac) / samples)
