"""Training and Table I evaluation on an mrl-1 dataset (used by the CLI)."""
import time

import numpy as np
from bi_geometry import apply_transform

from .dataset import KEYPOINT_NAMES
from .features import FeatureExtractor, DEFAULT_FEATURE_PARAMS
from .filter import IntentFilter
from .metrics import early_fraction, score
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
    return names


def learn_hand_thresholds(ds, step_deg=5.0, features=None):
    """gamma_h, gamma_v (rad) from the train split: on a grid (gamma_h 20-85 deg, gamma_v 95-165
    deg), the pair whose hand state carries the most information about the target (mutual
    information of state and target over the labelled frames with the hand observed).
    `features`: optional id -> frames of the train trajectories."""
    gammas, labels = [], []
    for tr in ds.split("train"):
        frames = features[tr.id] if features is not None else trajectory_features(ds.scene, tr)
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


def train(ds, method="bayesian_intention", modalities=MODALITIES, feature_params=None, progress=None,
          features=None):
    """Fit one method on the train split. `features`: optional cache id -> frames."""
    modalities = parse_modalities(modalities)
    fp = dict(DEFAULT_FEATURE_PARAMS, **(feature_params or {}))
    seqs = []
    for tr in ds.split("train"):
        frames = features[tr.id] if features is not None else trajectory_features(ds.scene, tr, fp)
        seqs.append((frames, tr.target))
    if method == OWN_METHOD:
        return SwitchingModel.fit(ds.scene.objects, seqs, modalities, fp, progress=progress)
    mods = METHODS.get(method)
    if mods is None:
        raise ValueError(f"unknown method {method!r}; known: {', '.join(list(METHODS) + [OWN_METHOD])}")
    if method == "bayesian_intention":
        mods = modalities
    elif not set(mods) <= set(modalities):
        raise ValueError(f"method {method} needs modalities {mods}, restricted to {modalities}")
    return DiscreteBN.fit(method, mods, [o.name for o in ds.scene.objects], seqs, feature_params=fp)


def run(model, scene, traj):
    """Replay a trajectory through IntentFilter: predictions, probabilities, per-update us."""
    filt = IntentFilter(model, scene.objects, scene.camera)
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


def evaluate(ds, modalities=MODALITIES, progress=None, train_ds=None, feature_params=None):
    """Train every method on the train split, score on the test split (Table I). With
    `train_ds`, the methods learn on that dataset's train split instead (another scene: a
    method that cannot run on the test scene's objects is listed under 'skipped').
    `feature_params` (e.g. learned thresholds) apply to every method."""
    modalities = parse_modalities(modalities)
    say = progress or (lambda msg: None)
    train_ds = train_ds or ds
    labels = [o.name for o in ds.scene.objects]
    say(f"features of {len(train_ds.splits['train'])} train trajectories")
    fp = dict(DEFAULT_FEATURE_PARAMS, **(feature_params or {}))
    cache = {tr.id: trajectory_features(train_ds.scene, tr, fp) for tr in train_ds.split("train")}
    test_cache = {tr.id: trajectory_features(ds.scene, tr, fp) for tr in ds.split("test")}
    result = {"dataset": str(ds.root), "trained_on": str(train_ds.root), "modalities": list(modalities),
              "labels": labels, "train": list(train_ds.splits["train"]), "test": list(ds.splits["test"]),
              "feature_params": fp, "methods": {}, "confusion": {}, "skipped": {}}
    runs = {}
    for name, mods in methods_for(modalities).items():
        say(f"training {name} ({','.join(mods)})")
        model = train(train_ds, name, mods, feature_params=fp, progress=say, features=cache)
        try:
            model.bind(ds.scene.objects)
        except ValueError as e:
            say(f"skipping {name}: {e}")
            result["skipped"][name] = str(e)
            continue
        y_true, y_pred, lats, early, y_mem = [], [], [], [], []
        tests = ds.split("test")
        for i, tr in enumerate(tests):
            preds, probs, lat = run(model, ds.scene, tr)
            y_true += tr.target
            y_pred += preds
            lats += lat
            early.append(early_fraction(tr.target, preds))
            y_mem += run_memoryless(model, ds.scene, test_cache[tr.id])
            runs.setdefault(name, {})[tr.id] = probs
        say(f"scored {name} on {len(tests)} test trajectories")
        s = score(y_true, y_pred, labels)
        sm = score(y_true, y_mem, labels)
        result["methods"][name] = {
            "modalities": list(mods), "accuracy": s["accuracy"], "precision": s["precision"], "f1": s["f1"],
            "frames": s["frames"], "latency_us_median": float(np.median(lats)),
            "latency_us_p99": float(np.percentile(lats, 99)),
            "early_fraction_median": float(np.median(early)),
            # diagnostic, not Table I: each frame's likelihood alone (no recursion)
            "per_frame_accuracy": sm["accuracy"], "per_frame_f1": sm["f1"],
        }
        if name == OWN_METHOD:
            result["methods"][name]["epsilon"] = model.epsilon
            result["methods"][name]["weights"] = model.weights
        result["confusion"][name] = s["confusion"]
    return result, runs
