"""CHOMP's obstacle functional over the arm's body spheres (Zucker et al. 2013, eq. 8-9).

f_obs = sum_t sum_u c(x_u(q_t)) ||x_u'(q_t)|| dt  over body spheres u and interior waypoints t,
with c the hinge potential of MoveIt's getPotential on the sphere's clearance d (distance from
the sphere to an obstacle, minus the clearance required for that obstacle):

    c(d) = -d + eps/2 (d < 0),  (d - eps)^2 / (2 eps) (0 <= d < eps),  0 (d >= eps)

summed over obstacles. Weighting by workspace speed makes the cost independent of the time
parametrisation; the functional gradient is
    J^T ||x'|| [ (I - x^ x^T) grad c - c kappa ],  kappa = (I - x^ x^T) x'' / ||x'||^2.
Self-collision uses the capsules around the links' primitives instead of spheres (tight for
the arm's cylinders, whose neighbours sit millimetres apart by design), with the same hinge on
the capsule distance and its plain gradient at the closest points.
"""

import numpy as np

from .geometry import _box_sdf_local, segment_distance

SELF_EPS = 0.03        # m, hinge width of the self-collision term
PREFILTER_SLACK = 1e-6   # m, added to the clusters' prefilter (rounding of its distances)


def hinge(d, eps):
    """Potential and its derivative, elementwise."""
    c = np.where(d < 0, -d + 0.5 * eps, np.where(d < eps, (d - eps) ** 2 / (2 * eps), 0.0))
    dc = np.where(d < 0, -1.0, np.where(d < eps, (d - eps) / eps, 0.0))
    return c, dc


class ObstacleCost:
    """Callable for chomp.optimize: (cost, interior gradient, slack) of a full trajectory.

    ``offsets`` (O,) is the clearance each obstacle must keep from the sphere model (the
    person's and the static world's required clearance plus the optimiser's margin);
    ``self_offset`` the same for self pairs. Only (waypoint, primitive, obstacle) triples whose
    bounding-sphere distance is inside the hinge are evaluated sphere by sphere (the others
    have zero cost). Pairs the verifier skips (base/shoulder against static obstacles) are
    skipped here too. The slack is the smallest sphere distance above its offset over the
    interior waypoints (>= 0: the sphere model, hence the arm, keeps every clearance there),
    measured relative to the endpoints' own slack when they are closer than required."""

    def __init__(self, scene, offsets, self_offset, eps, self_weight=1.0):
        self.scene = scene
        self.robot = robot = scene.robot
        self.kin = robot.kin
        self.obstacles = scene.obstacles
        self.offsets = np.asarray(offsets, float)
        self.self_offset = float(self_offset)
        self.eps = float(eps)
        self.self_weight = float(self_weight)
        self.radius = robot.spheres.radius
        self.cap_rho = 0.5 * np.linalg.norm(robot.cap_b - robot.cap_a, axis=1) + robot.cap_r
        self.clu_mask = scene.pair_mask[robot.clu_prim]                     # (C, O) pairs checked
        self.floor_env = np.zeros(len(self.offsets))
        self.floor_self = 0.0

    def _env_terms(self, T, X=None, eps=None):
        """Flagged (waypoint, body sphere, obstacle) triples: waypoint n, obstacle o, sphere
        (M, 1), its distance above offset (M, 1) and gradient (M, 1, 3).

        Clusters first: a body sphere is no nearer an obstacle than its cluster's bounding
        sphere (centre distance minus the cluster's radius), so only the spheres of
        (waypoint, cluster, obstacle) triples whose bound is inside the hinge get their own
        distance. Sphere obstacles and boxes are taken in two blocks; either way the triples
        of one (waypoint, sphere) come in increasing obstacle order, as the sums expect.
        ``eps``: the triples flagged are those within eps of their offset (default the hinge)."""
        eps = self.eps if eps is None else eps
        if X is None:
            X = self.robot.sphere_centers(T)
        obs = self.obstacles
        ns = len(obs.spheres)
        r = self.robot
        Cc = self.kin.points(T, r.clu_body, r.clu_center)                  # (N, C, 3)
        d, _ = obs.point_distance(Cc, grad=False)                          # (N, C, O)
        # PREFILTER_SLACK: the matrix-product distances round to ~1e-8 m
        near = (d - r.clu_rho[None, :, None] - self.offsets < eps + PREFILTER_SLACK) & self.clu_mask[None]
        out = [self._block_terms(X, near[..., :ns], 0, True, eps), self._block_terms(X, near[..., ns:], ns, False, eps)]
        return tuple(np.concatenate([a[k] for a in out]) for k in range(5))

    def _block_terms(self, X, near, first, spheres, eps):
        """_env_terms of one block of obstacles (the sphere ones, or the boxes from ``first``)."""
        n, c, o = np.nonzero(near)
        o = o + first
        r = self.robot
        cnt = r.clu_count[c]
        rep = np.repeat(np.arange(len(n)), cnt)
        within = np.arange(len(rep)) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        s = r.clu_spheres[r.clu_first[c][rep] + within]
        n, o = n[rep], o[rep]
        obs = self.obstacles
        x = X[n, s]
        if spheres:
            v = x - obs.sc[o]
            nv = np.sqrt(v[:, 0] ** 2 + v[:, 1] ** 2 + v[:, 2] ** 2)
            dd = nv - obs.sr[o] - self.radius[s] - self.offsets[o]
            keep = dd < eps
            g = v[keep] / np.maximum(nv[keep], 1e-12)[:, None]
        else:
            # box by box (few boxes, many points): one 3x3 rotation per box, not per point
            dd = np.empty(len(o))
            g = np.empty((len(o), 3))
            ns = len(obs.spheres)
            for b in np.unique(o):
                m = np.flatnonzero(o == b)
                R = obs.bR[b - ns]
                db, gl = _box_sdf_local((x[m] - obs.bc[b - ns]) @ R, obs.bh[b - ns], True)
                dd[m], g[m] = db, gl @ R.T
            dd = dd - self.radius[s] - self.offsets[o]
            keep = dd < eps
            g = g[keep]
        return n[keep], o[keep], s[keep][:, None], dd[keep][:, None], g[:, None, :]

    def _self_terms(self, T, eps=SELF_EPS):
        """Flagged (sample, pair) self terms: distances above offset and closest points."""
        r = self.robot
        if not len(r.self_prim_pairs):
            return None
        A = self.kin.points(T, r.prim_body, r.cap_a)
        B = self.kin.points(T, r.prim_body, r.cap_b)
        i, j = r.self_prim_pairs.T
        # spheres around the capsules first: a pair whose spheres are beyond the hinge has
        # capsules beyond it too (no cost, no slack), only the others get segment distances
        M = 0.5 * (A + B)
        d = np.linalg.norm(M[:, i] - M[:, j], axis=-1) - self.cap_rho[i] - self.cap_rho[j] - self.self_offset
        d[:, ~np.isnan(r.self_invariant)] = np.inf
        n, k = np.nonzero(d < eps)
        if not len(n):
            return n, k, np.zeros(0), None, None
        i, j = r.self_prim_pairs[k].T
        dist, c1, c2 = segment_distance(A[n, i], B[n, i], A[n, j], B[n, j], points=True)
        d = dist - r.cap_r[i] - r.cap_r[j] - self.self_offset
        keep = d < eps
        return n[keep], k[keep], d[keep], c1[keep], c2[keep]

    def slacks(self, T):
        """Per-obstacle (O,) and self slack minima over configurations with transforms T."""
        n, o, sph, dd, _ = self._env_terms(T)
        env = np.full(len(self.offsets), np.inf)
        if len(n):
            np.minimum.at(env, o, dd.min(axis=1))
        st = self._self_terms(T)
        slf = st[2].min() if st is not None and len(st[2]) else np.inf
        return env, slf

    def config_slack(self, Q):
        """Slack (N,) of each configuration of Q (N, dof) alone, as ``__call__`` measures it
        over a trajectory's interior waypoints (relative to the endpoint floors) where it is
        negative, 0 where the sphere model keeps every clearance. One batch, no gradient; only
        the triples below their offset are expanded (the floors are <= 0), so it is much
        cheaper than ``value`` per configuration."""
        Q = np.asarray(Q, float)
        T = self.kin.body_transforms(Q)
        out = np.zeros(len(Q))
        n, o, _, dd, _ = self._env_terms(T, eps=0.0)
        if len(n):
            np.minimum.at(out, n, dd[:, 0] - self.floor_env[o])
        st = self._self_terms(T, eps=0.0)
        if st is not None and len(st[0]):
            np.minimum.at(out, st[0], st[2] - self.floor_self)
        return out

    def set_endpoint_floor(self, q0, q1):
        """Accept, per obstacle, no more than the endpoints' own sphere slack: a start already
        closer than required must not make every trajectory 'not clear'."""
        env, slf = self.slacks(self.kin.body_transforms(np.vstack([q0, q1])))
        self.floor_env = np.minimum(env, 0.0) - 1e-9
        self.floor_self = min(slf, 0.0) - 1e-9

    def __call__(self, full):
        return self._evaluate(full, True)

    def value(self, full):
        """(cost, slack) of ``__call__``, without the gradient (scoring initial paths)."""
        cost, _, slack = self._evaluate(full, False)
        return cost, slack

    def _evaluate(self, full, grad):
        K = len(full)
        n_int = K - 2
        dt = 1.0 / (n_int + 1)
        T = self.kin.body_transforms(full)
        Ti = T[1:-1]
        S = len(self.radius)
        cost_u = np.zeros((n_int, S))
        grad_u = np.zeros((n_int, S, 3)) if grad else None
        slack = np.inf
        X = self.robot.sphere_centers(T)
        n, o, sph, dd, g = self._env_terms(Ti, X[1:-1])
        if len(n):
            c, dc = hinge(dd, self.eps)
            # scatter-add by bincount (np.add.at is slow): flat index waypoint * S + sphere
            flat = (n[:, None] * S + sph).ravel()
            size = n_int * S
            cost_u = np.bincount(flat, c.ravel(), size).reshape(n_int, S)
            if grad:
                # the three components in one bincount: index (waypoint * S + sphere) * 3 + axis
                gw = (dc[..., None] * g).reshape(-1)
                grad_u = np.bincount((flat[:, None] * 3 + np.arange(3)).reshape(-1), gw,
                                     3 * size).reshape(n_int, S, 3)
            slack = (dd.min(axis=1) - self.floor_env[o]).min()
        self_grad = np.zeros((n_int, self.kin.dof)) if grad else None
        self_cost = 0.0
        st = self._self_terms(Ti)
        if st is not None and len(st[0]):
            ns, k, ds, c1, c2 = st
            cs, dcs = hinge(ds, SELF_EPS)
            live = dcs != 0
            if np.any(live):
                if grad:
                    r = self.robot
                    ns, k, c1, c2, dcs = ns[live], k[live], c1[live], c2[live], dcs[live]
                    u = c1 - c2
                    u = u / np.maximum(np.linalg.norm(u, axis=-1), 1e-12)[:, None] * (self.self_weight * dcs)[:, None]
                    i, j = r.self_prim_pairs[k].T
                    Ji = self.kin.point_jacobians_at(Ti[ns], r.prim_body[i], c1)
                    Jj = self.kin.point_jacobians_at(Ti[ns], r.prim_body[j], c2)
                    g = (u[:, None, :] @ (Ji - Jj))[:, 0]
                    for j in range(self.kin.dof):
                        self_grad[:, j] += np.bincount(ns, g[:, j] * dt, n_int)
                self_cost = float(self.self_weight * cs.sum() * dt)
            slack = min(slack, ds.min() - self.floor_self)
        active_sph = np.nonzero((cost_u > 0).any(axis=0))[0]
        if not len(active_sph):
            return self_cost, self_grad, float(min(slack, self.eps))
        Xa = X[:, active_sph]
        xd = (Xa[2:] - Xa[:-2]) / (2 * dt)
        speed = np.linalg.norm(xd, axis=-1)
        moving = speed > 1e-6
        sp = np.where(moving, speed, 1.0)
        cu = cost_u[:, active_sph]
        cost = float((cu * sp).sum() * dt) + self_cost
        if not grad:
            return cost, None, float(min(slack, self.eps))
        xdd = (Xa[2:] - 2 * Xa[1:-1] + Xa[:-2]) / (dt * dt)
        xh = xd / sp[..., None]
        gu = grad_u[:, active_sph]
        proj_g = gu - xh * (xh * gu).sum(-1, keepdims=True)
        kappa = (xdd - xh * (xh * xdd).sum(-1, keepdims=True)) / (sp * sp)[..., None]
        # a sphere standing still (start == goal region) gets the plain gradient
        force = np.where(moving[..., None], sp[..., None] * (proj_g - cu[..., None] * kappa), gu)
        J = self.kin.point_jacobians(Ti, self.robot.spheres.body[active_sph], X[1:-1, active_sph])
        ns_, na_ = force.shape[:2]
        grad = (force.reshape(ns_, 1, 3 * na_) @ J.reshape(ns_, 3 * na_, -1))[:, 0] * dt + self_grad
        return cost, grad, float(min(slack, self.eps))
