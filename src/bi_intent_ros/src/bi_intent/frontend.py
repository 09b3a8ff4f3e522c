"""The feature front end fitted on the train split (issue 12): the velocity window, the speed
under which the hand counts as still, and the palm thresholds, chosen for the sensor and the
people in the data instead of the constants of the synthetic 30 FPS camera.

Procedure (`fit_front_end`), on the train split only:
1. The frame rate is read from the timestamps (median frame interval).
2. The at-rest speed noise: for each candidate window, the 95th percentile of the wrist speed
   over the frames before the intent starts (the leading frames without a target); when every
   frame is labelled, over the still frames at either end of each trajectory (the wrist within
   2 cm of its first or its final position, rest_speed_noise); without either the min_speed
   grid is the absolute one only, with a warning.
3. Candidates: windows of 33, 67, 100, 133, 200 and 267 ms (1-8 frames of a 30 FPS camera),
   each rounded to a whole number of frames at the data's rate, and min_speed the absolute grid 0.05-0.5 m/s
   plus 1, 1.5, 2, 3 and 4 times the at-rest noise of that window; the defaults are candidates
   too.
4. Each candidate is scored by grouped K-fold cross-validation over the train trajectories
   (grouped by person when splits.yaml names two or more, else by trajectory; K = 5 or the
   number of groups): the model is counted on the other folds and run, with its recursion, on
   the held-out fold; the score is the held-out per-frame accuracy, ties broken by the mean
   log-probability of the true target. The best candidate wins.
5. gamma_h and gamma_v (when the hand modality is used): the pair whose hand state carries the
   most mutual information about the target (pipeline.learn_hand_thresholds).
With fewer than 4 train trajectories or no labelled frame the documented defaults
(features.DEFAULT_FEATURE_PARAMS) are kept and the report says why.
"""
import copy
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .features import DEFAULT_FEATURE_PARAMS, STILL_RADIUS_M, FeatureExtractor, check_feature_params

WINDOW_TIMES_S = (1 / 30, 2 / 30, 3 / 30, 4 / 30, 6 / 30, 8 / 30)   # the 30 FPS camera's 1-8 frames
MIN_SPEED_GRID = (0.05, 0.1, 0.15, 0.2, 0.25, 0.35, 0.5)
REST_MULTIPLES = (1.0, 1.5, 2.0, 3.0, 4.0)
MIN_TRAJECTORIES = 4
K_FOLDS = 5
CV_EM_ITERATIONS = 40      # EM sweeps per cross-validation fit (the final fit runs to convergence)
VELOCITY_ATTRS = ("vel_ok", "vel_reason", "velocity", "speed", "beta", "displacement", "moved")


class FrontEndWarning(UserWarning):
    """The split cannot support a fit; defaults are used (the message says which and why)."""


def frame_rate(trajectories):
    """Frames per second from the timestamps: 1 / median frame interval over all trajectories."""
    dts = np.concatenate([np.diff(tr.t) for tr in trajectories if len(tr.t) > 1] or [np.zeros(0)])
    if dts.size == 0 or not np.median(dts) > 0:
        return None
    return float(1.0 / np.median(dts))


def window_candidates(fps, times=WINDOW_TIMES_S, default=None):
    """Velocity windows (s): each time of `times` as a whole number (>= 1) of frames at `fps`,
    de-duplicated, and `default` unless one of them is it to within a microsecond (the frame
    rate read from timestamps is 29.999999999999996 Hz, not 30)."""
    out = sorted({max(1, round(t * fps)) / fps for t in times})
    if default is not None and all(abs(w - default) > 1e-6 for w in out):
        out = sorted(out + [default])
    return out


class FeatureCache:
    """Per trajectory, the frames of a scene with the velocity part recomputed per window:
    the head pose (solvePnP) and palm are computed once, the cheap velocity per parameter set."""

    def __init__(self, scene, trajectories, base_params=None):
        from .pipeline import base_points
        self.scene = scene
        self.ids = [tr.id for tr in trajectories]
        self.trajectories = {tr.id: tr for tr in trajectories}
        self.base_params = check_feature_params(base_params or {})
        self.points = {tr.id: base_points(scene, tr) for tr in trajectories}
        self.base = {}
        self._velocity = {}
        for tr in trajectories:
            ex = FeatureExtractor(scene.objects, scene.camera, **self.base_params)
            self.base[tr.id] = [ex.extract(float(t), p, scene.base_T_camera)
                                for t, p in zip(tr.t, self.points[tr.id])]

    def frames(self, traj_id, params=None):
        """Frames of one trajectory under `params` (velocity window, min_speed, long window and
        palm thresholds; the head settings of the cache)."""
        p = check_feature_params(dict(self.base_params, **(params or {})))
        key = (traj_id, p["velocity_window_s"], p["min_speed"], p["long_window_s"], p["gamma_h"], p["gamma_v"])
        hit = self._velocity.get(key)
        if hit is not None:
            return hit
        ex = FeatureExtractor(self.scene.objects, None, **dict(p, head_method="fit"))
        tr = self.trajectories[traj_id]
        out = []
        for t, pts, base in zip(tr.t, self.points[traj_id], self.base[traj_id]):
            v = ex.extract(float(t), {"wrist": pts["wrist"]})
            f = copy.copy(base)
            for a in VELOCITY_ATTRS:
                setattr(f, a, getattr(v, a))
            if f.hand_ok:
                f.state = ex.hand_state(f.gamma)
            out.append(f)
        self._velocity[key] = out
        return out

    def speeds(self, traj_id, window_s):
        """Wrist speed per frame (nan where none) for a window, any min_speed."""
        return np.array([f.speed for f in self.frames(traj_id, {"velocity_window_s": window_s,
                                                                "min_speed": 0.0})])


MIN_REST_FRAMES = 10


def rest_speed_noise(cache, ids, window_s, quantile=95.0):
    """The `quantile` of the wrist speed over the frames at rest, or None (fewer than
    MIN_REST_FRAMES of them). At rest: the leading frames without a target; when the labels
    cover whole trajectories (a recording labelled from its first frame), the frames before the
    wrist first leaves STILL_RADIUS_M of its first position, and those more than a velocity window
    after it last enters that radius of its final one (the hand waiting before the reach, and
    resting at the object once the window no longer spans the reach)."""
    lead = [v for i in ids for v in _lead_speeds(cache, i, window_s)]
    vals = lead if len(lead) >= MIN_REST_FRAMES else \
        [v for i in ids for v in _still_speeds(cache, i, window_s)]
    if len(vals) < MIN_REST_FRAMES:
        return None
    return float(np.percentile(vals, quantile))


def _lead_speeds(cache, i, window_s):
    """Trajectory i's finite wrist speeds before its first labelled frame."""
    sp = cache.speeds(i, window_s)
    out = []
    for k, y in enumerate(cache.trajectories[i].target):
        if y:
            break
        if math.isfinite(sp[k]):
            out.append(sp[k])
    return out


def _still_speeds(cache, i, window_s):
    """Trajectory i's finite wrist speeds while the wrist is within STILL_RADIUS_M of its first
    position (before the reach: the window looks back, no lag), and of its final position once
    a velocity window has passed since it came within it (at the object)."""
    sp = cache.speeds(i, window_s)
    wrist = np.array([p["wrist"] if p.get("wrist") is not None else (np.nan,) * 3
                      for p in cache.points[i]], float)
    seen = np.nonzero(np.all(np.isfinite(wrist), axis=1))[0]
    if len(seen) < 2:
        return []
    out = []
    near = np.linalg.norm(wrist - wrist[seen[0]], axis=1) < STILL_RADIUS_M
    for k in seen:
        if not near[k]:
            break
        if math.isfinite(sp[k]):
            out.append(sp[k])
    near = np.linalg.norm(wrist - wrist[seen[-1]], axis=1) < STILL_RADIUS_M
    entry = seen[-1]
    for k in seen[::-1]:
        if not near[k]:
            break
        entry = k
    t = cache.trajectories[i].t
    return out + [sp[k] for k in seen if k >= entry and t[k] - t[entry] >= window_s and math.isfinite(sp[k])]


def grouped_folds(ids, people=None, k=K_FOLDS):
    """Fold index per trajectory id: by person when there are two or more, else by trajectory
    (round robin over the sorted ids, so each fold mixes the targets)."""
    people = people or {}
    names = sorted({people[i] for i in ids if i in people})
    if len(names) >= 2 and all(i in people for i in ids):
        kk = min(k, len(names))
        which = {n: j % kk for j, n in enumerate(names)}
        return {i: which[people[i]] for i in ids}, kk, "person"
    kk = min(k, len(ids))
    return {i: j % kk for j, i in enumerate(sorted(ids))}, kk, "trajectory"


@dataclass
class FrontEndFit:
    params: dict                                    # the feature parameters to use
    fitted: bool                                    # False: the defaults, see `warnings`
    fps: float = None
    rest_speed_q95: dict = field(default_factory=dict)   # window s -> m/s
    grouping: str = ""
    folds: int = 0
    cv_accuracy: float = None                       # % of the chosen candidate
    default_cv_accuracy: float = None               # % of the defaults, same folds
    candidates: int = 0
    warnings: list = field(default_factory=list)

    def summary(self):
        out = {"fitted": self.fitted, "fps": self.fps, "grouping": self.grouping, "folds": self.folds,
               "candidates": self.candidates, "cv_accuracy": self.cv_accuracy,
               "default_cv_accuracy": self.default_cv_accuracy,
               "rest_speed_q95": {f"{k:.4f}": v for k, v in self.rest_speed_q95.items()},
               "warnings": list(self.warnings)}
        return out


def _parents(frames, labels, index):
    """Per frame the paper's parents with beta's argmin whatever the speed, the speed, and the
    label: (codes (F, 3), speed (F,), labels (F,))."""
    c = np.full((len(frames), 3), -1, np.int64)
    sp = np.full(len(frames), np.nan)
    for k, f in enumerate(frames):
        if f.head_ok:
            th = f.theta
            c[k, 0] = min(range(len(th)), key=th.__getitem__)
        if f.hand_ok:
            c[k, 1] = f.state
        if f.vel_ok:
            b = f.beta
            c[k, 2] = min(range(len(b)), key=b.__getitem__)
            sp[k] = f.speed
    y = np.array([index[t] if t else -1 for t in labels], np.int64)
    return c, sp, y


def _with_min_speed(parents, min_speed):
    c, sp, y = parents
    c = c.copy()
    c[~(sp >= min_speed), 2] = -1
    return c, y


def filter_codes(bound, coded):
    """Batched recursion of a BoundDiscreteBN over trajectories of codes: per trajectory the
    (F, n) posteriors, prior = previous posterior, uniform at the start."""
    out = []
    B = len(coded)
    if B == 0:
        return out
    n = bound.n
    F = max(len(c) for c, _ in coded)
    from .models import MODALITIES
    used = np.array([m in bound.modalities for m in MODALITIES])
    idx = np.zeros((B, F, 3), np.int64)
    for b, (c, _) in enumerate(coded):
        idx[b, :len(c)] = np.where(used, c + 1, 0)
    L = bound.dense[idx[..., 0], idx[..., 1], idx[..., 2]]        # (B, F, n)
    post = np.full((B, n), 1.0 / n)
    hist = np.empty((B, F, n))
    for k in range(F):
        q = post * L[:, k]
        s = q.sum(axis=1, keepdims=True)
        post = q / s if np.all(s > 0) else np.where(s > 0, q / np.where(s > 0, s, 1.0), L[:, k])
        hist[:, k] = post
    return [hist[b, :len(c)] for b, (c, _) in enumerate(coded)]


def score_posteriors(posts, labels):
    """(accuracy %, mean log P(true), median early fraction) of per-trajectory posteriors (F, n)
    against label arrays (F,) (object index, -1 = none), over the labelled frames; a
    trajectory's early fraction is where its prediction stays right (metrics.early_fraction)."""
    hit = tot = 0
    lp = 0.0
    early = []
    for P, y in zip(posts, labels):
        m = y >= 0
        pred = P.argmax(axis=1)
        hit += int((pred[m] == y[m]).sum())
        tot += int(m.sum())
        lp += float(np.log(np.maximum(P[m, y[m]], 1e-12)).sum())
        bad = np.nonzero(m & (pred != y))[0]
        early.append((bad[-1] + 1) / len(y) if len(bad) else 0.0)
    if not tot:
        return 0.0, -math.inf, 1.0
    return 100.0 * hit / tot, lp / tot, float(np.median(early))


def cv_score(fit_fn, coded, folds, k):
    """Grouped K-fold: fit_fn(train coded list) -> bound model; scored on the held-out folds."""
    posts, held = [], []
    for j in range(k):
        tr = [c for c, f in zip(coded, folds) if f != j]
        te = [c for c, f in zip(coded, folds) if f == j]
        if not tr or not te:
            continue
        bound = fit_fn(tr)
        posts += filter_codes(bound, te)
        held += te
    return score_posteriors(posts, [y for _, y in held])[:2]


def learn_hand_thresholds(ds, step_deg=5.0, features=None):
    """gamma_h, gamma_v (rad) from the train split: on a grid (gamma_h 20-85 deg, gamma_v 95-165
    deg), the pair whose hand state carries the most information about the target (mutual
    information of state and target over the labelled frames with the hand observed).
    `features`: optional id -> frames of the train trajectories."""
    gammas, labels = [], []
    for tr in ds.split("train"):
        frames = features[tr.id] if features is not None else _trajectory_features(ds.scene, tr)
        for f, y in zip(frames, tr.target):
            if y and f.hand_ok:
                gammas.append(f.gamma)
                labels.append(y)
    if not gammas:
        raise ValueError("learn_hand_thresholds: no labelled frame with the hand observed in the train split")
    g = np.degrees(np.array(gammas))
    names = sorted(set(labels))
    y = np.array([names.index(x) for x in labels])
    best = None
    for gh in np.arange(20.0, 85.0 + 1e-9, step_deg):
        for gv in np.arange(95.0, 165.0 + 1e-9, step_deg):
            state = np.where(g < gh, 0, np.where(g < gv, 1, 2))
            joint = np.zeros((3, len(names)))
            np.add.at(joint, (state, y), 1.0)
            joint /= joint.sum()
            ps, py = joint.sum(axis=1, keepdims=True), joint.sum(axis=0, keepdims=True)
            nz = joint > 0
            mi = float((joint[nz] * np.log(joint[nz] / (ps @ py)[nz])).sum())
            if best is None or mi > best[0] + 1e-12:
                best = (mi, gh, gv)
    return {"gamma_h": float(np.radians(best[1])), "gamma_v": float(np.radians(best[2]))}


def _trajectory_features(scene, tr):
    from .pipeline import trajectory_features
    return trajectory_features(scene, tr)


def fit_front_end(ds, modalities, method="bayesian_intention", progress=None, cache=None):
    """Fit the front end for the paper's network (or a baseline) on ds's train split; returns
    a FrontEndFit whose `params` go into the model file. See the module docstring."""
    from .models import DiscreteBN
    say = progress or (lambda m: None)
    trains = ds.split("train")
    defaults = dict(DEFAULT_FEATURE_PARAMS)
    fit = FrontEndFit(params=defaults, fitted=False)
    fit.fps = frame_rate(trains)
    labelled = sum(1 for tr in trains for y in tr.target if y)
    if len(trains) < MIN_TRAJECTORIES or labelled == 0 or fit.fps is None:
        why = (f"the train split has {len(trains)} trajector{'y' if len(trains) == 1 else 'ies'} "
               f"(at least {MIN_TRAJECTORIES} are needed for cross-validation)"
               if len(trains) < MIN_TRAJECTORIES else "the train split has no labelled frame"
               if labelled == 0 else "the timestamps give no frame rate")
        msg = f"front end not fitted: {why}; using the defaults {_describe(defaults)}"
        fit.warnings.append(msg)
        warnings.warn(msg, FrontEndWarning)
        say(msg)
        return fit
    cache = cache or FeatureCache(ds.scene, trains)
    ids = [tr.id for tr in trains]
    objects = [o.name for o in ds.scene.objects]
    index = {o: i for i, o in enumerate(objects)}
    fold_of, k, fit.grouping = grouped_folds(ids, getattr(ds, "people", None))
    folds = [fold_of[i] for i in ids]
    fit.folds = k
    name = method

    def fitter(mods):
        return lambda tr: DiscreteBN.fit_codes(name, mods, objects, tr, em_iterations=CV_EM_ITERATIONS).bind(ds.scene.objects)

    params = dict(defaults)
    if "hand" in modalities:
        try:
            params.update(learn_hand_thresholds(ds, features={i: cache.frames(i) for i in ids}))
        except ValueError as e:
            fit.warnings.append(f"palm thresholds kept at the defaults: {e}")
    best = None
    windows = window_candidates(fit.fps, default=defaults["velocity_window_s"])
    if "velocity" not in modalities:
        windows = [defaults["velocity_window_s"]]
    no_rest = False
    for w in sorted(windows):
        parents = [_parents(cache.frames(i, dict(params, velocity_window_s=w, min_speed=0.0)),
                            ds.trajectories[i].target, index) for i in ids]
        q = rest_speed_noise(cache, ids, w)
        if q is None:
            no_rest = True
        else:
            fit.rest_speed_q95[w] = q
        speeds = set(MIN_SPEED_GRID) | {defaults["min_speed"]}
        if q is not None:
            speeds |= {round(m * q, 4) for m in REST_MULTIPLES}
        if "velocity" not in modalities:
            speeds = {defaults["min_speed"]}
        for ms in sorted(speeds):
            coded = [_with_min_speed(p, ms) for p in parents]
            acc, lp = cv_score(fitter(modalities), coded, folds, k)
            fit.candidates += 1
            cand = dict(params, velocity_window_s=w, min_speed=ms)
            if abs(w - defaults["velocity_window_s"]) < 1e-6 and ms == defaults["min_speed"]:
                fit.default_cv_accuracy = acc
            if best is None or (acc, lp) > best[:2]:
                best = (acc, lp, cand)
    if no_rest and "velocity" in modalities:
        fit.warnings.append("no frames at rest (no leading frames without a target, no still frames at the "
                            "ends of the trajectories) for some windows: "
                            "min_speed chosen from the absolute grid "
                            f"{', '.join(str(v) for v in MIN_SPEED_GRID)} m/s there")
    fit.cv_accuracy, _, fit.params = best
    fit.fitted = True
    for m in fit.warnings:
        say(m)
    say(f"front end fitted on {len(ids)} train trajectories ({k} folds by {fit.grouping}, "
        f"{fit.candidates} candidates): {_describe(fit.params)}, cv accuracy {fit.cv_accuracy:.1f} % "
        f"(defaults {fit.default_cv_accuracy:.1f} %)" if fit.default_cv_accuracy is not None else
        f"front end fitted: {_describe(fit.params)}")
    return fit


def _describe(p):
    return (f"velocity_window_s {p['velocity_window_s']:.4f} s, min_speed {p['min_speed']:.3f} m/s, "
            f"gamma_h {math.degrees(p['gamma_h']):.0f} deg, gamma_v {math.degrees(p['gamma_v']):.0f} deg")
