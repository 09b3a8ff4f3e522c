"""Obstacle primitives of the planner's world and their analytic point distances (numpy).

Spheres (the person's virtual obstacle, any extra sphere) and oriented boxes (table, objects,
extra boxes), all in the robot base frame. ``ObstacleSet.point_distance`` gives the signed
distance from many points to every obstacle with its gradient; the optimiser subtracts its body
spheres' radii from it, the verifier uses it as a lower bound before calling FCL.
"""

from dataclasses import dataclass, field

import numpy as np


@dataclass
class SphereObstacle:
    center: np.ndarray
    radius: float
    name: str = "sphere"
    group: str = "person"     # "person" | "static"


@dataclass
class BoxObstacle:
    center: np.ndarray
    size: np.ndarray          # full extents along the box axes
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))   # base <- box
    name: str = "box"
    group: str = "static"


def check_sphere(center, radius, where):
    c = np.asarray(center, float).reshape(-1)
    if c.shape != (3,) or not np.all(np.isfinite(c)):
        raise ValueError(f"{where}: center must be 3 finite numbers, got {center!r}")
    r = float(radius)
    if not (np.isfinite(r) and r > 0):
        raise ValueError(f"{where}: radius must be a finite number > 0, got {radius!r}")
    return c, r


def check_box(center, size, rotation, where):
    c = np.asarray(center, float).reshape(-1)
    s = np.asarray(size, float).reshape(-1)
    R = np.asarray(rotation, float)
    if c.shape != (3,) or not np.all(np.isfinite(c)):
        raise ValueError(f"{where}: center must be 3 finite numbers, got {center!r}")
    if s.shape != (3,) or not np.all(np.isfinite(s)) or np.any(s <= 0):
        raise ValueError(f"{where}: size must be 3 finite numbers > 0, got {size!r}")
    if R.shape != (3, 3) or not np.all(np.isfinite(R)) or \
            np.abs(R @ R.T - np.eye(3)).max() > 1e-6 or np.linalg.det(R) < 0:
        raise ValueError(f"{where}: orientation is not a rotation (unit quaternion expected)")
    return c, s, R


class ObstacleSet:
    """A fixed list of sphere and box obstacles, vectorised."""

    def __init__(self, spheres=(), boxes=()):
        self.spheres = list(spheres)
        self.boxes = list(boxes)
        self.sc = np.array([s.center for s in self.spheres], float).reshape(-1, 3)
        self.sr = np.array([s.radius for s in self.spheres], float)
        self.bc = np.array([b.center for b in self.boxes], float).reshape(-1, 3)
        self.bh = np.array([np.asarray(b.size) / 2.0 for b in self.boxes], float).reshape(-1, 3)
        self.bR = np.array([b.rotation for b in self.boxes], float).reshape(-1, 3, 3)

    def __len__(self):
        return len(self.spheres) + len(self.boxes)

    @property
    def items(self):
        return self.spheres + self.boxes

    def point_distance(self, x, grad=True):
        """Signed distances (..., O) from points x (..., 3) to each obstacle, and gradients (..., O, 3)."""
        x = np.asarray(x, float)
        lead = x.shape[:-1]
        xf = x.reshape(-1, 3)
        M = len(xf)
        d = np.empty((M, len(self)))
        g = np.empty((M, len(self), 3)) if grad else None
        ns = len(self.spheres)
        if ns:
            if grad:
                v = xf[:, None, :] - self.sc
                n = np.sqrt((v * v).sum(-1))
                g[:, :ns] = v / np.maximum(n, 1e-12)[..., None]
            else:   # |x - c|^2 by a matrix product: no (M, ns, 3) temporary
                n2 = (xf * xf).sum(1)[:, None] + (self.sc * self.sc).sum(1) - 2.0 * xf @ self.sc.T
                n = np.sqrt(np.maximum(n2, 0.0))
            d[:, :ns] = n - self.sr
        if len(self.boxes):
            nb = len(self.boxes)
            Rcat = self.bR.transpose(1, 0, 2).reshape(3, 3 * nb)          # x @ R_b for all b
            off = np.einsum("bj,bji->bi", self.bc, self.bR).reshape(-1)
            p = (xf @ Rcat - off).reshape(M, nb, 3)                          # box frames
            d[:, ns:], g_loc = _box_sdf_local(p, self.bh, grad)
            if grad:
                g[:, ns:] = (self.bR[None] @ g_loc[..., None])[..., 0]
        d = d.reshape(lead + (len(self),))
        return d, (g.reshape(lead + (len(self), 3)) if grad else None)

    def pair_distance(self, x, idx, grad=False):
        """Distances (M, k) from points x (M, k, 3) to obstacle idx[m] (one obstacle per row),
        and with ``grad`` their gradients (M, k, 3)."""
        x = np.asarray(x, float)
        idx = np.asarray(idx, int)
        d = np.empty(x.shape[:2])
        g = np.empty(x.shape) if grad else None
        ns = len(self.spheres)
        sm = idx < ns
        if np.any(sm):
            i = idx[sm]
            v = x[sm] - self.sc[i][:, None, :]
            n = np.sqrt(v[..., 0] ** 2 + v[..., 1] ** 2 + v[..., 2] ** 2)
            d[sm] = n - self.sr[i][:, None]
            if grad:
                g[sm] = v / np.maximum(n, 1e-12)[..., None]
        if not np.all(sm):
            bm = ~sm
            b = idx[bm] - ns
            R = self.bR[b]
            # batched matmul, not einsum: ~15x faster for these shapes
            p = (x[bm] - self.bc[b][:, None, :]) @ R
            d[bm], g_loc = _box_sdf_local(p, self.bh[b][:, None, :], grad)
            if grad:
                g[bm] = g_loc @ np.swapaxes(R, 1, 2)
        return d, g



def _box_sdf_local(p, half, grad):
    """Signed distance of points p (..., 3), given in a box's own frame, to the box with half
    extents ``half`` (broadcastable), and with ``grad`` its gradient in that frame (else None).
    Outside: distance to the surface; inside: minus the distance to the nearest face."""
    q = np.abs(p) - half
    qo = np.maximum(q, 0.0)
    out = np.sqrt(qo[..., 0] ** 2 + qo[..., 1] ** 2 + qo[..., 2] ** 2)
    qmax = np.maximum(q[..., 0], np.maximum(q[..., 1], q[..., 2]))
    d = out + np.minimum(qmax, 0.0)
    if not grad:
        return d, None
    sign = np.where(p >= 0, 1.0, -1.0)
    g_out = sign * qo / np.maximum(out, 1e-12)[..., None]
    k = q.argmax(-1)
    g_in = np.zeros_like(p)
    np.put_along_axis(g_in, k[..., None], np.take_along_axis(sign, k[..., None], -1), -1)
    return d, np.where((out > 0)[..., None], g_out, g_in)

def segment_distance(p1, q1, p2, q2, eps=1e-12, points=False):
    """Distance between segments [p1, q1] and [p2, q2], batched over leading dimensions
    (closest points of two segments, clamped; Ericson, Real-Time Collision Detection 5.1.9).
    With ``points``: (distance, closest point on the first, closest point on the second)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a = (d1 * d1).sum(-1)
    e = (d2 * d2).sum(-1)
    f = (d2 * r).sum(-1)
    c = (d1 * r).sum(-1)
    b = (d1 * d2).sum(-1)
    a_ok, e_ok = a > eps, e > eps
    denom = a * e - b * b
    s = np.where(denom > eps, np.clip((b * f - c * e) / np.where(denom > eps, denom, 1.0), 0.0, 1.0), 0.0)
    t = (b * s + f) / np.where(e_ok, e, 1.0)
    s = np.where(t < 0, np.clip(-c / np.where(a_ok, a, 1.0), 0.0, 1.0),
                 np.where(t > 1, np.clip((b - c) / np.where(a_ok, a, 1.0), 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    # degenerate segments (points)
    s = np.where(a_ok, s, 0.0)
    t = np.where(e_ok, np.where(a_ok, t, np.clip(f / np.where(e_ok, e, 1.0), 0.0, 1.0)), 0.0)
    s = np.where(a_ok & ~e_ok, np.clip(-c / np.where(a_ok, a, 1.0), 0.0, 1.0), s)
    c1, c2 = p1 + d1 * s[..., None], p2 + d2 * t[..., None]
    diff = c1 - c2
    dist = np.sqrt((diff * diff).sum(-1))
    return (dist, c1, c2) if points else dist
