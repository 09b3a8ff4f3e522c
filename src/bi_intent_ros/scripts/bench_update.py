#!/usr/bin/env python3
"""Microseconds per posterior update for 3, 30, 300 and 1000 objects, beside a straightforward
reference implementation measured in the same run on the same frames.

    bin/ws-env python src/bi_intent_ros/scripts/bench_update.py [--repeats N]

- `step`: IntentFilter.step(frame), the posterior update proper (transition, likelihood lookup,
  product, normalisation) on precomputed features; the 10 us budget (DESIGN.md) is for this.
- `update`: IntentFilter.update(t, keypoints, base_T_camera), a whole camera frame: features
  (solvePnP head pose, palm normal, velocity, the angles to every object), the step, and the
  Posterior with its Evidence.
- the stage table (the shipped `continuous_intention`, 3 objects): where one camera frame's
  library time goes - solvePnP alone, the head pose around it, the rest of the features, the
  step, the Posterior with its per-modality evidence, and the bi_msgs/IntentPosterior built and
  serialised as intent_node publishes it - against the 100 us budget of issue 14.
- `reference`: the same posterior update written plainly with numpy from the model's tables
  (for the BN: the smoothed joint table marginalised per call; for ours: arrays built and exp
  taken per call); its result is checked against `step` (max |diff|).
"""
import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from bi_intent.dataset import SceneObject, load_dataset
from bi_intent.features import FeatureExtractor
from bi_intent.filter import IntentFilter
from bi_intent.models import ANGLE_BINS, MODALITIES, SPEED_EDGES, discrete_codes
from bi_intent.pipeline import base_points, train

DATA = Path(__file__).resolve().parents[1] / "data" / "mrl1_default"
MODELS = Path(__file__).resolve().parents[1] / "models"


def scene_objects(n, rng):
    affs = ("flexion", "neutral", "both")
    return [SceneObject(f"o{i}", np.array([rng.uniform(0.3, 0.7), rng.uniform(-0.6, 0.6), rng.uniform(0.0, 0.2)]),
                        affs[i % 3], np.array([0.1, 0.1, 0.1])) for i in range(n)]


def reference_step(model, affordances, post, f):
    """Plain numpy version of SwitchingModel's update (no precomputed tables)."""
    n = len(post)
    prior = (1.0 - model.epsilon) * np.asarray(post) + model.epsilon / n
    loglik = np.zeros(n)
    w = model.weights
    if f.head_ok:
        b = np.minimum(np.floor(np.array(f.theta) / np.pi * ANGLE_BINS).astype(int), ANGLE_BINS - 1)
        loglik += w["head"] * np.asarray(model.head_lr)[b]
    band = int(np.searchsorted(np.array(SPEED_EDGES), f.speed, side="right")) if f.vel_ok else -1
    if f.hand_ok:
        loglik += w["hand"] * np.array([model.hand_lp[a][band + 1][f.state] for a in affordances])
    if f.vel_ok:
        b = np.minimum(np.floor(np.array(f.beta) / np.pi * ANGLE_BINS).astype(int), ANGLE_BINS - 1)
        loglik += w["velocity"] * np.asarray(model.vel_lr)[band][b]
    p = prior * np.exp(loglik)
    return p / p.sum()


def reference_bn_step(model, post, f):
    """Plain numpy version of the paper's update: marginalise the smoothed joint table per call."""
    joint = model.counts + model.alpha
    sl = [slice(None)]
    for m, c in zip(MODALITIES, discrete_codes(f)):
        sl.append(slice(None) if (m not in model.modalities or c < 0) else c)
    lik = joint[tuple(sl)].reshape(joint.shape[0], -1).sum(axis=1) / joint.sum(axis=(1, 2, 3))
    p = np.asarray(post) * lik
    return p / p.sum()


def per_call_us(fn, items, repeats):
    """Median over repeats of the mean time per call over all items."""
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for x in items:
            fn(x)
        runs.append((time.perf_counter() - t0) / len(items) * 1e6)
    return statistics.median(runs)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7)
    a = ap.parse_args(argv)
    ds = load_dataset(DATA)
    sw = train(ds, "switching_intention")
    bi = train(ds, "bayesian_intention")
    T = ds.scene.base_T_camera
    frames_in = []
    for tr in ds.split("test"):
        frames_in += [(float(t), p) for t, p in zip(tr.t, base_points(ds.scene, tr))]
    rng = np.random.default_rng(0)
    print(f"{len(frames_in)} frames of the default test split, median of {a.repeats} runs, us per update")
    print(f"{'model':22s} {'objects':>7s} {'step':>9s} {'reference':>10s} {'ref/step':>8s} {'update':>9s} {'max |diff|':>11s}")
    cases = [(bi, ds.scene.objects)] + [(sw, ds.scene.objects if n == 3 else scene_objects(n, rng)) for n in (3, 30, 300, 1000)]
    for model, objs in cases:
        n = len(objs)
        ex = FeatureExtractor(objs, ds.scene.camera, **model.feature_params)
        feats = [ex.extract(t, p, T) for t, p in frames_in]
        filt = IntentFilter(model, objs, ds.scene.camera)
        step_us = per_call_us(filt.step, feats, a.repeats)
        filt.reset()
        upd_us = per_call_us(lambda x: filt.update(x[0], x[1], T), frames_in, max(1, a.repeats // 2))
        affs = [o.affordance for o in objs]
        if model is sw:
            ref_fn = lambda p, f: reference_step(model, affs, p, f)
        else:
            ref_fn = lambda p, f: reference_bn_step(model, p, f)
        state = {"p": np.full(n, 1.0 / n)}

        def ref(f):
            state["p"] = ref_fn(state["p"], f)
        ref_us = per_call_us(ref, feats, a.repeats)
        # agreement over one pass from the uniform prior
        filt.reset()
        p_ref = np.full(n, 1.0 / n)
        worst = 0.0
        for f in feats:
            p_lib = np.asarray(filt.step(f))
            p_ref = ref_fn(p_ref, f)
            worst = max(worst, float(np.abs(p_lib - p_ref).max()))
        ref_txt, diff_txt, ratio = f"{ref_us:10.2f}", f"{worst:11.1e}", f"{ref_us / step_us:8.1f}"
        print(f"{model.name:22s} {n:7d} {step_us:9.2f} {ref_txt:>10s} {ratio:>8s} {upd_us:9.1f} {diff_txt:>11s}")
    stage_breakdown(ds, frames_in, a.repeats)


def stage_breakdown(ds, frames_in, repeats):
    """us per frame of each stage of IntentFilter.update with the shipped continuous model."""
    import io
    import cv2
    import rospy
    from bi_intent.features import FACE_MODEL_ARRAY, FACE_POINTS
    from bi_intent.model_io import load_model
    from bi_intent.ros.conversions import posterior_to_msg
    model = load_model(MODELS / "continuous_intention.yaml")
    objs, T = ds.scene.objects, ds.scene.base_T_camera
    filt = IntentFilter(model, objs, ds.scene.camera)
    ex = filt.extractor
    faces = [[tuple(p[n]) for n in FACE_POINTS] for _, p in frames_in
             if all(p.get(n) is not None and np.all(np.isfinite(p[n])) for n in FACE_POINTS)]
    head = ex.head
    imgs = []
    for face in faces:
        pc = (np.asarray(face) - T[:3, 3]) @ T[:3, :3]
        imgs.append(np.column_stack([head.K[0, 0] * pc[:, 0] / pc[:, 2] + head.K[0, 2],
                                     head.K[1, 1] * pc[:, 1] / pc[:, 2] + head.K[1, 2]]))
    pnp_us = per_call_us(lambda im: cv2.solvePnP(FACE_MODEL_ARRAY, im, head.K, None,
                                                 flags=cv2.SOLVEPNP_SQPNP), imgs, repeats)
    head_us = per_call_us(lambda face: head.direction(face, T), faces, repeats)
    filt.reset()
    feat_us = per_call_us(lambda x: ex.extract(x[0], x[1], T), frames_in, repeats)
    filt.reset()
    feats = [ex.extract(t, p, T) for t, p in frames_in]
    filt.reset()
    step_us = per_call_us(filt.step, feats, repeats)
    # the posterior right after the step on the same frame, as update() does (the step's
    # scores are reused by the evidence)
    post_us = per_call_us(lambda f: (filt.step(f), filt.posterior(f)), feats, repeats) - step_us
    posts = [filt.posterior(f) for f in feats]
    stamp, cache, buf = rospy.Time(1, 0), {}, io.BytesIO()

    def message(post):
        buf.seek(0)
        buf.truncate()
        posterior_to_msg(post, stamp, "base_link", cache).serialize(buf)
    msg_us = per_call_us(message, posts, repeats)
    filt.reset()
    upd_us = per_call_us(lambda x: filt.update(x[0], x[1], T), frames_in, repeats)
    rows = [("head pose (projection, solvePnP, Rodrigues), per face seen", head_us, len(faces)),
            ("  of which solvePnP (SQPNP) alone, the same faces", pnp_us, len(imgs)),
            ("rest of the features (palm, velocity, angles)", feat_us - head_us * len(faces) / len(frames_in),
             len(frames_in)),
            ("step (the filter update proper)", step_us, len(feats)),
            ("Posterior and per-modality evidence", post_us, len(feats)),
            ("IntentPosterior message built and serialised", msg_us, len(posts))]
    print(f"\nwhere one frame's library time goes ({model.name}, {len(objs)} objects, "
          f"median of {repeats} runs, us per frame; budget 100 us, issue 14)")
    for what, us, n in rows:
        print(f"  {what:55s} {us:8.1f}")
    total = feat_us + step_us + post_us + msg_us
    print(f"  {'total (features + step + posterior + message)':55s} {total:8.1f}")
    print(f"  {'IntentFilter.update measured whole (no message)':55s} {upd_us:8.1f}")


if __name__ == "__main__":
    main()
