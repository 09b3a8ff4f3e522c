"""The FCL collision world: the arm's primitives, the table and objects, the person's spheres.

``RobotCollision`` holds the arm (python-fcl geometry built from the URDF's collision
primitives, the body spheres covering them) and the self-collision pairs. ``Scene`` adds the
obstacles of one planning request and answers the queries: signed distances at
configurations and the dense verification of a path.

Exact FCL distances cost ~10 us per pair from Python, so every query is a branch and bound over
(sample, robot primitive, obstacle) pairs. Lower bounds come in two levels, both valid because
the spheres contain the links: a coarse one from one bounding sphere per primitive, refined
from the primitive's body spheres where the coarse bound is below a cutoff. Pairs are then
evaluated with FCL in increasing order of their bound until the bound passes the smallest FCL
distance found (minus a reporting tolerance): the minimum returned is within ``tolerance`` of
the exact FCL minimum over all pairs and samples, and a clearance threshold is decided exactly
(every pair whose bound is below it is evaluated with FCL).

Pairs not checked: the base and shoulder (bodies 0, 1) against static obstacles (their
distance to the table is fixed by the mounting), and self pairs of bodies one joint apart.
Minima are reported per obstacle group: "person" (virtual-obstacle spheres) and "static"
(table, objects, extra boxes), so each can have its own required clearance.
"""

from dataclasses import dataclass

import fcl
import numpy as np

from .body_spheres import build_body_spheres, robot_primitives, sphere_clusters
from .geometry import BoxObstacle, ObstacleSet, SphereObstacle, segment_distance

# Body pairs (see kinematics: 0 base, 1 shoulder, 2 upper arm, 3 forearm, 4 wrist 1,
# 5 wrist 2, 6 wrist 3 + gripper) checked for self-collision: every pair at least two joints
# apart. Bodies one joint apart share a joint housing and always touch.
DEFAULT_SELF_PAIRS = tuple((i, j) for i in range(7) for j in range(i + 2, 7))
# Bodies never checked against static obstacles: the base stands on the table and the shoulder
# only turns about the vertical axis, so their distance to the table is fixed by the mounting.
FIXED_TO_MOUNT_BODIES = (0, 1)
INVARIANT_TOLERANCE = 1e-5   # m, FCL's own spread on a constant-distance pair (GJK)
REPORT_TOLERANCE = 0.005   # m, reported minima are within this of the exact FCL minimum
SELF_REPORT_TOLERANCE = 0.01   # m, the self distance is decided exactly, reported to 1 cm
REFINE_CUTOFF = 0.05     # m above the largest threshold: coarse bounds beyond it are not refined


def _fcl_geometry(kind, params):
    if kind == "box":
        return fcl.Box(*params)
    if kind == "cylinder":
        return fcl.Cylinder(params[0], params[1])
    if kind == "sphere":
        return fcl.Sphere(params[0])
    raise ValueError(kind)


def _capsule(kind, params):
    """(end a, end b, radius) of a capsule containing the primitive, in its own frame."""
    if kind == "cylinder":
        r, L = params
        return np.array([0, 0, -L / 2]), np.array([0, 0, L / 2]), r
    if kind == "box":
        size = np.asarray(params, float)
        k = int(np.argmax(size))
        a, b = np.zeros(3), np.zeros(3)
        a[k], b[k] = -size[k] / 2, size[k] / 2
        return a, b, 0.5 * np.linalg.norm(np.delete(size, k))
    return np.zeros(3), np.zeros(3), params[0]


def primitive_capsules(kin, prims=None):
    """The arm's collision primitives as capsules that contain them, in their bodies' frames:
    (body (P,), end a (P, 3), end b (P, 3), radius (P,), link names [P]). World positions of
    the ends at q: ``kin.points(kin.body_transforms(q), body, a)``."""
    prims = robot_primitives(kin) if prims is None else prims
    T = np.array([p[4] for p in prims])
    caps = [_capsule(p[2], p[3]) for p in prims]
    a = np.array([Ti[:3, :3] @ c[0] + Ti[:3, 3] for Ti, c in zip(T, caps)])
    b = np.array([Ti[:3, :3] @ c[1] + Ti[:3, 3] for Ti, c in zip(T, caps)])
    return (np.array([p[1] for p in prims]), a, b, np.array([c[2] for c in caps]),
            [p[0] for p in prims])


def _padded(groups):
    """Ragged index lists -> (G, kmax) index array padded with the first index, and a mask."""
    kmax = max(len(g) for g in groups)
    idx = np.array([list(g) + [g[0]] * (kmax - len(g)) for g in groups], int)
    mask = np.array([[True] * len(g) + [False] * (kmax - len(g)) for g in groups], bool)
    return idx, mask


@dataclass
class Verification:
    """Result of a check of configurations (a densely sampled path, or one configuration)."""
    person_distance: float    # smallest FCL signed distance arm - person spheres (inf if none)
    static_distance: float    # smallest FCL signed distance arm - table/objects/boxes (inf if none)
    self_distance: float      # smallest FCL distance over the self-collision pairs
    sample: int               # sample of the closest robot-obstacle pair (-1 if none)
    link: str                 # robot link of that pair
    obstacle: str             # obstacle name of that pair
    fcl_calls: int
    samples: int

    @property
    def min_distance(self):
        """Smallest robot-obstacle distance, person or static."""
        return min(self.person_distance, self.static_distance)


class RobotCollision:
    """The arm's collision model: FCL objects per primitive, body spheres, bounding spheres."""

    def __init__(self, kin, sphere_spacing=1.0, self_pairs=DEFAULT_SELF_PAIRS):
        self.kin = kin
        prims = robot_primitives(kin)
        P = len(prims)
        self.prim_link = [p[0] for p in prims]
        self.prim_body = np.array([p[1] for p in prims])
        self.prim_T = np.array([p[4] for p in prims])
        self.prim_obj = [fcl.CollisionObject(_fcl_geometry(p[2], p[3]), fcl.Transform()) for p in prims]
        self.spheres = sp = build_body_spheres(kin, sphere_spacing)
        self.prim_center = self.prim_T[:, :3, 3]
        # capsules in the body frames
        _, self.cap_a, self.cap_b, self.cap_r, _ = primitive_capsules(kin, prims)
        groups = [np.nonzero(sp.prim == i)[0] for i in range(P)]
        self.prim_sph, self.prim_sph_mask = _padded(groups)
        self.prim_rho = np.array([(np.linalg.norm(sp.local[g] - self.prim_center[i], axis=1)
                                   + sp.radius[g]).max() for i, g in enumerate(groups)])
        # the body spheres in clusters of a few along a primitive (clu_spheres[clu_first[c]:]
        # [:clu_count[c]]), with their bodies, primitives and bounding spheres (centre in the
        # body frame, radius): the obstacle cost's prefilter
        clusters = sphere_clusters(sp)
        self.clu_spheres = np.concatenate(clusters)
        self.clu_count = np.array([len(g) for g in clusters])
        self.clu_first = np.cumsum(self.clu_count) - self.clu_count
        self.clu_body = np.array([sp.body[g[0]] for g in clusters])
        self.clu_prim = np.array([sp.prim[g[0]] for g in clusters])
        self.clu_center = np.array([sp.local[g].mean(axis=0) for g in clusters])
        self.clu_rho = np.array([(np.linalg.norm(sp.local[g] - m, axis=1) + sp.radius[g]).max()
                                 for g, m in zip(clusters, self.clu_center)])
        pairs = {tuple(sorted(p)) for p in self_pairs}
        self.self_prim_pairs = np.array(
            [(i, j) for i in range(P) for j in range(i + 1, P)
             if tuple(sorted((self.prim_body[i], self.prim_body[j]))) in pairs], int).reshape(-1, 2)
        # lever bound: a point of body b moves at most sum_j lever[j] |dq_j| for any joint step
        # (distance to joint j's origin bounded by the chain of constant joint-to-joint lengths)
        T0 = kin.body_transforms(np.zeros(kin.dof))
        _, origins = kin.joint_frames(T0)
        X0 = kin.points(T0, sp.body, sp.local)
        seg = np.r_[np.linalg.norm(np.diff(origins, axis=0), axis=1), 0.0]
        self.lever = np.zeros(kin.dof)
        for j in range(kin.dof):
            on = sp.body > j
            if np.any(on):
                b = sp.body[on]
                chain = np.array([seg[j:bb - 1].sum() for bb in b])
                reach = chain + np.linalg.norm(X0[on] - origins[b - 1], axis=1) + sp.radius[on]
                self.lever[j] = reach.max()
        # self pairs whose nearer primitive is a cylinder or sphere on the axis of the first
        # joint between the two bodies: that joint turns the other body about the primitive's
        # own axis and cannot change their distance (the base's housing under the shoulder)
        i, j = self.self_prim_pairs.T
        near = np.where(self.prim_body[i] <= self.prim_body[j], i, j)
        self.self_pair_symmetric = np.array([self._on_joint_axis(prims[p]) for p in near], bool)
        self._req = fcl.DistanceRequest(enable_signed_distance=True)
        # pairs whose distance does not depend on q (a housing turning about its own axis above
        # the table, the upper-arm housing beside the base) are evaluated once, not per sample
        rng = np.random.default_rng(12345)
        self._probe_T = kin.body_transforms(rng.uniform(np.maximum(kin.lower, -np.pi),
                                                        np.minimum(kin.upper, np.pi), (8, kin.dof)))
        self.self_invariant = np.array([self._invariant(lambda T, i=i, j=j: self._pair_at(T, i, j))
                                        for i, j in self.self_prim_pairs])
        self._env_invariant_cache = {}

    def _on_joint_axis(self, prim, tol=1e-9):
        """True when primitive ``prim`` (robot_primitives entry) is a sphere or cylinder whose
        axis is the axis of the joint that follows its body (rotating about it maps it onto
        itself)."""
        _, body, kind, _, T = prim
        if body >= self.kin.dof or kind not in ("cylinder", "sphere"):
            return False
        pre = self.kin.pre[body]                   # body frame <- joint frame at q = 0
        axis = pre[:3, :3] @ self.kin.axes[body]
        axis = axis / np.linalg.norm(axis)
        off = T[:3, 3] - pre[:3, 3]
        on_line = np.linalg.norm(off - axis * (off @ axis)) < tol
        return bool(on_line and (kind == "sphere" or np.linalg.norm(np.cross(T[:3, 2], axis)) < tol))

    def _pair_at(self, T, i, j):
        self.place(T, i)
        self.place(T, j)
        return self.fcl_distance(self.prim_obj[i], self.prim_obj[j])

    def _invariant(self, dist_at):
        d = np.array([dist_at(T) for T in self._probe_T])
        return float(d.min()) if d.max() - d.min() < INVARIANT_TOLERANCE else np.nan

    def env_invariant(self, obstacle, obj):
        """(P,) constant FCL distance of each primitive to a static obstacle, NaN where it varies."""
        key = (type(obstacle).__name__, tuple(np.round(np.asarray(obstacle.center, float), 9)),
               tuple(np.round(np.ravel(getattr(obstacle, "size", getattr(obstacle, "radius", 0.0))), 9)),
               tuple(np.round(np.ravel(getattr(obstacle, "rotation", np.eye(3))), 9)))
        if key not in self._env_invariant_cache:
            def at(T, p):
                self.place(T, p)
                return self.fcl_distance(self.prim_obj[p], obj)
            self._env_invariant_cache[key] = np.array(
                [self._invariant(lambda T, p=p: at(T, p)) for p in range(len(self.prim_obj))])
        return self._env_invariant_cache[key]

    def sphere_centers(self, T):
        return self.kin.points(T, self.spheres.body, self.spheres.local)

    def self_capsule_bounds(self, T, n=None, k=None):
        """Lower bounds of the self pairs' distances from the primitives' capsules: (N, pairs),
        or for the (sample n, pair k) entries given."""
        A = self.kin.points(T, self.prim_body, self.cap_a)
        B = self.kin.points(T, self.prim_body, self.cap_b)
        i, j = self.self_prim_pairs.T
        if n is None:
            return segment_distance(A[:, i], B[:, i], A[:, j], B[:, j]) - self.cap_r[i] - self.cap_r[j]
        i, j = i[k], j[k]
        return segment_distance(A[n, i], B[n, i], A[n, j], B[n, j]) - self.cap_r[i] - self.cap_r[j]

    def place(self, T, p):
        """Put primitive p's FCL object at body transforms T (n_bodies, 4, 4)."""
        M = T[self.prim_body[p]] @ self.prim_T[p]
        self.prim_obj[p].setTransform(fcl.Transform(M[:3, :3], M[:3, 3]))

    def fcl_distance(self, a, b):
        return fcl.distance(a, b, self._req, fcl.DistanceResult())

    def reach(self, T):
        """(N, S, dof) bound of each body sphere's distance (plus radius) to the origin of every
        joint that moves it (0 for the joints that do not), at body transforms T (N, ...)."""
        X = self.sphere_centers(T)                                    # (N, S, 3)
        _, origins = self.kin.joint_frames(T)                         # (N, dof, 3)
        # |x - o|^2 by a matrix product (no (N, S, dof, 3) temporary); 1e-9 m covers rounding
        d2 = ((X * X).sum(-1)[:, :, None] + (origins * origins).sum(-1)[:, None, :]
              - 2.0 * X @ np.swapaxes(origins, 1, 2))
        d = np.sqrt(np.maximum(d2, 0.0)) + (self.spheres.radius[:, None] + 1e-9)
        distal = self.spheres.body[:, None] > np.arange(self.kin.dof)[None, :]      # (S, dof)
        return np.where(distal[None], d, 0.0)

    def sphere_motion(self, qa, qb, reach_a, reach_b, per_joint=False):
        """Upper bound (M, S) of how far any point of each body sphere moves along the joint-space
        segments qa -> qb (M, dof), from the spheres' reach (see ``reach``) at both ends; with
        ``per_joint`` the bound's terms (M, S, dof), joint by joint.

        A point moves at most sum_j |dq_j| R_j, with R_j its distance to joint j's origin. That
        distance is only changed by the joints after j, so over the segment
        R_j <= (its value at either end) + sum_{k>j} |dq_k| lever_k."""
        dq = np.abs(np.asarray(qb, float) - np.asarray(qa, float))    # (M, dof)
        moved = dq * self.lever
        later = np.cumsum(moved[:, ::-1], axis=1)[:, ::-1] - moved    # sum over k > j
        R = np.minimum(reach_a, reach_b) + later[:, None, :]          # (M, S, dof)
        terms = R * dq[:, None, :]
        return terms if per_joint else terms.sum(axis=-1)

    def self_pair_motion(self, terms):
        """(M, pairs) bound of the relative motion of each self pair's primitives, from
        ``sphere_motion(..., per_joint=True)``: only the joints between the two bodies move one
        relative to the other (the joints before both move them together), so the points of
        the distal primitive move at most the sum of those joints' terms in the other's frame."""
        i, j = self.self_prim_pairs.T
        near, far = np.minimum(self.prim_body[i], self.prim_body[j]), np.maximum(self.prim_body[i], self.prim_body[j])
        distal = np.where(self.prim_body[i] >= self.prim_body[j], i, j)
        # suffix sums over the joints: from joint k on (joint k moves the bodies after k)
        suffix = np.cumsum(terms[..., ::-1], axis=-1)[..., ::-1]        # (M, S, dof)
        suffix = np.concatenate([suffix, np.zeros(suffix.shape[:-1] + (1,))], axis=-1)
        sph, mask = self.prim_sph[distal], self.prim_sph_mask[distal]  # (pairs, kmax)
        start = near + self.self_pair_symmetric                         # first joint that matters
        v = suffix[:, sph, start[:, None]]                              # (M, pairs, kmax)
        return np.where(mask[None] & (far > near)[:, None][None], v, 0.0).max(axis=-1)

    def primitive_motion(self, sphere_motion):
        """(M, P) the largest sphere motion of each collision primitive (its spheres cover it)."""
        m = sphere_motion[:, self.prim_sph]                           # (M, P, kmax)
        return np.where(self.prim_sph_mask[None], m, 0.0).max(axis=-1)

    def segment_motion(self, traj):
        """Upper bound (K-1,) of how far any point of the arm moves along each segment of the
        waypoints ``traj`` (linear in joint space); see ``sphere_motion``."""
        traj = np.asarray(traj, float)
        R = self.reach(self.kin.body_transforms(traj))
        return self.sphere_motion(traj[:-1], traj[1:], R[:-1], R[1:]).max(axis=1)

    def dense_path(self, traj, resolution, segments=None, motion=None):
        """Waypoints linearly interpolated so that no point of the arm moves more than
        ``resolution`` (m) between consecutive samples (see segment_motion). With
        ``segments`` (bool per segment) only those are subdivided; ``motion``: segment_motion
        of traj when already computed."""
        traj = np.asarray(traj, float)
        if len(traj) < 2:
            return traj.copy()
        disp = self.segment_motion(traj) if motion is None else motion
        m = np.maximum(1, np.ceil(np.asarray(disp) / resolution).astype(int))
        if segments is not None:
            m = np.where(segments, m, 1)
        seg = np.repeat(np.arange(len(m)), m)                       # segment of each new sample
        u = (np.arange(m.sum()) - np.repeat(np.cumsum(m) - m, m) + 1) / m[seg]   # (0, 1]
        return np.vstack([traj[:1], traj[seg] + u[:, None] * (traj[seg + 1] - traj[seg])])


class Scene:
    """One planning problem's obstacles around a RobotCollision."""

    def __init__(self, robot, obstacles):
        self.robot = robot
        self.obstacles = obstacles if isinstance(obstacles, ObstacleSet) else ObstacleSet(*obstacles)
        self.env_obj = []
        for o in self.obstacles.items:
            if isinstance(o, SphereObstacle):
                g, R = fcl.Sphere(o.radius), np.eye(3)
            else:
                g, R = fcl.Box(*o.size), o.rotation
            self.env_obj.append(fcl.CollisionObject(g, fcl.Transform(R, np.asarray(o.center, float))))
        self.static = np.array([o.group == "static" for o in self.obstacles.items], bool)
        mounted = np.isin(robot.prim_body, FIXED_TO_MOUNT_BODIES)
        self.pair_mask = ~(mounted[:, None] & self.static[None, :])    # (P, O) checked pairs
        # constant-distance (primitive, static obstacle) pairs: value once, out of the search
        self.env_const = np.full(self.pair_mask.shape, np.nan)
        for o, item in enumerate(self.obstacles.items):
            if self.static[o]:
                self.env_const[:, o] = robot.env_invariant(item, self.env_obj[o])
        self.env_const[~self.pair_mask] = np.nan
        self.search_mask = self.pair_mask & np.isnan(self.env_const)
        ob = self.obstacles
        self.sphere_set, self.box_set = ObstacleSet(ob.spheres, []), ObstacleSet([], ob.boxes)
        if len(ob.spheres):
            self.union_c = ob.sc.mean(axis=0)
            self.union_r = float((np.linalg.norm(ob.sc - self.union_c, axis=1) + ob.sr).max())

    # ------------------------------------------------------------ lower bounds (numpy)
    def env_bounds(self, T, cutoff):
        """Lower bounds (N, P, O) of primitive-obstacle distances, and which are refined (the
        coarse bounding-sphere bound is refined with the body spheres below ``cutoff``)."""
        r = self.robot
        Pc = r.kin.points(T, r.prim_body, r.prim_center)                # (N, P, 3)
        obs = self.obstacles
        ns = len(obs.spheres)
        if ns > 4:
            # the sphere obstacles (the person's many spheres) first as one enclosing sphere:
            # rows far from it keep that bound, only near rows get the individual distances
            d = np.empty(Pc.shape[:2] + (len(obs),))
            d[..., ns:] = self.box_set.point_distance(Pc, grad=False)[0] if len(obs.boxes) else 0.0
            u = np.linalg.norm(Pc - self.union_c, axis=-1) - self.union_r        # (N, P)
            d[..., :ns] = u[..., None]
            near = u - r.prim_rho[None, :] < cutoff
            if np.any(near):
                d[near, :ns] = self.sphere_set.point_distance(Pc[near], grad=False)[0]
        else:
            d, _ = obs.point_distance(Pc, grad=False)
        lb = np.where(self.search_mask[None], d - r.prim_rho[None, :, None], np.inf)
        refined = ~np.isfinite(lb)
        n, p, o = np.nonzero(lb < cutoff)
        if len(n):
            lb[n, p, o] = np.maximum(lb[n, p, o], self.fine_env(T, n, p, o))
            refined[n, p, o] = True
        return lb, refined

    def fine_env(self, T, n, p, o):
        """Body-sphere bound of the (sample, primitive, obstacle) triples."""
        r = self.robot
        sph = r.prim_sph[p]                                            # (M, k)
        Tb = T[n, r.prim_body[p]]                                       # (M, 4, 4)
        x = r.spheres.local[sph] @ np.swapaxes(Tb[:, :3, :3], 1, 2) + Tb[:, None, :3, 3]
        d, _ = self.obstacles.pair_distance(x, o)
        d = np.where(r.prim_sph_mask[p], d - r.spheres.radius[sph], np.inf)
        return d.min(axis=1)

    def self_bounds(self, T, cutoff=np.inf, pairs=None):
        """Lower bounds (N, pairs) of the self-collision primitive pairs (capsules: tighter
        than the body spheres for the arm's cylinders); ``pairs``: only these pair indices."""
        r = self.robot
        pairs = np.arange(len(r.self_prim_pairs)) if pairs is None else np.asarray(pairs, int)
        if not len(pairs):
            return np.full((len(T), 0), np.inf)
        # coarse filter by bounding spheres, capsule distances for the pairs that pass it
        Pc = r.kin.points(T, r.prim_body, r.prim_center)
        i, j = r.self_prim_pairs[pairs].T
        lb = np.linalg.norm(Pc[:, i] - Pc[:, j], axis=-1) - r.prim_rho[i] - r.prim_rho[j]
        lb[:, ~np.isnan(r.self_invariant[pairs])] = np.inf
        n, k = np.nonzero(lb < cutoff)
        if len(n):
            lb[n, k] = np.maximum(lb[n, k], r.self_capsule_bounds(T, n, pairs[k]))
        return lb

    # ------------------------------------------------------------ exact queries (FCL)
    @staticmethod
    def _branch_and_bound(lb, exact, threshold, tolerance, refine=None, refined=None):
        """min of exact(flat index) over lb's entries, pruned by the bounds.

        Every entry with a bound below ``threshold`` is evaluated until one is found below it;
        beyond that the search stops once the bound is within ``tolerance`` of the best.
        ``refine(flat indices, hi) -> tighter bounds`` is applied to entries whose bound is still
        coarse (``refined`` False) before they may be evaluated exactly; it may stop refining
        an entry once its bound reaches ``hi``."""
        flat = np.array(lb, float).reshape(-1)
        best, arg, calls = np.inf, -1, 0
        if flat.size == 0:
            return best, arg, calls
        done = np.ones(flat.size, bool) if refined is None else np.array(refined).reshape(-1)
        # 1. the smallest bound, refined, evaluated: an upper bound of the minimum
        while True:
            f = int(np.argmin(flat))
            if not np.isfinite(flat[f]):
                return best, arg, calls
            if done[f]:
                break
            hi = flat[f] + REFINE_CUTOFF
            batch = np.flatnonzero(~done & (flat < hi))
            flat[batch] = np.maximum(flat[batch], refine(batch, hi))
            done[batch] = True
        best, arg, calls = exact(f), f, 1
        if best < threshold:
            return best, arg, calls
        # 2. only entries whose bound is below that value can matter: refine them, then
        #    evaluate in increasing order of bound
        cand = np.flatnonzero(flat < best)
        cand = cand[cand != f]
        todo = cand[~done[cand]]
        if len(todo):
            flat[todo] = np.maximum(flat[todo], refine(todo, best))
            cand = cand[flat[cand] < best]
        for g in cand[np.argsort(flat[cand], kind="stable")]:
            if flat[g] >= best - tolerance and flat[g] >= threshold:
                break
            d = exact(int(g))
            calls += 1
            if d < best:
                best, arg = d, int(g)
                if best < threshold:
                    break
        return best, arg, calls

    def check(self, Q, thresholds=(-np.inf, -np.inf, -np.inf), tolerance=REPORT_TOLERANCE,
              Q_self=None, self_pairs=None, _known=None):
        """Exact-within-``tolerance`` FCL minima over configurations Q (N, dof), per group
        (person, static, self). A group's search stops at the first distance found below its
        threshold (the reported minimum is then an upper bound: enough to reject). ``Q_self``:
        other configurations for the self-collision part (default Q); ``self_pairs``: only
        these self pair indices are searched there (the others are known to be clear).
        ``_known``: (T, env lower bounds, refined, T of Q_self, self lower bounds) already
        computed for Q and Q_self with this check's cutoffs (``_certify``'s)."""
        Q = np.atleast_2d(np.asarray(Q, float))
        r = self.robot
        T = r.kin.body_transforms(Q) if _known is None else _known[0]
        tp, ts, tself = thresholds
        cutoff = max(t for t in (tp, ts, 0.0) if np.isfinite(t)) + REFINE_CUTOFF
        O = len(self.env_obj)
        P = len(r.prim_obj)
        placed = {}

        def put(n, p):
            if placed.get(p) != n:
                r.place(T[n], p)
                placed[p] = n

        calls, out = 0, {}
        if _known is not None:
            lb, refined = _known[1].copy(), _known[2].copy()
        elif O:
            lb, refined = self.env_bounds(T, cutoff)
        else:
            lb, refined = np.full((len(Q), P, 0), np.inf), np.ones((len(Q), P, 0), bool)
        Pc = r.kin.points(T, r.prim_body, r.prim_center)

        for group, thr, mask in (("person", tp, ~self.static), ("static", ts, self.static)):
            cols = np.flatnonzero(mask)               # this group's obstacles only
            G = len(cols)
            if not G:
                out[group] = (np.inf, -1)
                continue

            def env_exact(f, cols=cols, G=G):
                n, rest = divmod(f, P * G)
                p, o = divmod(rest, G)
                put(n, p)
                return r.fcl_distance(r.prim_obj[p], self.env_obj[cols[o]])

            def refine(flat_idx, hi, cols=cols, G=G):
                n, rest = np.divmod(flat_idx, P * G)
                p, o = np.divmod(rest, G)
                o = cols[o]
                # the primitive's own bounding sphere first, its body spheres only where needed
                d, _ = self.obstacles.pair_distance(Pc[n, p][:, None, :], o)
                d = d[:, 0] - r.prim_rho[p]
                low = d < hi
                if np.any(low):
                    d[low] = np.maximum(d[low], self.fine_env(T, n[low], p[low], o[low]))
                return d

            best, arg, c = self._branch_and_bound(lb[:, :, cols], env_exact, thr, tolerance, refine,
                                                  refined[:, :, cols])
            if arg >= 0:                              # back to (sample, primitive, obstacle) of all
                n, rest = divmod(arg, P * G)
                pp, oo = divmod(rest, G)
                arg = n * P * O + pp * O + int(cols[oo])
            const = np.where(mask[None, :], self.env_const, np.nan)
            if np.any(~np.isnan(const)) and np.nanmin(const) < best:
                pp, oo = np.unravel_index(np.nanargmin(const), const.shape)
                best, arg = float(const[pp, oo]), int(pp * O + oo)     # sample 0
            out[group] = (best, arg)
            calls += c
        closest = min(out.values(), key=lambda v: v[0])
        sample, link, obst = -1, "", ""
        if closest[1] >= 0:
            sample, rest = divmod(closest[1], P * O)
            p, o = divmod(rest, O)
            link, obst = r.prim_link[p], self.obstacles.items[o].name
        if Q_self is not None:
            T = r.kin.body_transforms(np.atleast_2d(np.asarray(Q_self, float))) if _known is None else _known[3]
            placed.clear()
        spairs = np.arange(len(r.self_prim_pairs)) if self_pairs is None else np.asarray(self_pairs, int)
        if _known is not None and self_pairs is None:
            slb = _known[4].copy()
        else:
            slb = self.self_bounds(T, max(tself, 0.0) + REFINE_CUTOFF, spairs)
        npairs = slb.shape[1]

        def self_exact(f):
            n, k = divmod(f, npairs)
            i, j = r.self_prim_pairs[spairs[k]]
            put(n, i)
            put(n, j)
            return r.fcl_distance(r.prim_obj[i], r.prim_obj[j])

        sbest, _, sc = self._branch_and_bound(slb, self_exact, tself, SELF_REPORT_TOLERANCE)
        if np.any(~np.isnan(r.self_invariant)):
            sbest = min(sbest, float(np.nanmin(r.self_invariant)))
        return Verification(float(out["person"][0]), float(out["static"][0]), float(sbest),
                            sample, link, obst, calls + sc, len(Q))

    def verify_path(self, traj, resolution, thresholds, tolerance=REPORT_TOLERANCE, adaptive=False):
        """check() over the dense interpolation of waypoints ``traj`` (``RobotCollision.dense_path``:
        no point of the arm moves more than ``resolution`` between consecutive samples).

        ``adaptive``: dense samples proven clear by bounds are not checked with FCL. On a
        stretch of the path between two samples where no point of primitive p moves more than
        D_p, the distance of p to a (static) obstacle never drops below (l_a + l_b - D_p) / 2,
        l_a and l_b lower bounds at the ends (the body-sphere bounds); for two links the
        relative motion is at most D_i + D_j. A stretch whose bounds exceed the thresholds for
        every pair this way is clear; the others are bisected over the dense samples (``_certify``)
        down to neighbouring samples, which are then checked with FCL, with the waypoints. The
        thresholds are decided as strictly as without ``adaptive`` (every dense sample is
        checked or proven clear); the minima reported are over the samples FCL checked."""
        traj = np.asarray(traj, float)
        if not adaptive or len(traj) < 2 or not all(np.isfinite(thresholds)):
            return self.check(self.robot.dense_path(traj, resolution), thresholds, tolerance)
        Q, env, slf, known = self._certify(traj, resolution, thresholds)
        # the checked samples' transforms and bounds were computed by _certify: reused
        T, lb, refined, T_self, slb = known
        return self.check(Q[env], thresholds, tolerance, Q_self=Q[slf],
                          _known=(T[env], lb[env], refined[env], T[slf], slb[slf]))

    def _certify(self, traj, resolution, thresholds):
        """(dense samples Q (N, dof), bool (N,) samples that need the FCL check against the
        obstacles, the same for the self pairs, (body transforms, env_bounds' lower bounds
        and refined flags, self_bounds) (N, ...), valid at those samples): the waypoints and
        both ends of every pair of neighbouring samples that the bounds could not prove clear."""
        r = self.robot
        tp, ts, tself = thresholds
        T0 = r.kin.body_transforms(traj)
        R0 = r.reach(T0)
        D0 = r.sphere_motion(traj[:-1], traj[1:], R0[:-1], R0[1:]).max(axis=1)
        m = np.maximum(1, np.ceil(D0 / resolution).astype(int))          # dense steps per segment
        Q = r.dense_path(traj, resolution, motion=D0)
        N = len(Q)
        first = np.r_[0, np.cumsum(m)]                                    # waypoint w at Q[first[w]]
        thr = np.where(self.static, ts, tp)                               # (O,)
        cutoff = max(tp, ts, 0.0) + REFINE_CUTOFF
        cache = {}                      # per node: body transforms, reach, bounds minus thresholds
        for what, val in (("T", T0), ("reach", R0)):
            cache[what] = [np.zeros(N, bool), np.empty((N,) + val.shape[1:])]
            cache[what][0][first], cache[what][1][first] = True, val

        def nodes(idx, what):
            """``what`` ("T", "reach", "env", "self") at dense samples idx, computed once."""
            store = cache.get(what)
            if store is None:
                store = cache[what] = [np.zeros(N, bool), None]
            new = np.unique(idx[~store[0][idx]])
            if len(new):
                if what == "T":
                    val = r.kin.body_transforms(Q[new])
                elif what == "reach":
                    val = r.reach(nodes(new, "T"))
                elif what == "env":
                    lb, refined = self.env_bounds(nodes(new, "T"), cutoff)
                    val = lb - thr
                    raw = cache.setdefault("env_raw", [np.empty((N,) + lb.shape[1:]),
                                                       np.zeros((N,) + lb.shape[1:], bool)])
                    raw[0][new], raw[1][new] = lb, refined
                else:
                    raw = self.self_bounds(nodes(new, "T"), max(tself, 0.0) + REFINE_CUTOFF)
                    val = raw - tself
                    keep = cache.setdefault("self_raw", np.empty((N,) + raw.shape[1:]))
                    keep[new] = raw
                if store[1] is None:
                    store[1] = np.empty((N,) + val.shape[1:])
                store[1][new] = val
                store[0][new] = True
            return store[1][idx]

        def terms(lo, hi):
            return r.sphere_motion(Q[lo], Q[hi], nodes(lo, "reach"), nodes(hi, "reach"), per_joint=True)

        # each test returns, per stretch, how many times too long it is to be proven clear
        # (<= 1: proven; inf: an end's bound is below the threshold)
        def need(motion, margin):
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(margin > 0, motion / np.where(margin > 0, margin, 1.0), np.inf).max(axis=1)

        def env_need(lo, hi):
            if not len(self.env_obj):
                return np.zeros(len(lo))
            nodes(np.concatenate([lo, hi]), "env")          # both ends in one batch
            Dp = r.primitive_motion(terms(lo, hi).sum(axis=-1))                     # (M, P)
            return need(Dp, (nodes(lo, "env") + nodes(hi, "env")).min(axis=2))

        exact = {}                      # (sample, self pair) -> FCL distance minus threshold

        def exact_self(n, k):
            out = np.empty(len(n))
            for e, (a, b) in enumerate(zip(n, k)):
                if (a, b) not in exact:
                    i, j = r.self_prim_pairs[b]
                    T = nodes(np.array([a]), "T")[0]
                    r.place(T, i)
                    r.place(T, j)
                    exact[a, b] = r.fcl_distance(r.prim_obj[i], r.prim_obj[j]) - tself
                out[e] = exact[a, b]
            return out

        def self_need(lo, hi):
            if not len(r.self_prim_pairs):
                return np.zeros(len(lo))
            nodes(np.concatenate([lo, hi]), "self")
            Dr = r.self_pair_motion(terms(lo, hi))                                  # (M, pairs)
            ma, mb = nodes(lo, "self"), nodes(hi, "self")
            # the capsules are loose at the housings' flat ends, which sit close by design:
            # where they do not prove a pair clear, the ends' FCL distances may
            s_, k_ = np.nonzero(ma + mb <= Dr)
            if len(s_):
                ma[s_, k_] = exact_self(lo[s_], k_)
                mb[s_, k_] = exact_self(hi[s_], k_)
            return need(Dr, ma + mb)

        out = []
        for need_fn in (env_need, self_need):
            checked = np.zeros(N, bool)
            checked[first] = True
            lo, hi = first[:-1], first[1:]                                # stretches [lo, hi]
            while len(lo):
                f = need_fn(lo, hi)
                L = hi - lo
                leaf = (f > 1) & (L == 1)
                checked[lo[leaf]] = checked[hi[leaf]] = True
                split = (f > 1) & (L > 1)
                lo, L, f = lo[split], L[split], f[split]
                # into k parts, k from how much too long the stretch is (a little more, as the
                # parts' bounds are not known yet); all the dense samples when an end is close
                k = np.minimum(L, np.ceil(1.3 * np.minimum(f, 1e6))).astype(int)
                k = np.maximum(k, 2)
                rep = np.repeat(np.arange(len(lo)), k)
                j = np.arange(k.sum()) - np.repeat(np.cumsum(k) - k, k)
                lo, hi = lo[rep] + (j * L[rep]) // k[rep], lo[rep] + ((j + 1) * L[rep]) // k[rep]
            out.append(checked)
        env, slf = out
        O, P = len(self.env_obj), len(r.prim_obj)
        if "env_raw" in cache:
            lb, refined = cache["env_raw"]
        else:                            # no obstacles: empty bounds
            lb, refined = np.full((N, P, O), np.inf), np.ones((N, P, O), bool)
        slb = cache.get("self_raw")
        if slb is None:
            slb = np.full((N, len(r.self_prim_pairs)), np.inf)
        T = cache["T"][1]
        return Q, env, slf, (T, lb, refined, T, slb)

    def spheres_within(self, q, threshold):
        """Indices (into ``obstacles.spheres``) of the sphere obstacles the arm at q is at most
        ``threshold`` from (FCL signed distance), in one pass over this scene: the bounds of
        every (primitive, sphere) pair first, FCL only on the pairs whose bound is within the
        threshold, a sphere's search ending at its first distance within it."""
        ns = len(self.obstacles.spheres)
        if not ns:
            return []
        r = self.robot
        T = r.kin.body_transforms(np.atleast_2d(np.asarray(q, float)))
        lb, _ = self.env_bounds(T, threshold + REFINE_CUTOFF)
        out = []
        placed = set()
        for o in range(ns):
            for p in np.argsort(lb[0, :, o], kind="stable"):
                if not lb[0, p, o] <= threshold:
                    break                   # the bounds of the rest are larger still
                if p not in placed:
                    r.place(T[0], p)
                    placed.add(p)
                if r.fcl_distance(r.prim_obj[p], self.env_obj[o]) <= threshold:
                    out.append(o)
                    break
        return out

    def distance(self, q):
        """Smallest FCL signed distance from the arm at q to any obstacle (m)."""
        return self.check(q).min_distance

    def in_collision(self, q, person_clearance=0.0, static_clearance=0.0, self_clearance=0.0):
        """True when q is closer than the clearances to the person, the static world or itself."""
        v = self.check(q, (person_clearance, static_clearance, self_clearance))
        return (v.person_distance <= person_clearance or v.static_distance <= static_clearance
                or v.self_distance <= self_clearance)


def get_collision_fn(scene, person_clearance=0.0, static_clearance=0.0, self_clearance=0.0):
    """collision_fn(q) -> True when q violates a clearance (pybullet-planning style closure)."""
    return lambda q: scene.in_collision(q, person_clearance, static_clearance, self_clearance)


def get_distance_fn(scene):
    """distance_fn(q) -> smallest FCL signed distance (m) from the arm to the obstacles."""
    return scene.distance


__all__ = ["RobotCollision", "Scene", "Verification", "get_collision_fn", "get_distance_fn",
           "DEFAULT_SELF_PAIRS", "BoxObstacle", "SphereObstacle"]
