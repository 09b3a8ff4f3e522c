"""Intent models. Each has `fit`, `to_dict`/`from_dict` and `bind(objects)`; the bound model's
`step(post, frame)` turns the previous posterior and one Frame of features into the new posterior.

- DiscreteBN: the paper's network (section III-B). Each modality gives a discrete parent node
  T(M): head -> argmin_i theta_i, hand -> hand state, velocity -> argmin_i beta_i. The joint
  table N(T, T(head), T(hand), T(velocity)) is counted on the train split with additive
  smoothing `alpha` (frames with unobserved parents as expected counts, EM). The likelihood of
  the observed parents is P(obs | T) = sum over the unobserved parents of N / sum of N(T, .)
  (marginalised, never guessed); the prior is the previous posterior. Tied to the objects it was
  trained on (any subset of them can be bound).
- SwitchingModel (switching_intention, ours): per-object evidence in 10-degree angle bins (not
  an argmin), object-agnostic. For each object i, the learned log density ratio (target vs not
  target) of theta_i and of beta_i (per speed band), and P(hand state | affordance of i, hand
  motion); the prior is a sticky transition (1 - eps) post + eps / n, so an old target is let go
  when the evidence turns. Weights per term (likelihood tempering for frame-to-frame correlated
  evidence) and eps are chosen on the train split by maximising the mean log posterior of the
  true target.
"""
import math

import numpy as np

from .features import HAND_STATES, check_feature_params
from .dataset import AFFORDANCES

MODALITIES = ("head", "hand", "velocity")
EVIDENCE_NAMES = {"head": "head", "hand": "hand_orientation", "velocity": "hand_velocity"}
METHODS = {
    "bayesian_intention": ("head", "hand", "velocity"),
    "head_baseline": ("head",),
    "hand_orientation_baseline": ("hand",),
    "hand_velocity_baseline": ("velocity",),
}
OWN_METHOD = "switching_intention"
N_STATES = len(HAND_STATES)


def parse_modalities(text):
    """'head,hand,velocity' (any subset, any order) -> tuple in canonical order."""
    if text is None:
        return MODALITIES
    items = [s.strip() for s in (text.split(",") if isinstance(text, str) else text) if s.strip()]
    bad = [s for s in items if s not in MODALITIES]
    if bad or not items:
        raise ValueError(f"--modalities: unknown or empty {bad or text!r}; choose from {','.join(MODALITIES)}")
    return tuple(m for m in MODALITIES if m in items)


def _argmin(values):
    best, bi = values[0], 0
    for i in range(1, len(values)):
        if values[i] < best:
            best, bi = values[i], i
    return bi


def discrete_codes(frame):
    """(head, hand, velocity) parent values of a Frame; -1 = unobserved."""
    h = _argmin(frame.theta) if frame.head_ok else -1
    o = frame.state if frame.hand_ok else -1
    v = _argmin(frame.beta) if frame.vel_ok else -1
    return h, o, v


def _normalised(x):
    if len(x) > 16:
        a = np.asarray(x, float)
        return a / a.sum()
    s = float(sum(x))
    return tuple(float(v) / s for v in x)


def _uniform(n):
    return tuple([1.0 / n] * n)


# ============================================================================ the paper's BN

EM_TOLERANCE = 1e-6   # counts: stop when no expected count moves by more than this


class DiscreteBN:
    kind = "discrete_bn"
    front_end = None        # how the feature parameters were fitted (a dict), if they were

    def __init__(self, name, modalities, objects, counts, alpha=1.0, feature_params=None):
        self.name = name
        self.modalities = tuple(modalities)
        self.objects = list(objects)
        self.counts = np.asarray(counts, dtype=float)   # raw counts, smoothing added at bind time
        self.alpha = float(alpha)
        self.feature_params = check_feature_params(feature_params or {})
        n = len(self.objects)
        want = (n, n if "head" in self.modalities else 1, N_STATES if "hand" in self.modalities else 1,
                n if "velocity" in self.modalities else 1)
        if self.counts.shape != want:
            raise ValueError(f"counts: shape {self.counts.shape}, expected {want} for {n} objects and {self.modalities}")
        if not np.all(np.isfinite(self.counts)) or np.any(self.counts < 0):
            bad = np.argwhere(~np.isfinite(self.counts) | (self.counts < 0))[0]
            raise ValueError(f"field 'counts': entry {tuple(int(i) for i in bad)} is "
                             f"{self.counts[tuple(bad)]!r}; counts must be finite and >= 0")
        if not (math.isfinite(self.alpha) and self.alpha > 0):
            raise ValueError(f"field 'alpha' is {self.alpha!r}; the smoothing must be finite and > 0 "
                             f"(it keeps every likelihood normalisable)")

    @classmethod
    def fit(cls, name, modalities, objects, sequences, alpha=1.0, feature_params=None, em_iterations=200):
        """Count the joint table on the labelled frames of `sequences` ((frames, labels) pairs).
        A frame whose used parents are only partly observed still counts: its count is spread
        over the values of its unobserved parents in proportion to the current table (EM for
        missing data; complete frames are plain counts), so e.g. the hand-at-rest frames, where
        velocity is unobserved, shape P(head, hand | T) too. Frames with no used parent observed
        carry no information about the table and are skipped."""
        index = {o: i for i, o in enumerate(objects)}
        coded = [(np.array([discrete_codes(f) for f in frames], dtype=np.int64).reshape(-1, 3),
                  np.array([index[y] if y else -1 for y in labels], dtype=np.int64))
                 for frames, labels in sequences]
        return cls.fit_codes(name, modalities, objects, coded, alpha, feature_params, em_iterations)

    @classmethod
    def fit_codes(cls, name, modalities, objects, coded, alpha=1.0, feature_params=None, em_iterations=200):
        """`fit` on precomputed parent codes: `coded` is a list of (codes (F, 3) ints, -1 =
        unobserved, in MODALITIES order; labels (F,) object indices, -1 = none)."""
        modalities = parse_modalities(modalities)
        n = len(objects)
        used = np.array([m in modalities for m in MODALITIES])
        shape = (n, n if used[0] else 1, N_STATES if used[1] else 1, n if used[2] else 1)
        codes = np.concatenate([c for c, _ in coded]) if coded else np.zeros((0, 3), np.int64)
        labels = np.concatenate([y for _, y in coded]) if coded else np.zeros(0, np.int64)
        codes = np.where(used, codes, 0)
        keep = (labels >= 0) & np.any((codes >= 0) & used, axis=1)
        codes, labels = codes[keep], labels[keep]
        missing = codes < 0
        # one count array per pattern of missing parents, size 1 along the missing axes: the EM
        # step spreads it over those axes in proportion to the current table
        patterns = {}
        for pat in np.unique(missing, axis=0) if len(codes) else []:
            rows = np.all(missing == pat, axis=1)
            sub = (1,) + tuple(1 if m else d for m, d in zip(pat, shape[1:]))
            C = np.zeros((shape[0],) + sub[1:])
            c = np.where(pat, 0, codes[rows])
            np.add.at(C, (labels[rows], c[:, 0], c[:, 1], c[:, 2]), 1.0)
            patterns[tuple(bool(m) for m in pat)] = C
        complete = patterns.pop((False, False, False), np.zeros(shape))
        counts = complete.copy()
        for _ in range(em_iterations if patterns else 0):
            theta = counts + alpha                          # the table the smoothed CPT uses
            new = complete.copy()
            for pat, C in patterns.items():
                axes = tuple(1 + a for a, m in enumerate(pat) if m)
                new += C * theta / theta.sum(axis=axes, keepdims=True)
            done = np.abs(new - counts).max() < EM_TOLERANCE
            counts = new
            if done:
                break
        return cls(name, modalities, objects, counts, alpha, feature_params)

    def to_dict(self):
        return {"kind": self.kind, "name": self.name, "modalities": list(self.modalities),
                "objects": list(self.objects), "alpha": self.alpha,
                "feature_params": dict(self.feature_params),
                "counts_shape": list(self.counts.shape),
                "counts": [float(v) for v in self.counts.ravel()],
                **({"front_end": self.front_end} if self.front_end else {})}

    @classmethod
    def from_dict(cls, d):
        counts = np.array(d["counts"], dtype=float).reshape([int(s) for s in d["counts_shape"]])
        model = cls(d["name"], d["modalities"], d["objects"], counts, d["alpha"], d["feature_params"])
        model.front_end = d.get("front_end")
        return model

    def bind(self, objects):
        return BoundDiscreteBN(self, objects)


class BoundDiscreteBN:
    """DiscreteBN restricted to a scene's objects, with every likelihood precomputed."""
    RESTART_AFTER_REACH = True   # no transition: IntentFilter restarts it when a reach is over

    def __init__(self, model, objects):
        names = [o.name for o in objects]
        unknown = [x for x in names if x not in model.objects]
        if unknown:
            raise ValueError(f"model {model.name!r} is tied to the objects it was trained on "
                             f"({', '.join(model.objects)}); cannot use {', '.join(unknown)} "
                             f"(use {OWN_METHOD} for new objects)")
        self.model, self.n = model, len(names)
        self.modalities = model.modalities
        idx = [model.objects.index(x) for x in names]
        c = model.counts[idx]
        if "head" in model.modalities:
            c = c[:, idx]
        if "velocity" in model.modalities:
            c = c[:, :, :, idx]
        joint = c + model.alpha                           # N(T, h, o, v) smoothed
        total = joint.sum(axis=(1, 2, 3))                 # N(T)
        n = self.n
        dims = joint.shape[1:]
        # table[(h, o, v)] with -1 = unobserved (and for unused modalities) -> normalised likelihood
        self.table = {}
        self.single = {}
        used = [m in model.modalities for m in MODALITIES]
        ranges = [list(range(-1, d)) if u else [-1] for d, u in zip(dims, used)]
        for h in ranges[0]:
            for o in ranges[1]:
                for v in ranges[2]:
                    sl = tuple(slice(None) if c_ < 0 else c_ for c_ in (h, o, v))
                    num = joint[(slice(None),) + sl]
                    lik = num.reshape(n, -1).sum(axis=1) / total
                    self.table[(h, o, v)] = _normalised(lik)
        for ax, m in enumerate(MODALITIES):
            if not used[ax]:
                continue
            marg = joint.sum(axis=tuple(a for a in (1, 2, 3) if a != ax + 1))   # (n, d)
            self.single[m] = [_normalised(marg[:, k] / total) for k in range(dims[ax])]
        self.uniform = _uniform(n)
        # the same table dense, indexed by code + 1 (0 = unobserved), for batched filtering
        self.dense = np.zeros((dims[0] + 1, dims[1] + 1, dims[2] + 1, n))
        for (h, o, v), lik in self.table.items():
            self.dense[h + 1, o + 1, v + 1] = lik

    def step(self, post, frame):
        """The paper's update: prior = previous posterior, times P(observed parents | T)."""
        h, o, v = discrete_codes(frame)
        lik = self.table.get((h if "head" in self.modalities else -1,
                              o if "hand" in self.modalities else -1,
                              v if "velocity" in self.modalities else -1))
        out = [p * l for p, l in zip(post, lik)]
        s = sum(out)
        if not s > 0:                                     # total underflow: restart from the evidence
            return list(lik)
        inv = 1.0 / s
        return [x * inv for x in out]

    def modality_likelihoods(self, frame):
        """{modality: likelihood tuple or None when unobserved} for the Evidence messages."""
        codes = dict(zip(MODALITIES, discrete_codes(frame)))
        return {m: (self.single[m][codes[m]] if codes[m] >= 0 else None) for m in self.modalities}


# ============================================================================ ours

ANGLE_BINS = 18                 # 10 degree bins of theta / beta
SPEED_EDGES = (0.4, 0.7)        # m/s: slow, medium, fast bands of a moving hand
N_MOTION = len(SPEED_EDGES) + 2  # hand-state context: not moving, then the speed bands
WEIGHT_KEYS = ("head", "hand", "velocity")
_GRID_KAPPA = (0.0, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0)
_GRID_EPS = (0.0, 0.002, 0.005, 0.01, 0.02, 0.04, 0.08, 0.15, 0.25, 0.35, 0.5)


def _bin(angle):
    b = int(angle * (ANGLE_BINS / math.pi))
    return b if b < ANGLE_BINS else ANGLE_BINS - 1


def _speed_band(speed):
    return 0 if speed < SPEED_EDGES[0] else (1 if speed < SPEED_EDGES[1] else 2)


def _motion(frame):
    """Context of the hand state: 0 = hand not moving (or velocity unobserved), 1.. speed band."""
    return 1 + _speed_band(frame.speed) if frame.vel_ok else 0


def _log_ratio(pos, neg, smooth=1.0):
    pos = np.asarray(pos, float) + smooth
    neg = np.asarray(neg, float) + smooth
    return np.log(pos / pos.sum(axis=-1, keepdims=True)) - np.log(neg / neg.sum(axis=-1, keepdims=True))


class SwitchingModel:
    front_end = None
    """Ours (see the module docstring). Per object i, the log-likelihood of the frame is
      w_head * LR_head[bin theta_i] + w_hand * log P(state | affordance_i, motion)
      + w_velocity * LR_vel[speed band][bin beta_i]
    where the LR are log density ratios, target versus non-target object, counted on the train
    split (add-one smoothing)."""
    kind = "switching"

    def __init__(self, name, modalities, head_lr, vel_lr, hand_lp, weights, epsilon, feature_params=None):
        self.name = name
        self.modalities = tuple(modalities)
        self.head_lr = np.asarray(head_lr, float).reshape(ANGLE_BINS)
        self.vel_lr = np.asarray(vel_lr, float).reshape(len(SPEED_EDGES) + 1, ANGLE_BINS)
        self.hand_lp = {a: np.asarray(hand_lp[a], float).reshape(N_MOTION, N_STATES) for a in AFFORDANCES}
        self.weights = {k: float(weights.get(k, 0.0)) for k in WEIGHT_KEYS}
        self.epsilon = float(epsilon)
        for key, arr in (("head_lr", self.head_lr), ("vel_lr", self.vel_lr)) + tuple(
                (f"hand_lp.{a}", self.hand_lp[a]) for a in AFFORDANCES):
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"field '{key}' has non-finite entries")
        bad = [k for k, v in self.weights.items() if not (math.isfinite(v) and v >= 0)]
        if bad:
            raise ValueError(f"field 'weights': {', '.join(bad)} must be finite and >= 0")
        if not 0.0 <= self.epsilon < 1.0:
            raise ValueError(f"epsilon must be in [0, 1), got {self.epsilon}")
        self.feature_params = check_feature_params(feature_params or {})

    def uses(self, key):
        return key in self.modalities and self.weights[key] != 0.0

    # ---- learning
    @staticmethod
    def _encode(frames, labels, objects):
        """Per frame: head bins or None, (motion, state) or None, (band, bins) or None, label
        index (-1 = none)."""
        index = {o.name: i for i, o in enumerate(objects)}
        out = []
        for f, y in zip(frames, labels):
            hb = [_bin(a) for a in f.theta] if f.head_ok else None
            st = (_motion(f), f.state) if f.hand_ok else None
            vb = (_speed_band(f.speed), [_bin(a) for a in f.beta]) if f.vel_ok else None
            out.append((hb, st, vb, index.get(y, -1) if y else -1))
        return out

    @classmethod
    def fit(cls, objects, sequences, modalities=MODALITIES, feature_params=None, name=OWN_METHOD,
            progress=None):
        """objects: SceneObjects of the training scene; sequences: (frames, labels)."""
        modalities = parse_modalities(modalities)
        aff = [o.affordance for o in objects]
        enc = [cls._encode(fr, lb, objects) for fr, lb in sequences]
        hp, hn = np.zeros(ANGLE_BINS), np.zeros(ANGLE_BINS)
        vp, vn = np.zeros((3, ANGLE_BINS)), np.zeros((3, ANGLE_BINS))
        sc = {a: np.zeros((N_MOTION, N_STATES)) for a in AFFORDANCES}
        for seq in enc:
            for hb, st, vb, y in seq:
                if y < 0:
                    continue
                if hb is not None:
                    for i, b in enumerate(hb):
                        (hp if i == y else hn)[b] += 1
                if vb is not None:
                    band, bins = vb
                    for i, b in enumerate(bins):
                        (vp if i == y else vn)[band, b] += 1
                if st is not None:
                    sc[aff[y]][st] += 1
        marg = sum(sc.values())
        hand_lp = {}
        for a in AFFORDANCES:
            c = sc[a] if sc[a].sum() > 0 else marg     # affordance unseen in training: uninformative
            hand_lp[a] = np.log((c + 1.0) / (c + 1.0).sum(axis=1, keepdims=True))
        model = cls(name, modalities, _log_ratio(hp, hn), _log_ratio(vp, vn), hand_lp,
                    {k: 1.0 for k in WEIGHT_KEYS}, 0.0, feature_params)
        model._tune(objects, enc, progress)
        return model

    def _tune(self, objects, enc, progress=None):
        """Coordinate ascent of the weights and eps on the train split's mean log P(true target)."""
        aff_idx = [AFFORDANCES.index(o.affordance) for o in objects]
        hand = np.array([self.hand_lp[a] for a in AFFORDANCES])            # (aff, motion, state)
        n = len(objects)
        seqs = []
        for seq in enc:
            F = len(seq)
            terms = {k: np.zeros((F, n)) for k in WEIGHT_KEYS}
            y = np.full(F, -1)
            for k, (hb, st, vb, yy) in enumerate(seq):
                if hb is not None:
                    terms["head"][k] = self.head_lr[hb]
                if st is not None:
                    terms["hand"][k] = hand[aff_idx, st[0], st[1]]
                if vb is not None:
                    terms["velocity"][k] = self.vel_lr[vb[0], vb[1]]
                y[k] = yy
            seqs.append((terms, y))
        keys = [k for k in WEIGHT_KEYS if k in self.modalities]
        # all trajectories side by side, padded to the longest (padding: no evidence, no label)
        F = max(len(y) for _, y in seqs)
        B = len(seqs)
        stack = {k: np.zeros((F, B, n)) for k in keys}
        Y = np.full((F, B), -1)
        for b, (terms, y) in enumerate(seqs):
            for k in keys:
                stack[k][:len(y), b] = terms[k]
            Y[:len(y), b] = y
        labelled = Y >= 0
        Yc = np.where(labelled, Y, 0)
        count = max(int(labelled.sum()), 1)

        def objective(w, eps):
            L = sum(w[k] * stack[k] for k in keys) if keys else np.zeros((F, B, n))
            L = np.exp(L - L.max(axis=2, keepdims=True))
            post = np.full((B, n), 1.0 / n)
            total = 0.0
            rows = np.arange(B)
            for k in range(F):
                post = ((1 - eps) * post + eps / n) * L[k]
                post /= post.sum(axis=1, keepdims=True)
                m = labelled[k]
                if m.any():
                    total += np.log(np.maximum(post[rows[m], Yc[k, m]], 1e-300)).sum()
            return total / count

        # coordinate ascent from a few starts (the surface has local optima)
        best, w, eps = -math.inf, None, None
        for start_w, start_eps in ((0.5, 0.01), (0.2, 0.2), (1.0, 0.05)):
            cw = {k: (start_w if k in keys else 0.0) for k in WEIGHT_KEYS}
            ce = start_eps
            cur = objective(cw, ce)
            for sweep in range(6):
                changed = False
                for k in keys:
                    for v in _GRID_KAPPA:
                        trial = dict(cw, **{k: v})
                        val = objective(trial, ce)
                        if val > cur + 1e-12:
                            cur, cw, changed = val, trial, True
                for e in _GRID_EPS:
                    val = objective(cw, e)
                    if val > cur + 1e-12:
                        cur, ce, changed = val, e, True
                if not changed:
                    break
            if progress:
                progress(f"tuning {self.name}: start {start_w}/{start_eps}, mean log P(true) {cur:.4f}")
            if cur > best:
                best, w, eps = cur, cw, ce
        self.weights, self.epsilon = w, eps
        self.train_objective = best

    # ---- io
    def to_dict(self):
        return {"kind": self.kind, "name": self.name, "modalities": list(self.modalities),
                "angle_bins": ANGLE_BINS, "speed_edges": list(SPEED_EDGES),
                "head_lr": [float(v) for v in self.head_lr],
                "vel_lr": [[float(v) for v in row] for row in self.vel_lr],
                "hand_lp": {a: [[float(v) for v in row] for row in self.hand_lp[a]] for a in AFFORDANCES},
                "weights": dict(self.weights), "epsilon": self.epsilon,
                "feature_params": dict(self.feature_params),
                **({"front_end": self.front_end} if self.front_end else {})}

    @classmethod
    def from_dict(cls, d):
        if int(d["angle_bins"]) != ANGLE_BINS or [float(x) for x in d["speed_edges"]] != list(SPEED_EDGES):
            raise ValueError(f"fields 'angle_bins', 'speed_edges': this library uses {ANGLE_BINS}, {list(SPEED_EDGES)}")
        model = cls(d["name"], d["modalities"], d["head_lr"], d["vel_lr"], d["hand_lp"],
                    d["weights"], d["epsilon"], d["feature_params"])
        model.front_end = d.get("front_end")
        return model

    def bind(self, objects):
        return BoundSwitching(self, objects)


class BoundSwitching:
    """SwitchingModel on a concrete object list; factors exp(w * log ratio) precomputed per bin."""

    def __init__(self, model, objects):
        self.model, self.n = model, len(objects)
        self.modalities = model.modalities
        w = model.weights
        ex = lambda k, arr: np.exp(w[k] * np.asarray(arr)) if model.uses(k) else None
        self.eh_np, self.ev_np = ex("head", model.head_lr), ex("velocity", model.vel_lr)
        self.eh = self.eh_np.tolist() if self.eh_np is not None else None
        self.ev = self.ev_np.tolist() if self.ev_np is not None else None
        if model.uses("hand"):
            # eo[motion][state] -> per-object factor (each object's affordance)
            fac = {a: np.exp(w["hand"] * model.hand_lp[a]) for a in AFFORDANCES}
            self.eo_np = np.stack([fac[o.affordance] for o in objects], axis=-1)   # (motion, state, n)
            self.eo = [[tuple(self.eo_np[m, s].tolist()) for s in range(N_STATES)] for m in range(N_MOTION)]
        else:
            self.eo = self.eo_np = None
        self.keep = 1.0 - model.epsilon
        self.spread = model.epsilon / self.n
        self.small = self.n <= 16

    def _terms(self, frame):
        """Per-modality factor sequences (lists or arrays) of this frame; absent when unobserved."""
        out = {}
        if self.small:
            if self.eh is not None and frame.head_ok:
                eh = self.eh
                out["head"] = [eh[_bin(a)] for a in frame.theta]
            if self.eo is not None and frame.hand_ok:
                out["hand"] = self.eo[_motion(frame)][frame.state]
            if self.ev is not None and frame.vel_ok:
                ev = self.ev[_speed_band(frame.speed)]
                out["velocity"] = [ev[_bin(a)] for a in frame.beta]
            return out
        if self.eh_np is not None and frame.head_ok:
            b = np.minimum((np.asarray(frame.theta) * (ANGLE_BINS / math.pi)).astype(np.intp), ANGLE_BINS - 1)
            out["head"] = self.eh_np[b]
        if self.eo_np is not None and frame.hand_ok:
            out["hand"] = self.eo_np[_motion(frame), frame.state]
        if self.ev_np is not None and frame.vel_ok:
            b = np.minimum((np.asarray(frame.beta) * (ANGLE_BINS / math.pi)).astype(np.intp), ANGLE_BINS - 1)
            out["velocity"] = self.ev_np[_speed_band(frame.speed)][b]
        return out

    def likelihood(self, frame):
        """Unnormalised per-object likelihood of this frame, or None when nothing is observed."""
        if self.small:                    # the hot path for a few objects: plain floats, no dict
            lik = None
            if self.eh is not None and frame.head_ok:
                eh = self.eh
                lik = [eh[_bin(a)] for a in frame.theta]
            if self.eo is not None and frame.hand_ok:
                eo = self.eo[_motion(frame)][frame.state]
                lik = list(eo) if lik is None else [a * b for a, b in zip(lik, eo)]
            if self.ev is not None and frame.vel_ok:
                ev = self.ev[_speed_band(frame.speed)]
                lv = [ev[_bin(a)] for a in frame.beta]
                lik = lv if lik is None else [a * b for a, b in zip(lik, lv)]
            return lik
        lik = None
        for v in self._terms(frame).values():
            if lik is None:
                lik = v
            elif self.small:
                lik = [a * b for a, b in zip(lik, v)]
            else:
                lik = lik * v
        return lik

    def step(self, post, frame):
        lik = self.likelihood(frame)
        k, sp = self.keep, self.spread
        if self.small:
            if lik is None:
                out = [p * k + sp for p in post]
            else:
                out = [(p * k + sp) * l for p, l in zip(post, lik)]
            s = sum(out)
            if not s > 0:
                return [1.0 / self.n] * self.n
            inv = 1.0 / s
            return [x * inv for x in out]
        p = np.asarray(post) * k + sp
        if lik is not None:
            p = p * lik
        s = p.sum()
        return (p / s) if s > 0 else np.full(self.n, 1.0 / self.n)

    def modality_likelihoods(self, frame):
        """Per modality, the normalised factor of this frame (None when unobserved)."""
        t = self._terms(frame)
        return {m: (_normalised(t[m]) if m in t else None) for m in self.modalities}


MODEL_KINDS = {DiscreteBN.kind: DiscreteBN, SwitchingModel.kind: SwitchingModel}
