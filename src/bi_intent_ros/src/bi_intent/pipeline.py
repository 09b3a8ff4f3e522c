"""Training and Table I evaluation on an mrl-1 dataset (used by the CLI)."""
import time

import numpy as np
from bi_geometry import apply_transform

from .dataset import HAND_POINTS, KEYPOINT_NAMES
from .features import FeatureExtractor, DEFAULT_FEATURE_PARAMS
from .filter import IntentFilter
from .metrics import early_fraction, score
from .continuous import METHOD as CONTINUOUS, WINDOW_TIMES_S as CONTINUOUS_WINDOWS, fit_continuous
from .frontend import (MIN_TRAJECTORIES, FeatureCache, fit_front_end, frame_rate, grouped_folds,
                       learn_hand_thresholds, window_candidates)  # noqa: F401 (learn_hand_thresholds: API)
from .models import METHODS, MODALITIES, OWN_METHOD, DiscreteBN, SwitchingModel, parse_modalities


def base_points(scene, traj):
    """Per frame, dict name -> base-frame point (3,) or None."""
    T = scene.base_T_camera
    pb = {n: apply_transform(T, traj.points[n]) for n in KEYPOINT_NAMES}
    frames = []
    for k in range(len(traj.t)):
        d = {}
        for n in KEYPOINT_NAMES:
            p = pb[n][k]
            d[n] = None if np.isnan(p).any() else p
        frames.append(d)
    return frames


def trajectory_features(scene, traj, feature_params=None):
    ex = FeatureExtractor(scene.objects, scene.camera, **(feature_params or {}))
    pts = base_points(scene, traj)
    return [ex.extract(float(t), p, scene.base_T_camera) for t, p in zip(traj.t, pts)]


def methods_for(modalities):
    """The paper's methods whose modalities are all in `modalities`, plus ours."""
    mods = set(modalities)
    names = {}
    for name, need in METHODS.items():
        if name == "bayesian_intention":
            names[name] = tuple(m for m in MODALITIES if m in mods)
        elif set(need) <= mods:
            names[name] = need
    names[OWN_METHOD] = tuple(m for m in MODALITIES if m in mods)
    names[CONTINUOUS] = tuple(m for m in MODALITIES if m in mods)
    return names


ALL_METHODS = tuple(METHODS) + (OWN_METHOD, CONTINUOUS)


def train(ds, method="bayesian_intention", modalities=MODALITIES, feature_params=None, progress=None,
          features=None, fixed_features=False, cache=None):
    """Fit one method on the train split. The feature front end: `feature_params` when given
    (kept as they are), the defaults with `fixed_features`, else fitted on the train split
    (frontend.fit_front_end; for continuous_intention its own cross-validation). `features`:
    optional cache id -> frames (with the feature_params given); `cache`: a FeatureCache of
    the train trajectories to reuse."""
    modalities = parse_modalities(modalities)
    if method not in ALL_METHODS:
        raise ValueError(f"unknown method {method!r}; known: {', '.join(ALL_METHODS)}")
    mods = METHODS.get(method, modalities)
    if method == "bayesian_intention":
        mods = modalities
    elif method in METHODS and not set(mods) <= set(modalities):
        raise ValueError(f"method {method} needs modalities {mods}, restricted to {modalities}")
    say = progress or (lambda m: None)
    trains = ds.split("train")
    fit_features = feature_params is None and not fixed_features
    if fit_features and cache is None:
        cache = FeatureCache(ds.scene, trains)
    if method == CONTINUOUS:
        return _train_continuous(ds, mods, feature_params, fixed_features, cache, say)
    front = None
    if fit_features:
        front = fit_front_end(ds, mods, method, progress=say, cache=cache)
        fp = front.params
    else:
        fp = dict(DEFAULT_FEATURE_PARAMS, **(feature_params or {}))
    if fit_features:
        seqs = [(cache.frames(tr.id, fp), tr.target) for tr in trains]
    else:
        seqs = [(features[tr.id] if features is not None else trajectory_features(ds.scene, tr, fp), tr.target)
                for tr in trains]
    if method == OWN_METHOD:
        model = SwitchingModel.fit(ds.scene.objects, seqs, mods, fp, progress=say)
    else:
        model = DiscreteBN.fit(method, mods, [o.name for o in ds.scene.objects], seqs, feature_params=fp)
    model.front_end = front.summary() if front is not None else None
    return model


def _train_continuous(ds, mods, feature_params, fixed_features, cache, say):
    trains = ds.split("train")
    ids = [tr.id for tr in trains]
    base = dict(DEFAULT_FEATURE_PARAMS, **(feature_params or {}))
    if cache is None:
        cache = FeatureCache(ds.scene, trains, base)
    fold_of, k, grouping = grouped_folds(ids, getattr(ds, "people", None))
    fps = frame_rate(trains)
    if feature_params is not None or fixed_features or fps is None or len(ids) < MIN_TRAJECTORIES:
        if feature_params is None and not fixed_features:
            say(f"{CONTINUOUS}: velocity window not fitted ({len(ids)} train trajectories, at least "
                f"{MIN_TRAJECTORIES} needed); using {base['velocity_window_s']:.4f} s")
        windows = [base["velocity_window_s"]]
    else:
        windows = window_candidates(fps, CONTINUOUS_WINDOWS)
    if len(ids) < 2:
        raise ValueError(f"{CONTINUOUS}: the train split has {len(ids)} trajectory; at least 2 are needed")
    k = max(k, 2)
    model, report = fit_continuous(ds.scene, cache, ids, {i: ds.trajectories[i].target for i in ids},
                                   mods, [fold_of[i] for i in ids], k, windows, base, progress=say)
    report.update({"grouping": grouping, "folds": k})
    return model


def run(model, scene, traj, filt=None):
    """Replay a trajectory through IntentFilter: predictions, probabilities, per-update us.
    `filt`: a filter to reuse (its posterior is reset; a model's person adaptation is kept)."""
    if filt is None:
        filt = IntentFilter(model, scene.objects, scene.camera)
    else:
        filt.reset()
    pts = base_points(scene, traj)
    preds, probs, lat = [], [], []
    clock = time.perf_counter
    for t, p in zip(traj.t, pts):
        t0 = clock()
        post = filt.update(float(t), p, scene.base_T_camera)
        lat.append((clock() - t0) * 1e6)
        preds.append(post.predicted)
        probs.append(post.probabilities)
    return preds, np.array(probs), lat


def run_memoryless(model, scene, frames):
    """Diagnostic: argmax of the frame's own likelihood (uniform prior every frame)."""
    bound = model.bind(scene.objects)
    names = [o.name for o in scene.objects]
    uni = [1.0 / len(names)] * len(names)
    return [names[int(np.argmax(bound.step(uni, f)))] for f in frames]


STREAM_RETURN_S = 0.8     # s, the hand's way back between two takes in the stream replay


def _return_frames(last, first, dt, seconds=STREAM_RETURN_S):
    """Base-frame keypoints of the hand going back (minimum jerk) from `last` (the end of one
    take) to the wrist of `first` (the next take's first frame with the wrist seen): the hand
    points move with the wrist, the face stays as it was. Nothing without a wrist on both sides."""
    a = last.get("wrist")
    b = first.get("wrist") if first else None
    if a is None or b is None or not dt > 0:
        return []
    n = max(1, int(round(seconds / dt)))
    out = []
    for k in range(1, n + 1):
        s = k / n
        s = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
        off = (b - a) * s
        out.append({name: (None if p is None else (p + off if name in HAND_POINTS else p))
                    for name, p in last.items()})
    return out


def run_stream(model, ds, tests, filt):
    """Diagnostic, not Table I: the test takes replayed back to back through one filter, as a
    live node sees them (no reset between reaches; the hand goes back, unlabelled, from where a
    take ended to where the next begins; the person adaptation, when on, starts afresh at a new
    person).
    Returns (labelled frames' true targets, predictions)."""
    y_true, y_pred = [], []
    t_end, last = 0.0, None
    for i, tr in enumerate(tests):
        pts = base_points(ds.scene, tr)
        if i and person_of(ds, tr) != person_of(ds, tests[i - 1]):
            if filt.adapt:
                filt.reset_person()
            last = None
        dt = float(np.median(np.diff(tr.t))) if len(tr.t) > 1 else 1.0 / 30.0
        if last is not None:
            for p in _return_frames(last, next((p for p in pts if p["wrist"] is not None), None), dt):
                t_end += dt
                filt.update(t_end, p, ds.scene.base_T_camera)
        t0 = t_end + dt - float(tr.t[0])
        for t, p, y in zip(tr.t, pts, tr.target):
            post = filt.update(float(t) + t0, p, ds.scene.base_T_camera)
            if y:
                y_true.append(y)
                y_pred.append(post.predicted)
        t_end = float(tr.t[-1]) + t0
        seen = [p for p in pts if p["wrist"] is not None]
        last = seen[-1] if seen else last
    return y_true, y_pred


def person_of(ds, tr):
    return ds.people.get(tr.id, "")


def test_order(ds):
    """The test trajectories person by person (splits.yaml's `people`; one group without it),
    each person's in the split's order."""
    tests = ds.split("test")
    first = {}
    for tr in tests:
        first.setdefault(person_of(ds, tr), len(first))
    return sorted(tests, key=lambda tr: first[person_of(ds, tr)])


def evaluate(ds, modalities=MODALITIES, progress=None, train_ds=None, feature_params=None,
             fixed_features=False, methods=None, adapt=True):
    """Train every method on the train split, score on the test split (Table I). With
    `train_ds`, the methods learn on that dataset's train split instead (another scene: a
    method that cannot run on the test scene's objects is listed under 'skipped').
    `feature_params` apply to every method as given; otherwise each method's front end is
    fitted on the train split (the defaults with `fixed_features`). `methods`: a subset of the
    names to run. `adapt`: the test trajectories are replayed in order through one filter per
    method, so a model that adapts to the person (continuous_intention) carries what it learnt
    from one reach to the next (False: a fresh filter per trajectory); when splits.yaml names
    the test trajectories' people, they are replayed person by person and the adaptation starts
    afresh at each new person (as the node's reset_person when someone else steps in)."""
    modalities = parse_modalities(modalities)
    say = progress or (lambda msg: None)
    train_ds = train_ds or ds
    labels = [o.name for o in ds.scene.objects]
    say(f"features of {len(train_ds.splits['train'])} train trajectories")
    fixed = dict(DEFAULT_FEATURE_PARAMS, **(feature_params or {}))
    fit = feature_params is None and not fixed_features
    cache = FeatureCache(train_ds.scene, train_ds.split("train"), fixed)
    test_cache = FeatureCache(ds.scene, ds.split("test"), fixed)
    result = {"dataset": str(ds.root), "trained_on": str(train_ds.root), "modalities": list(modalities),
              "labels": labels, "train": list(train_ds.splits["train"]), "test": list(ds.splits["test"]),
              "feature_params": fixed, "front_end": "fitted on the train split" if fit else "fixed",
              "methods": {}, "confusion": {}, "skipped": {}}
    runs = {}
    todo = methods_for(modalities)
    if methods is not None:
        unknown = [m for m in methods if m not in todo]
        if unknown:
            raise ValueError(f"methods {', '.join(unknown)} not available for modalities "
                             f"{','.join(modalities)}; choose from {', '.join(todo)}")
        todo = {m: todo[m] for m in methods}
    for name, mods in todo.items():
        say(f"training {name} ({','.join(mods)})")
        model = train(train_ds, name, mods, feature_params=feature_params, progress=say,
                      fixed_features=fixed_features, cache=cache,
                      features={i: cache.frames(i) for i in cache.ids} if not fit else None)
        try:
            filt = IntentFilter(model, ds.scene.objects, ds.scene.camera, adapt=adapt)
        except ValueError as e:
            say(f"skipping {name}: {e}")
            result["skipped"][name] = str(e)
            continue
        y_true, y_pred, lats, early, y_mem = [], [], [], [], []
        tests = test_order(ds)
        for i, tr in enumerate(tests):
            if adapt and i and person_of(ds, tr) != person_of(ds, tests[i - 1]):
                filt.reset_person()
            preds, probs, lat = run(model, ds.scene, tr, filt if adapt else None)
            y_true += tr.target
            y_pred += preds
            lats += lat
            early.append(early_fraction(tr.target, preds))
            y_mem += run_memoryless(model, ds.scene, test_cache.frames(tr.id, model.feature_params))
            runs.setdefault(name, {})[tr.id] = probs
        say(f"scored {name} on {len(tests)} test trajectories")
        s = score(y_true, y_pred, labels)
        st = score(*run_stream(model, ds, tests, IntentFilter(model, ds.scene.objects, ds.scene.camera,
                                                               adapt=adapt)), labels)
        sm = score(y_true, y_mem, labels)
        result["methods"][name] = {
            "modalities": list(mods), "accuracy": s["accuracy"], "precision": s["precision"], "f1": s["f1"],
            "frames": s["frames"], "latency_us_median": float(np.median(lats)),
            "latency_us_p99": float(np.percentile(lats, 99)),
            "early_fraction_median": float(np.median(early)),
            # diagnostic, not Table I: each frame's likelihood alone (no recursion)
            "per_frame_accuracy": sm["accuracy"], "per_frame_f1": sm["f1"],
            # diagnostic, not Table I: the test takes back to back through one filter (run_stream)
            "stream_accuracy": st["accuracy"],
            "feature_params": dict(model.feature_params),
        }
        if getattr(model, "front_end", None):
            result["methods"][name]["front_end"] = model.front_end
        if name == "bayesian_intention":
            result["feature_params"] = dict(model.feature_params)
        if name == OWN_METHOD:
            result["methods"][name]["epsilon"] = model.epsilon
            result["methods"][name]["weights"] = model.weights
        result["confusion"][name] = s["confusion"]
    return result, runs
