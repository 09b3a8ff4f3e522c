"""continuous_intention (ours, issue 12): continuous, object-agnostic evidence fused by a sticky
HMM over the target, every setting fitted on the train split, with bounded unsupervised
adaptation to the person in front of the camera.

Per frame and object i, with g_i = object i's grasp point (where the person's wrist comes to rest
when they take it, fitted on the train reaches: GraspModel), a feature vector x_i made of
piecewise-linear ("hat") bases of
  - the distance |g_i - w| (log scale), alone and times how far the hand has moved since the
    trajectory began (a hand that has not left its start is not at its target);
  - the distance beyond the closest object's;
  - cos beta_i (velocity against the direction to g_i) times the speed in units of the at-rest
    speed noise (von Mises-like: the concentration grows with the speed);
  - the approach rate (velocity toward g_i over the distance, 1/s), once the hand moves;
  - the displacement over the last `long_window_s`: its cosine to g_i and the fraction of the
    distance to g_i it covered (the reach so far);
  - the velocity and displacement cosines again in the horizontal plane (a reach lifts the hand
    on its way, so its direction over the table is the steadier evidence);
  - the head angle theta_i; the head's turn toward object i (the cosine between the head
    direction's rate of change and the way toward i, its concentration growing with the turn
    rate: features.Frame.turn) and the relative head angle again, weighted by the turn rate (a
    head sweeping over an object on its way to another is not looking at it);
  - the hand state with the affordance of object i.
Nothing is indexed by object identity: any number of objects, objects never seen in training.
The score s_i = w . x_i is a conditional logit (softmax over the objects) fitted by L-BFGS on the
labelled train frames (L2 penalty). The posterior is an HMM filter with a sticky transition:
    post_t ~ ((1 - eps) post_{t-1} + eps / n) * exp(lam * s_t),
so an intent switch is followed. The switch rate eps is a pair: eps_rest while the hand is at rest
(its speed observed and under REST_SPEED x the at-rest noise) and eps while it moves or is not
seen; an intent is formed while the hand rests, so there the filter forgets faster (eps_rest >=
eps): evidence gathered in the still lead before a reach, when the person has no target yet,
would otherwise build a confident posterior that the first frames of the intent must overturn.
A frame whose scores are the same for every object (nothing
observed: the wrist lost, out of view) carries no evidence and leaves the posterior as it was
(no_evidence): mixed toward uniform at every such frame, a chosen eps of 0.2 turned a
half-second dropout into a uniform posterior. lam (tempering for frame-to-frame correlated evidence), eps, eps_rest, the
velocity window and the grasp-point model (a constant offset, or a step toward a fitted person
point: GraspModel) are chosen by grouped cross-validation on the train split (held-out per-frame
accuracy minus EARLY_WEIGHT x the early fraction, ties by the mean log-probability of the true
target).

Adaptation (on by default, `adapt=False` turns it off): when the hand comes to rest after a
reach, the object the posterior favoured while the hand moved (mean >= ADAPT_CONFIDENCE) is taken
as the one reached, and the person's shift of the grasp points moves toward the observed rest point, and their speed scale toward the ratio of
their peak speed to the train people's; both are bounded (ADAPT_MAX_OFFSET_M, ADAPT_SPEED_RANGE)
so they cannot run away, and need no labels.
"""
import math
from bisect import bisect_right

import numpy as np

from .dataset import AFFORDANCES
from .features import check_feature_params
from .models import parse_modalities

METHOD = "continuous_intention"

DIST_KNOTS = np.log((0.02, 0.04, 0.08, 0.16, 0.32, 0.64))     # log m
REL_KNOTS = (0.0, 0.02, 0.05, 0.1, 0.2, 0.4)                   # m beyond the closest object
SPEED_KNOTS = (0.0, 0.5, 1.0, 2.0, 4.0, 8.0)                   # x at-rest speed noise
RATE_KNOTS = (-4.0, -1.0, 0.0, 1.0, 2.0, 4.0, 8.0)             # 1/s
DISP_KNOTS = (0.0, 0.02, 0.05, 0.1, 0.2)                       # m over the long window
PROGRESS_KNOTS = (-1.0, -0.25, 0.0, 0.25, 0.5, 1.0, 2.0)       # fraction of the distance
HEAD_KNOTS = np.radians((0.0, 5.0, 10.0, 20.0, 40.0, 80.0, 180.0))
TURN_KNOTS = (0.0, 0.25, 0.5, 1.0, 2.0, 4.0)                   # rad/s, the head's turn rate
TURN_SCALE = 1.0             # rad/s: a head turning this fast counts as turning
MOVED_SCALE_M = 0.1          # the hand counts as having left its start at 10 cm
REL_ANGLE_KNOTS = np.radians((0.0, 3.0, 7.0, 15.0, 30.0, 60.0, 180.0))   # beyond the closest object's
BLOCKS = (("dist", 6), ("dist_moved", 6), ("rel", 6), ("cos_speed", 6), ("rel_beta", 7), ("rel_beta_fast", 7),
          ("rate", 7), ("cos_long", 5), ("progress", 7), ("head", 7), ("rel_theta", 7),
          ("hand", 3 * len(AFFORDANCES) * 2), ("cos_xy", 6), ("rel_beta_xy", 7), ("cos_long_xy", 5),
          ("head_turn", 6), ("rel_theta_turn", 7))
BLOCK_MODALITY = {"head": "head", "hand": "hand", "head_turn": "head", "rel_theta_turn": "head"}   # the rest: the wrist
N_FEATURES = sum(k for _, k in BLOCKS)
LAMBDAS = (0.3, 1.0, 3.0, 10.0)
EPSILONS = (1e-4, 1e-3, 0.01, 0.05, 0.2, 0.5, 1.0)   # 1.0: no memory
L2 = 1.0
MAX_TRAIN_FRAMES = 8000
MAX_ALTERNATIVES = 16
ADAPT_CONFIDENCE = 0.8     # mean posterior of the reach's object while the hand moved
ADAPT_RATE = 0.3
ADAPT_MAX_OFFSET_M = 0.08
ADAPT_SPEED_RANGE = (0.6, 1.6)
REST_TIME_S = 0.1          # s the hand must stay slow before a rest counts
REST_SPEED = 2.0           # x the at-rest speed noise: slower counts as at rest
WINDOW_TIMES_S = (2 / 30, 4 / 30, 8 / 30)      # velocity windows tried by the cross-validation
GRASP_KINDS = ("constant", "radial")            # grasp-point models tried by the cross-validation


SMALL_N = 16     # up to this many objects a step runs in plain floats (scores_one)


def _table(knots, values):
    """A piecewise-linear function for `_lookup`: (knots, values, slopes, first knot, last
    knot); the slope past the last knot is 0 (np.interp's clamping), so a lookup that clamps
    only below (x = max(x, first knot)) is right above the last knot too."""
    k = tuple(float(x) for x in knots)
    v = tuple(float(x) for x in values)
    s = tuple((v[j + 1] - v[j]) / (k[j + 1] - k[j]) for j in range(len(k) - 1)) + (0.0,)
    return k, v, s, k[0], k[-1]


def _lookup(x, table):
    """np.interp(x, knots, values) for one x, on a `_table`."""
    k, v, s, k0, kl = table
    if x <= k0:
        return v[0]
    if x >= kl:
        return v[-1]
    j = bisect_right(k, x) - 1
    return v[j] + (x - k[j]) * s[j]


def hat(x, knots):
    """Piecewise-linear basis: (..., K) weights of x on the knots (clamped at the ends)."""
    knots = np.asarray(knots, float)
    x = np.clip(np.asarray(x, float), knots[0], knots[-1])
    j = np.clip(np.searchsorted(knots, x, side="right") - 1, 0, len(knots) - 2)
    lo, hi = knots[j], knots[j + 1]
    a = (x - lo) / (hi - lo)
    out = np.zeros(x.shape + (len(knots),))
    np.put_along_axis(out, j[..., None], (1.0 - a)[..., None], axis=-1)
    np.put_along_axis(out, (j + 1)[..., None], a[..., None], axis=-1)
    return out


class FrameArrays:
    """The inputs of the design matrix for F frames, as arrays (nan / -1 where unobserved)."""

    def __init__(self, frames):
        F = len(frames)
        self.wrist = np.full((F, 3), np.nan)
        self.velocity = np.full((F, 3), np.nan)
        self.displacement = np.full((F, 3), np.nan)
        self.moved = np.zeros(F)
        self.state = np.full(F, -1, np.int64)
        self.theta = [None] * F
        self.turn = [None] * F
        self.turn_speed = np.zeros(F)
        self.t = np.zeros(F)
        for k, f in enumerate(frames):
            self.t[k] = f.t
            if f.wrist is not None:
                self.wrist[k] = f.wrist
            if f.velocity is not None:
                self.velocity[k] = f.velocity
            if f.displacement is not None:
                self.displacement[k] = f.displacement
            self.moved[k] = f.moved
            if f.hand_ok:
                self.state[k] = f.state
            if f.head_ok:
                self.theta[k] = f.theta
                if f.turn is not None:
                    self.turn[k] = f.turn
                    self.turn_speed[k] = f.turn_speed


HAND_KNOTS = tuple(float(k) for k in range(3 * len(AFFORDANCES) * 2))   # one-hot as a hat basis
KNOTS = {"dist": DIST_KNOTS, "dist_moved": DIST_KNOTS, "rel": REL_KNOTS, "cos_speed": SPEED_KNOTS,
         "rel_beta": REL_ANGLE_KNOTS, "rel_beta_fast": REL_ANGLE_KNOTS, "rate": RATE_KNOTS,
         "cos_long": DISP_KNOTS, "progress": PROGRESS_KNOTS, "head": HEAD_KNOTS,
         "rel_theta": REL_ANGLE_KNOTS, "hand": HAND_KNOTS, "cos_xy": SPEED_KNOTS, "rel_beta_xy": REL_ANGLE_KNOTS,
         "cos_long_xy": DISP_KNOTS, "head_turn": TURN_KNOTS, "rel_theta_turn": REL_ANGLE_KNOTS}
COLUMNS = {}
_c = 0
for _name, _k in BLOCKS:
    assert len(KNOTS[_name]) == _k
    COLUMNS[_name] = slice(_c, _c + _k)
    _c += _k


def block_inputs(arr, goals, aff_idx, speed_ref, modalities, speed_scale=1.0):
    """Each block's scalar input and multiplier: {block: (x (F, n), m (F, n))}; the block's
    features are hat(x, KNOTS[block]) * m, so its score is m * interp(x, knots, weights)."""
    goals = np.asarray(goals, float)
    if goals.ndim == 2:
        goals = goals[None]                                     # the same goals every frame
    F, n = len(arr.t), goals.shape[1]
    out = {}
    one = np.ones((F, n))
    delta = goals - arr.wrist[:, None, :]                       # (F, n, 3)
    d = np.linalg.norm(delta, axis=2)
    okw = np.isfinite(d[:, :1]) & ("velocity" in modalities)    # (F, 1)
    dd = np.where(okw, np.maximum(np.nan_to_num(d, nan=1.0), 1e-3), 1.0)
    u = np.nan_to_num(delta) / dd[..., None]
    out["dist"] = (np.log(dd), one * okw)
    out["dist_moved"] = (np.log(dd), okw * np.clip(arr.moved / MOVED_SCALE_M, 0.0, 1.0)[:, None])
    out["rel"] = (dd - dd.min(axis=1, keepdims=True), one * okw)
    v = arr.velocity
    okv = okw & np.isfinite(v[:, :1])
    v = np.nan_to_num(v)
    sp = np.linalg.norm(v, axis=1)
    rel_speed = (sp / speed_ref)[:, None]
    along = np.einsum("fnk,fk->fn", u, v)
    cos = along / np.maximum(sp, 1e-9)[:, None]
    out["cos_speed"] = (np.broadcast_to(rel_speed, (F, n)), cos * okv)
    beta = np.arccos(np.clip(cos, -1.0, 1.0))
    rb = beta - beta.min(axis=1, keepdims=True)
    out["rel_beta"] = (rb, okv * np.clip(rel_speed - 1.0, 0.0, 1.0))
    out["rel_beta_fast"] = (rb, okv * np.clip(rel_speed / 4.0 - 1.0, 0.0, 1.0))
    out["rate"] = (along / np.maximum(dd, 0.03) / speed_scale, okv * np.clip(rel_speed - 1.0, 0.0, 1.0))
    D = arr.displacement
    okd = okw & np.isfinite(D[:, :1])
    D = np.nan_to_num(D)
    dn = np.linalg.norm(D, axis=1)
    al = np.einsum("fnk,fk->fn", u, D)
    out["cos_long"] = (np.broadcast_to(dn[:, None], (F, n)), okd * al / np.maximum(dn, 1e-9)[:, None])
    out["progress"] = (al / np.maximum(dd, 0.03) / speed_scale, okd * np.clip(dn / 0.03, 0.0, 1.0)[:, None])
    # the same in the horizontal plane: a reach lifts the hand on its way, so the direction of
    # motion over the table is the steadier evidence
    dxy = delta[..., :2]
    dxy_n = np.maximum(np.linalg.norm(np.nan_to_num(dxy), axis=2), 1e-3)
    uxy = np.nan_to_num(dxy) / dxy_n[..., None]
    vxy = v[:, :2]
    spxy = np.linalg.norm(vxy, axis=1)
    cxy = np.einsum("fnk,fk->fn", uxy, vxy) / np.maximum(spxy, 1e-9)[:, None]
    out["cos_xy"] = (np.broadcast_to((spxy / speed_ref)[:, None], (F, n)), cxy * okv)
    bxy = np.arccos(np.clip(cxy, -1.0, 1.0))
    out["rel_beta_xy"] = (bxy - bxy.min(axis=1, keepdims=True),
                          okv * np.clip(spxy / speed_ref - 1.0, 0.0, 1.0)[:, None])
    Dxy = D[:, :2]
    dnxy = np.linalg.norm(Dxy, axis=1)
    out["cos_long_xy"] = (np.broadcast_to(dnxy[:, None], (F, n)),
                          okd * np.einsum("fnk,fk->fn", uxy, Dxy) / np.maximum(dnxy, 1e-9)[:, None])
    if "head" in modalities:
        th = np.zeros((F, n))
        okh = np.zeros((F, 1))
        for k, t in enumerate(arr.theta):
            if t is not None:
                th[k] = t
                okh[k] = 1.0
        out["head"] = (th, one * okh)
        out["rel_theta"] = (th - th.min(axis=1, keepdims=True), one * okh)
        tc = np.zeros((F, n))
        for k, c in enumerate(arr.turn):
            if c is not None:
                tc[k] = c
        ts = arr.turn_speed[:, None]
        out["head_turn"] = (np.broadcast_to(ts, (F, n)), tc)
        out["rel_theta_turn"] = (th - th.min(axis=1, keepdims=True), okh * np.clip(ts / TURN_SCALE, 0.0, 1.0))
    if "hand" in modalities:
        oks = (arr.state >= 0)[:, None]
        moving = (np.isfinite(arr.velocity[:, 0]) & (sp > speed_ref))[:, None]
        cat = (np.maximum(arr.state, 0)[:, None] * len(AFFORDANCES) + aff_idx[None, :]) * 2 + moving
        out["hand"] = (cat.astype(float), one * oks)
    return out


def design(arr, goals, aff_idx, speed_ref, modalities, speed_scale=1.0):
    """Features (F, n, N_FEATURES) of F frames for n objects with goal points (n, 3) or (F, n, 3)."""
    F, n = len(arr.t), np.shape(goals)[-2]
    X = np.zeros((F, n, N_FEATURES))
    for name, (x, m) in block_inputs(arr, goals, aff_idx, speed_ref, modalities, speed_scale).items():
        X[:, :, COLUMNS[name]] = hat(x, KNOTS[name]) * m[..., None]
    return X


def block_scores(arr, goals, aff_idx, speed_ref, modalities, weights, speed_scale=1.0):
    """design(...) @ weights without building the features: (F, n) scores."""
    S = 0.0
    for name, (x, m) in block_inputs(arr, goals, aff_idx, speed_ref, modalities, speed_scale).items():
        S = S + m * np.interp(x, KNOTS[name], weights[COLUMNS[name]])
    return S


def fit_logit(X, y, l2=L2):
    """Conditional logit: w maximising sum log softmax(X w)[y] - l2/2 |w|^2 (L-BFGS)."""
    from scipy.optimize import minimize
    N = len(y)
    rows = np.arange(N)

    def f(w):
        S = X @ w
        m = S.max(axis=1, keepdims=True)
        E = np.exp(S - m)
        Z = E.sum(axis=1)
        P = E / Z[:, None]
        nll = -(S[rows, y] - m[:, 0] - np.log(Z)).sum() + 0.5 * l2 * w @ w
        G = np.einsum("fn,fnk->k", P, X) - X[rows, y].sum(axis=0) + l2 * w
        return nll, G

    res = minimize(f, np.zeros(X.shape[2]), jac=True, method="L-BFGS-B", options={"maxiter": 300})
    return res.x


GRASP_MIN_REACHES = 12     # fewer train reaches: one height for every affordance, no person point
PERSON_MIN_DIST_M = 0.2    # a person point is at least this far from every object
PERSON_SEARCH_M = 1.5      # ... and within this of the objects' bounding box


class GraspModel:
    """Where a person's wrist comes to rest when they take object i (object-agnostic, any layout):
        g_i = o_i + (c, 0) + a[aff_i] u_i + (0, 0, b[aff_i]),
    o_i the object's position, c a horizontal offset, b a height per affordance (a grasp from above
    ends higher than one from the side) and, when a person point p is fitted, a step a per
    affordance along u_i, the horizontal unit vector from the object toward p: the wrist stops on
    the person's side of what they take, about a hand's length short, so on a dense layout the
    offset turns with the direction the object is seen from. `fit` gives either the constant model
    (p None, a 0) or the radial one; fit_continuous chooses between them by cross-validation.
    A sharper grasp model is not always the better one: it makes the distance evidence sharper,
    and a new person whose grasp points differ pays for it until the adaptation has caught up."""

    def __init__(self, c=(0.0, 0.0), a=(0.0,) * len(AFFORDANCES), b=(0.0,) * len(AFFORDANCES), p=None):
        self.c = np.asarray(c, float).reshape(2)
        self.a = np.asarray(a, float).reshape(len(AFFORDANCES))
        self.b = np.asarray(b, float).reshape(len(AFFORDANCES))
        self.p = None if p is None else np.asarray(p, float).reshape(2)
        if self.p is None and np.any(self.a != 0):
            raise ValueError("grasp.a (a step toward the person) needs grasp.p (the person point)")

    def to_dict(self):
        return {"c": [float(v) for v in self.c], "a": [float(v) for v in self.a], "b": [float(v) for v in self.b],
                "p": None if self.p is None else [float(v) for v in self.p]}

    @classmethod
    def from_dict(cls, d):
        return cls(d["c"], d["a"], d["b"], d.get("p"))

    def finite(self):
        return all(np.all(np.isfinite(v)) for v in (self.c, self.a, self.b) + (() if self.p is None else (self.p,)))

    def goals(self, positions, aff_idx, shift=None):
        """(n, 3) goal points of objects at `positions` (n, 3) with affordance indices (n,)."""
        positions = np.asarray(positions, float).reshape(-1, 3)
        g = positions + np.array([self.c[0], self.c[1], 0.0]) + self.b[aff_idx][:, None] * np.array([0.0, 0.0, 1.0])
        if self.p is not None:
            g[:, :2] += self.a[aff_idx][:, None] * _toward(positions[:, :2], self.p)
        return g if shift is None else g + shift

    @classmethod
    def fit(cls, rests, radial=False):
        """rests: [(rest point (3,), object position (3,), affordance index)]. radial: fit the
        person point and the steps toward it (with GRASP_MIN_REACHES reaches to 3 or more places;
        else, or when no person point qualifies, the constant model)."""
        if not rests:
            return cls()
        R = np.array([r for r, _, _ in rests], float) - np.array([o for _, o, _ in rests], float)
        O = np.array([o for _, o, _ in rests], float)[:, :2]
        afs = np.array([af for _, _, af in rests], np.int64)
        if len(rests) < GRASP_MIN_REACHES:
            med = np.median(R, axis=0)
            return cls(med[:2], b=np.full(len(AFFORDANCES), med[2]))
        k = len(AFFORDANCES)
        b = np.array([np.median(R[afs == j, 2]) if np.any(afs == j) else np.median(R[:, 2]) for j in range(k)])
        r = R[:, :2]
        if radial and len(np.unique(np.round(O, 3), axis=0)) >= 3:
            p, c, a = _fit_radial(r, O, afs)
            if p is not None:
                return cls(c, a, b, p)
        return cls(np.median(r, axis=0), np.zeros(k), b)


def _toward(xy, p):
    """(n, 2) horizontal unit vectors from the points xy (n, 2) toward p (2,)."""
    d = np.asarray(p, float) - xy
    return d / np.maximum(np.linalg.norm(d, axis=-1, keepdims=True), 1e-9)


def _radial_lstsq(r, O, afs, P):
    """For candidate person points P (M, 2): least-squares c (M, 2) and a (M, k) of
    r ~ c + a[af] u(P), and the sum of squared residuals (M,)."""
    k = len(AFFORDANCES)
    N, M = len(r), len(P)
    d = P[:, None, :] - O[None]                                  # (M, N, 2)
    U = d / np.maximum(np.linalg.norm(d, axis=2, keepdims=True), 1e-9)
    A = np.zeros((M, N, 2, 2 + k))                               # rows x, y of each rest
    A[:, :, 0, 0] = 1.0
    A[:, :, 1, 1] = 1.0
    for j in range(k):
        A[..., 2 + j][:, afs == j] = U[:, afs == j]
    A = A.reshape(M, 2 * N, 2 + k)
    y = np.broadcast_to(r.reshape(1, 2 * N), (M, 2 * N))
    AtA = np.einsum("mij,mik->mjk", A, A) + 1e-6 * np.eye(2 + k)   # a tiny ridge: unused affordances
    x = np.linalg.solve(AtA, np.einsum("mij,mi->mj", A, y)[..., None])[..., 0]
    res = y - np.einsum("mij,mj->mi", A, x)
    return x[:, :2], x[:, 2:], (res * res).sum(axis=1)


def _fit_radial(r, O, afs):
    """(p, c, a) of the radial grasp model: p by a coarse-to-fine grid search over the plane
    around the objects (at least PERSON_MIN_DIST_M from each), c and a by least squares;
    (None, None, None) when no point qualifies."""
    lo, hi = O.min(axis=0) - PERSON_SEARCH_M, O.max(axis=0) + PERSON_SEARCH_M
    best, step = None, 0.1
    centre, half = (lo + hi) / 2, (hi - lo) / 2
    for _ in range(3):
        gx = np.arange(centre[0] - half[0], centre[0] + half[0] + 1e-9, step)
        gy = np.arange(centre[1] - half[1], centre[1] + half[1] + 1e-9, step)
        P = np.stack(np.meshgrid(gx, gy, indexing="ij"), axis=-1).reshape(-1, 2)
        P = P[np.linalg.norm(P[:, None] - O[None], axis=2).min(axis=1) >= PERSON_MIN_DIST_M]
        if not len(P):
            break
        c, a, sse = _radial_lstsq(r, O, afs, P)
        j = int(np.argmin(sse))
        if best is None or sse[j] < best[0]:
            best = (sse[j], P[j], c[j], a[j])
        centre, half, step = best[1], np.array([2 * step, 2 * step]), step / 5
    if best is None:
        return None, None, None
    return best[1], best[2], best[3]


def rest_points(frames_by_traj, labels_by_traj, positions, affordances):
    """Per train trajectory, its last labelled frame with the wrist seen: (wrist, object
    position, affordance index)."""
    out = []
    for frames, labels in zip(frames_by_traj, labels_by_traj):
        for k in range(len(frames) - 1, -1, -1):
            f, y = frames[k], labels[k]
            if f.wrist is not None and y:
                out.append((np.asarray(f.wrist), positions[y], affordances[y]))
                break
    return out


def peak_speeds(frames_by_traj):
    out = [max((f.speed for f in fr if f.velocity is not None), default=math.nan) for fr in frames_by_traj]
    out = [s for s in out if math.isfinite(s)]
    return float(np.median(out)) if out else math.nan


class ContinuousModel:
    kind = "continuous"

    def __init__(self, name, modalities, weights, grasp, lam, eps, speed_ref, peak_speed,
                 feature_params=None, front_end=None, eps_rest=None):
        self.name = name
        self.modalities = parse_modalities(modalities)
        self.weights = np.asarray(weights, float).reshape(N_FEATURES)
        self.grasp = grasp if isinstance(grasp, GraspModel) else GraspModel.from_dict(grasp)
        self.lam, self.eps = float(lam), float(eps)
        self.eps_rest = self.eps if eps_rest is None else float(eps_rest)
        self.speed_ref, self.peak_speed = float(speed_ref), float(peak_speed)
        bad = [k for k, ok in (("weights", np.all(np.isfinite(self.weights))), ("grasp", self.grasp.finite())) if not ok]
        if bad or not (self.lam > 0 and 0 <= self.eps <= 1 and 0 <= self.eps_rest <= 1 and self.speed_ref > 0):
            raise ValueError(f"continuous model: non-finite {', '.join(bad)} or lam {self.lam}, eps {self.eps}, "
                             f"eps_rest {self.eps_rest}, speed_ref {self.speed_ref} out of range (need lam > 0, "
                             f"0 <= eps, eps_rest <= 1, speed_ref > 0)")
        self.feature_params = check_feature_params(feature_params or {})
        self.front_end = front_end

    def to_dict(self):
        d = {"kind": self.kind, "name": self.name, "modalities": list(self.modalities),
             "n_features": N_FEATURES, "weights": [float(v) for v in self.weights],
             "grasp": self.grasp.to_dict(), "lam": self.lam, "eps": self.eps, "eps_rest": self.eps_rest,
             "speed_ref": self.speed_ref, "peak_speed": self.peak_speed,
             "feature_params": dict(self.feature_params)}
        if self.front_end:
            d["front_end"] = self.front_end
        return d

    @classmethod
    def from_dict(cls, d):
        if int(d["n_features"]) != N_FEATURES:
            raise ValueError(f"field 'n_features' is {d['n_features']}, this library's features are {N_FEATURES}")
        return cls(d["name"], d["modalities"], d["weights"], d["grasp"], d["lam"], d["eps"],
                   d["speed_ref"], d.get("peak_speed", math.nan), d["feature_params"], d.get("front_end"),
                   d.get("eps_rest"))

    @property
    def uses_head_turn(self):
        """The features' head turn (Frame.turn) is read: IntentFilter has it computed."""
        return "head" in self.modalities

    def bind(self, objects, adapt=True):
        return BoundContinuous(self, objects, adapt)


class BoundContinuous:
    """ContinuousModel on a scene's objects, with the person adaptation state."""

    def __init__(self, model, objects, adapt=True):
        self.model = model
        self.modalities = model.modalities
        self.n = len(objects)
        self.positions = np.array([o.position for o in objects], float).reshape(-1, 3)
        self.aff_idx = np.array([AFFORDANCES.index(o.affordance) for o in objects])
        self.adapt = adapt
        self._blocks = self._weights_by_block()
        self._uses_wrist = "velocity" in self.modalities
        self._uses_head = "head" in self.modalities
        self._uses_hand = "hand" in self.modalities
        self._aff = [int(a) for a in self.aff_idx]
        self.goals = model.grasp.goals(self.positions, self.aff_idx)   # (n, 3) before the person's shift
        self._goal = [tuple(float(x) for x in g) for g in self.goals]
        # the person's shift is bounded by half the spacing of the objects as well: a larger
        # one would move a grasp point onto the neighbour's
        if self.n > 1:
            dist = np.linalg.norm(self.positions[:, None] - self.positions[None], axis=2)
            np.fill_diagonal(dist, np.inf)
            self.max_shift = float(min(ADAPT_MAX_OFFSET_M, 0.5 * np.median(dist.min(axis=1))))
        else:
            self.max_shift = ADAPT_MAX_OFFSET_M
        self._last = None
        self._exp = None
        self.reset_person()

    def reset_person(self):
        """Forget the adaptation: back to the train people's grasp points and speed."""
        self.offset = np.zeros(3)           # the person's shift of every grasp point, m
        self.speed_scale = 1.0
        self.adaptations = 0
        self.reset_reach()

    def carry_to(self, other):
        """Hand the person adaptation over to a binding of the same model to other objects."""
        other.adapt, other.offset, other.speed_scale = self.adapt, self.offset.copy(), self.speed_scale
        other.adaptations = self.adaptations

    def _weights_by_block(self):
        w = self.model.weights
        return {name: _table(KNOTS[name], w[COLUMNS[name]]) for name, _ in BLOCKS}

    @property
    def offset(self):
        """The person's shift of every grasp point (3,), m (assign a new array to change it)."""
        return self._offset

    @offset.setter
    def offset(self, value):
        self._offset = np.array(value, float).reshape(3)
        self._offset_f = tuple(float(x) for x in self._offset)   # the hot path's plain floats

    def scores_one(self, f):
        """scores([f])[0] for one frame in plain floats (the hot path of the node, a few
        objects); test_bi_fitting checks it against the batched block_scores. The last frame's
        scores are kept (the step and the Evidence message ask for the same frame)."""
        key = self._offset_f + (self.speed_scale,)
        last = self._last
        if last is not None and last[0] is f and last[1] == key:
            return last[2]
        out = self._scores_one(f)
        self._last = (f, key, out)
        return out

    def _scores_one(self, f):
        """The block scores of `block_inputs`, per object, in plain floats: each block's
        piecewise-linear lookup is `_lookup` on its `_table`; blocks on the same knots and input
        share one search (dist / dist_moved, rel_beta / rel_beta_fast, rel_theta /
        rel_theta_turn)."""
        m, B = self.model, self._blocks
        n = self.n
        out = [0.0] * n
        w = f.wrist if self._uses_wrist else None
        if w is not None:
            wx, wy, wz = w
            dd, us, uxy = [], [], []
            sx, sy, sz = self._offset_f
            for gx, gy, gz in self._goal:
                ex, ey, ez = gx + sx - wx, gy + sy - wy, gz + sz - wz
                d = math.sqrt(ex * ex + ey * ey + ez * ez)
                if d < 1e-3:
                    d = 1e-3
                dd.append(d)
                us.append((ex / d, ey / d, ez / d))
                dh = math.sqrt(ex * ex + ey * ey)
                if dh < 1e-3:
                    dh = 1e-3
                uxy.append((ex / dh, ey / dh))
            dmin = min(dd)
            mv = min(max(f.moved / MOVED_SCALE_M, 0.0), 1.0)
            v = f.velocity
            D = f.displacement
            kd, vd, sd, kd0, _ = B["dist"]
            vdm, sdm = B["dist_moved"][1:3]
            rel = B["rel"]
            inv_ss = 1.0 / self.speed_scale
            if v is not None:
                vx, vy, vz = v
                sp = math.sqrt(vx * vx + vy * vy + vz * vz)
                rs = sp / m.speed_ref
                g1 = min(max(rs - 1.0, 0.0), 1.0)
                g4 = min(max(rs / 4.0 - 1.0, 0.0), 1.0)
                cs = _lookup(rs, B["cos_speed"])
                # the cosines divided as before, not multiplied by a reciprocal: acos near +-1
                # would magnify a last-bit difference
                spc = max(sp, 1e-9)
                sh = math.sqrt(vx * vx + vy * vy)
                rh = sh / m.speed_ref
                gh = min(max(rh - 1.0, 0.0), 1.0)
                csh = _lookup(rh, B["cos_xy"])
                shc = max(sh, 1e-9)
                along, cos, beta, cosh, beh = [], [], [], [], []
                for (ux, uy, uz), (hx, hy) in zip(us, uxy):
                    a = ux * vx + uy * vy + uz * vz
                    along.append(a)
                    c = a / spc
                    cos.append(c)
                    beta.append(math.acos(-1.0 if c < -1.0 else (1.0 if c > 1.0 else c)))
                    c = (hx * vx + hy * vy) / shc
                    cosh.append(c)
                    beh.append(math.acos(-1.0 if c < -1.0 else (1.0 if c > 1.0 else c)))
                bmin = min(beta)
                bhmin = min(beh)
                kb, vb, sb, kb0, _ = B["rel_beta"]
                vbf, sbf = B["rel_beta_fast"][1:3]
                rate, rel_xy = B["rate"], B["rel_beta_xy"]
            if D is not None:
                Dx, Dy, Dz = D
                dn = math.sqrt(Dx * Dx + Dy * Dy + Dz * Dz)
                cl = _lookup(dn, B["cos_long"]) / max(dn, 1e-9)
                gd = min(max(dn / 0.03, 0.0), 1.0)
                dnh = math.sqrt(Dx * Dx + Dy * Dy)
                clh = _lookup(dnh, B["cos_long_xy"]) / max(dnh, 1e-9)
                progress = B["progress"]
            for i in range(n):
                d = dd[i]
                x = math.log(d)
                if x < kd0:
                    x = kd0
                j = bisect_right(kd, x) - 1
                x -= kd[j]
                s = vd[j] + x * sd[j] + mv * (vdm[j] + x * sdm[j]) + _lookup(d - dmin, rel)
                dc = d if d > 0.03 else 0.03
                if v is not None:
                    x = beta[i] - bmin
                    if x < kb0:
                        x = kb0
                    j = bisect_right(kb, x) - 1
                    x -= kb[j]
                    s += (cos[i] * cs + g1 * (vb[j] + x * sb[j]) + g4 * (vbf[j] + x * sbf[j])
                          + g1 * _lookup(along[i] / dc * inv_ss, rate)
                          + cosh[i] * csh + gh * _lookup(beh[i] - bhmin, rel_xy))
                if D is not None:
                    ux, uy, uz = us[i]
                    al = ux * Dx + uy * Dy + uz * Dz
                    hx, hy = uxy[i]
                    s += (cl * al + gd * _lookup(al / dc * inv_ss, progress)
                          + clh * (hx * Dx + hy * Dy))
                out[i] = s
        if self._uses_head and f.head_ok:
            th = f.theta
            tmin = min(th)
            head = B["head"]
            kr, vr, sr, kr0, _ = B["rel_theta"]          # rel_theta_turn: the same knots and input
            tc = f.turn
            if tc is not None:
                ts = f.turn_speed
                ct = _lookup(ts, B["head_turn"])
                gt = min(ts / TURN_SCALE, 1.0)
                vrt, srt = B["rel_theta_turn"][1:3]
            for i in range(n):
                x = th[i] - tmin
                if x < kr0:
                    x = kr0
                j = bisect_right(kr, x) - 1
                x -= kr[j]
                s = _lookup(th[i], head) + vr[j] + x * sr[j]
                if tc is not None:
                    s += tc[i] * ct + gt * (vrt[j] + x * srt[j])
                out[i] += s
        if self._uses_hand and f.hand_ok:
            moving = 1 if (f.velocity is not None and f.speed > m.speed_ref) else 0
            wh = B["hand"][1]
            base = f.state * len(AFFORDANCES)
            for i in range(n):
                out[i] += wh[(base + self._aff[i]) * 2 + moving]
        return out

    def scores(self, frames):
        arr = FrameArrays(frames)
        goals = self.goals + self.offset
        return block_scores(arr, goals, self.aff_idx, self.model.speed_ref,
                            self.modalities, self.model.weights, self.speed_scale)

    def step(self, post, frame):
        m = self.model
        eps = m.eps_rest if frame.velocity is not None and frame.speed < REST_SPEED * m.speed_ref else m.eps
        if self.n <= SMALL_N:
            sc = self.scores_one(frame)
            if no_evidence(sc):
                out = list(post)
            else:
                top, lam = max(sc), m.lam
                lik = [math.exp(lam * (x - top)) for x in sc]
                self._exp = (sc, lik)              # modality_likelihoods' terms for this frame
                k, e = 1.0 - eps, eps / self.n
                q = [(k * p + e) * x for p, x in zip(post, lik)]
                z = sum(q)
                out = [x / z for x in q] if z > 0 else [1.0 / self.n] * self.n
        else:
            s = self.scores([frame])[0]
            if no_evidence(s):
                out = np.array(post, float)
            else:
                s = s * m.lam
                prior = (1.0 - eps) * np.asarray(post, float) + eps / self.n
                q = prior * np.exp(s - s.max())
                z = q.sum()
                out = q / z if z > 0 else np.full(self.n, 1.0 / self.n)
        if self.adapt:
            self._observe(frame, out)
        return out

    def modality_likelihoods(self, frame):
        """The frame's normalised evidence exp(lam s) (one joint term, reported per modality)."""
        lam = self.model.lam
        if self.n <= SMALL_N:                   # plain floats: the node's hot path
            sc = self.scores_one(frame)
            last = self._exp
            if last is not None and last[0] is sc:
                e = last[1]
            else:
                top = max(sc)
                e = [math.exp(lam * (x - top)) for x in sc]
            z = sum(e)
            lik = [x / z for x in e]
        else:
            s = self.scores([frame])[0] * lam
            e = np.exp(s - s.max())
            lik = e / e.sum()
        return {mod: lik for mod in self.modalities}

    def reset_reach(self):
        """Forget the reach in progress (a new trajectory); the person adaptation stays."""
        self._rest_since = None
        self._adapted_this_rest = False
        self._peak = 0.0
        self._reach_post = None
        self._reach_frames = 0

    def _observe(self, f, post):
        """Adaptation at the end of a reach (see the module docstring). The object the reach
        went to is the one the posterior favoured while the hand moved (where the direction of
        motion, not the distance to a grasp point, carries the evidence); the rest point then
        says where this person's grasp point for it is."""
        if f.velocity is None or f.wrist is None:
            return
        m = self.model
        if f.speed >= REST_SPEED * m.speed_ref or f.moved < MOVED_SCALE_M:
            if f.speed >= REST_SPEED * m.speed_ref:
                self._peak = max(self._peak, f.speed)
                acc = self._reach_post         # summed in plain floats (the node's hot path)
                self._reach_post = [float(p) for p in post] if acc is None else \
                    [a + float(p) for a, p in zip(acc, post)]
                self._reach_frames += 1
            self._rest_since, self._adapted_this_rest = None, False
            return
        if self._rest_since is None:
            self._rest_since = f.t
        if self._adapted_this_rest or f.t - self._rest_since < REST_TIME_S or not self._reach_frames:
            return
        mean = np.asarray(self._reach_post, float) / self._reach_frames
        k = int(np.argmax(mean))
        self._adapted_this_rest = True
        peak = self._peak
        self._peak, self._reach_post, self._reach_frames = 0.0, None, 0
        if mean[k] < ADAPT_CONFIDENCE:
            return
        miss = np.asarray(f.wrist) - self.goals[k] - self.offset
        if np.linalg.norm(miss) > 2.0 * self.max_shift:
            return                           # too far from that object's grasp point: not it
        shift = self.offset + ADAPT_RATE * miss
        norm = float(np.linalg.norm(shift))
        if norm > self.max_shift:
            shift *= self.max_shift / norm
        self.offset = shift
        if math.isfinite(m.peak_speed) and m.peak_speed > 0 and peak > m.speed_ref:
            s = (1.0 - ADAPT_RATE) * self.speed_scale + ADAPT_RATE * peak / m.peak_speed
            self.speed_scale = float(np.clip(s, *ADAPT_SPEED_RANGE))
        self.adaptations += 1


# ----------------------------------------------------------------------------- fitting

def _training_set(Xs, ys, rng):
    """Stack the labelled frames of every trajectory, at most MAX_TRAIN_FRAMES of them and at
    most MAX_ALTERNATIVES objects per frame (the target and a uniform sample of the others)."""
    Xl, yl = [], []
    for X, y in zip(Xs, ys):
        m = y >= 0
        Xl.append(X[m])
        yl.append(y[m])
    X = np.concatenate(Xl)
    y = np.concatenate(yl)
    if len(y) > MAX_TRAIN_FRAMES:
        pick = rng.choice(len(y), MAX_TRAIN_FRAMES, replace=False)
        X, y = X[pick], y[pick]
    n = X.shape[1]
    if n > MAX_ALTERNATIVES:
        Xa = np.empty((len(y), MAX_ALTERNATIVES, X.shape[2]))
        for r in range(len(y)):
            others = rng.choice(np.delete(np.arange(n), y[r]), MAX_ALTERNATIVES - 1, replace=False)
            Xa[r, 0] = X[r, y[r]]
            Xa[r, 1:] = X[r, others]
        X, y = Xa, np.zeros(len(y), np.int64)
    return X, y


NO_EVIDENCE = 1e-12   # scores within this of each other on every object: the frame is not evidence


def no_evidence(scores):
    """True when a frame's scores do not tell the objects apart (nothing was observed)."""
    return max(scores) - min(scores) <= NO_EVIDENCE


def at_rest(arr, speed_ref):
    """(F,) True where the hand is at rest (BoundContinuous.step's rule: its velocity observed
    and slower than REST_SPEED x speed_ref)."""
    v = arr.velocity
    return np.isfinite(v[:, 0]) & (np.linalg.norm(np.nan_to_num(v), axis=1) < REST_SPEED * speed_ref)


def filter_scores(S, lam, eps, rest=None, eps_rest=None):
    """Batched HMM filter: S list of (F, n) scores -> list of (F, n) posteriors (the same rule
    as BoundContinuous.step: a frame with no evidence holds the posterior; with `rest`, a list of
    (F,) at-rest flags, those frames mix with eps_rest)."""
    out = []
    if not S:
        return out
    n = S[0].shape[1]
    B, F = len(S), max(len(s) for s in S)
    L = np.zeros((B, F, n))
    E = np.full((B, F, 1), float(eps))
    for b, s in enumerate(S):
        L[b, :len(s)] = s
        if rest is not None and eps_rest is not None:
            E[b, :len(s), 0] = np.where(rest[b], eps_rest, eps)
    hold = (L.max(axis=2) - L.min(axis=2) <= NO_EVIDENCE)[..., None]      # (B, F, 1)
    L = np.exp(lam * (L - L.max(axis=2, keepdims=True)))
    post = np.full((B, n), 1.0 / n)
    hist = np.empty((B, F, n))
    for k in range(F):
        e = E[:, k]
        q = ((1.0 - e) * post + e / n) * L[:, k]
        post = np.where(hold[:, k], post, q / q.sum(axis=1, keepdims=True))
        hist[:, k] = post
    return [hist[b, :len(s)] for b, s in enumerate(S)]


EARLY_WEIGHT = 20.0   # objective: accuracy (%) - EARLY_WEIGHT * median early fraction


def score_filtered(posts, ys):
    """(objective, accuracy %, mean log P(true), median early fraction) over labelled frames;
    the objective trades accuracy against how early the prediction settles on the truth."""
    from .frontend import score_posteriors
    acc, lp, early = score_posteriors(posts, ys)
    return (acc - EARLY_WEIGHT * early if lp > -math.inf else -math.inf), acc, lp, early


def fit_continuous(scene, cache, ids, labels, modalities, folds, k, windows, base_params, progress=None,
                   name=METHOD, seed=0):
    """Fit on the train trajectories `ids` of a FeatureCache: for each candidate velocity window
    and grasp-point model (GraspModel, constant or radial), grouped K-fold out-of-fold scores
    choose lam and eps; per window the radial model replaces the constant one only when it is
    clearly better over the folds (clearly_better), and the best window wins; the logit is then
    refitted on every train trajectory. Returns (model, report dict)."""
    say = progress or (lambda m: None)
    modalities = parse_modalities(modalities)
    index = {o.name: i for i, o in enumerate(scene.objects)}
    positions = {o.name: np.asarray(o.position, float) for o in scene.objects}
    pos = np.array([o.position for o in scene.objects], float)
    aff_idx = np.array([AFFORDANCES.index(o.affordance) for o in scene.objects])
    ys = [np.array([index[t] if t else -1 for t in labels[i]], np.int64) for i in ids]
    from .frontend import rest_speed_noise
    best = None
    report = {"windows": {}}
    affs = {o.name: AFFORDANCES.index(o.affordance) for o in scene.objects}
    for w in windows:
        params = dict(base_params, velocity_window_s=w, min_speed=0.0)
        frames = [cache.frames(i, params) for i in ids]
        q = rest_speed_noise(cache, ids, w)
        speed_ref = q if q is not None else _noise_from_motion(frames)
        rests = rest_points(frames, [labels[i] for i in ids], positions, affs)
        arrs = [FrameArrays(fr) for fr in frames]
        tried = {}
        for kind in GRASP_KINDS:
            grasp = GraspModel.fit(rests, radial=kind == "radial")
            if kind == "radial" and grasp.p is None:
                continue                     # too few reaches or places for a person point
            goals = grasp.goals(pos, aff_idx)
            Xs = [design(a, goals, aff_idx, speed_ref, modalities) for a in arrs]
            rest = [at_rest(a, speed_ref) for a in arrs]
            obj, acc, lp, early, lam, eps, eps_rest, per_fold = _cross_validate(Xs, ys, folds, k, seed, rest)
            tried[kind] = (obj, lp, w, lam, (eps, eps_rest), speed_ref, grasp, Xs, frames, acc, per_fold)
            report["windows"][f"{w:.4f} {kind}"] = {"cv_accuracy": acc, "cv_early_fraction": early, "lam": lam,
                                                   "eps": eps, "eps_rest": eps_rest, "speed_ref": speed_ref,
                                                   "grasp": kind}
            say(f"{name}: window {w:.3f} s, {kind} grasp points, cv accuracy {acc:.1f} %, early fraction "
                f"{early:.2f} (lam {lam}, eps {eps}, at rest {eps_rest})")
        pick = tried["constant"]
        if "radial" in tried and len(tried["radial"][-1]) == len(pick[-1]) and \
                clearly_better(tried["radial"][-1] - pick[-1]):
            pick = tried["radial"]
        if best is None or pick[:2] > best[:2]:
            best = pick[:10]
    obj, lp, w, lam, (eps, eps_rest), speed_ref, grasp, Xs, frames, acc = best
    X, y = _training_set(Xs, ys, np.random.default_rng(seed))
    wts = fit_logit(X, y)
    fp = dict(base_params, velocity_window_s=w)
    report.update({"velocity_window_s": w, "lam": lam, "eps": eps, "eps_rest": eps_rest, "speed_ref": speed_ref,
                   "grasp": grasp.to_dict(), "cv_accuracy": acc})
    model = ContinuousModel(name, modalities, wts, grasp, lam, eps, speed_ref, peak_speeds(frames), fp,
                            front_end=report, eps_rest=eps_rest)
    return model, report


def _cross_validate(Xs, ys, folds, k, seed, rest=None):
    """Out-of-fold logit scores of the design matrices Xs through the filter, on the grid of lam,
    eps and (with `rest`, the frames' at-rest flags) eps_rest >= eps: (objective, accuracy %,
    mean log P(true), early fraction, lam, eps, eps_rest, per-fold objectives) of the best; ties
    keep eps_rest = eps (one switch rate)."""
    rng = np.random.default_rng(seed)
    oof = [None] * len(Xs)
    for j in range(k):
        tr = [b for b in range(len(Xs)) if folds[b] != j]
        te = [b for b in range(len(Xs)) if folds[b] == j]
        if not tr or not te:
            continue
        X, y = _training_set([Xs[b] for b in tr], [ys[b] for b in tr], rng)
        wts = fit_logit(X, y)
        for b in te:
            oof[b] = Xs[b] @ wts
    keep = [b for b in range(len(Xs)) if oof[b] is not None]
    S, Y = [oof[b] for b in keep], [ys[b] for b in keep]
    R = [rest[b] for b in keep] if rest is not None else None
    best = None
    for lam_ in LAMBDAS:
        for eps_ in EPSILONS:
            for er in ([e for e in EPSILONS if e >= eps_] if R is not None else [eps_]):
                p = filter_scores(S, lam_, eps_, R, er)
                sc = score_filtered(p, Y)
                if best is None or sc > best[0]:
                    best = (sc, lam_, eps_, er, p)
    (obj, acc, lp, early), lam, eps, eps_rest, posts = best
    per_fold = [score_filtered([posts[i] for i, b in enumerate(keep) if folds[b] == j],
                               [Y[i] for i, b in enumerate(keep) if folds[b] == j])[0] for j in range(k)
                if any(folds[b] == j for b in keep)]
    return obj, acc, lp, early, lam, eps, eps_rest, np.array(per_fold)


def clearly_better(gain_per_fold):
    """The one-standard-error rule: a richer model is taken only when its mean gain over the
    folds exceeds the standard error of that gain (else the simpler model, which generalises
    more safely, for instance to a person whose grasp points differ)."""
    g = np.asarray(gain_per_fold, float)
    g = g[np.isfinite(g)]
    if len(g) < 2:
        return False
    return float(g.mean()) > float(g.std(ddof=1) / math.sqrt(len(g)))


def _noise_from_motion(frames):
    """At-rest speed noise without rest frames: the 10th percentile of the observed speeds."""
    sp = [f.speed for fr in frames for f in fr if f.velocity is not None]
    return float(max(np.percentile(sp, 10), 1e-3)) if sp else 0.1
