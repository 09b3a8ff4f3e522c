#!/usr/bin/env python3
"""Microseconds per posterior update for 3, 30, 300 and 1000 objects, beside a straightforward
reference implementation measured in the same run on the same frames.

    bin/ws-env python src/bi_intent_ros/scripts/bench_update.py [--repeats N] [--pnp-alternatives]
        [--clock wall|cpu] [--stages-only]

- `step`: IntentFilter.step(frame), the posterior update proper (transition, likelihood lookup,
  product, normalisation) on precomputed features; the 10 us budget (DESIGN.md) is for this.
- `update`: IntentFilter.update(t, keypoints, base_T_camera), a whole camera frame: features
  (solvePnP head pose, palm normal, velocity, the angles to every object), the step, and the
  Posterior with its Evidence.
- the stage table (per model of `--stage-models`: the node's default model and the shipped
  `continuous_intention`, 3 objects): where one keypoints message's library time goes on the
  node's path - the PersonKeypoints bytes decoded to points, solvePnP alone, the head pose
  around it, the rest of the features, the step, the Posterior with its per-modality evidence,
  and the bi_msgs/IntentPosterior built and serialised as intent_node publishes it - against
  the 100 us budget of issue 14. The stages are timed apart, each on every frame in turn; the
  last line times the frame's whole path (update and message) frame by frame, where each stage
  finds the caches the others left (a few us more than the sum).
- `--pnp-alternatives`: solvePnP variants (EPnP, SQPnP then LM, warm starts from the previous
  frame's pose) timed beside SQPnP, with the angle of their head direction to SQPnP's.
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


CLOCK = {"wall": time.perf_counter, "cpu": time.thread_time}
clock = CLOCK["wall"]


def per_call_us(fn, items, repeats, both=False):
    """Median over repeats of the mean time per call over all items; with `both`, (median,
    minimum): on a shared machine the minimum is the run least slowed by other processes.
    `--clock cpu` times the thread's CPU time instead (a run preempted by another process
    does not count the time it waited, so the figure moves less with the machine's load)."""
    runs = []
    for _ in range(repeats):
        t0 = clock()
        for x in items:
            fn(x)
        runs.append((clock() - t0) / len(items) * 1e6)
    return (statistics.median(runs), min(runs)) if both else statistics.median(runs)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--stage-models", default="default.yaml,continuous_intention.yaml",
                    help="models/ files for the stage table (default: the node's default, ours)")
    ap.add_argument("--pnp-alternatives", action="store_true",
                    help="also time solvePnP variants (warm starts, refinement) against SQPnP")
    ap.add_argument("--clock", choices=sorted(CLOCK), default="wall",
                    help="wall time (default) or the thread's CPU time (steadier on a loaded machine)")
    ap.add_argument("--stages-only", action="store_true", help="only the stage table(s)")
    a = ap.parse_args(argv)
    global clock
    clock = CLOCK[a.clock]
    ds = load_dataset(DATA)
    sw = train(ds, "switching_intention")
    bi = train(ds, "bayesian_intention")
    T = ds.scene.base_T_camera
    frames_in = []
    for tr in ds.split("test"):
        frames_in += [(float(t), p) for t, p in zip(tr.t, base_points(ds.scene, tr))]
    rng = np.random.default_rng(0)
    print(f"clock: {a.clock}")
    if a.stages_only:
        for model_file in a.stage_models.split(","):
            stage_breakdown(ds, model_file.strip(), a.repeats)
        return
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
    for model_file in a.stage_models.split(","):
        stage_breakdown(ds, model_file.strip(), a.repeats)
    if a.pnp_alternatives:
        pnp_alternatives(ds, a.repeats)


def stage_breakdown(ds, model_file, repeats):
    """us per frame of each stage of one keypoints message's library work, on the node's path:
    the camera-frame keypoints as they arrive (decoded from PersonKeypoints bytes), the
    features (the nine keypoints read moved to the base frame, solvePnP on the camera-frame
    face), the step, the Posterior and the IntentPosterior message built and serialised."""
    import io
    import cv2
    import rospy
    from bi_msgs.msg import PersonKeypoints
    from bi_intent.features import FACE_MODEL_ARRAY, FACE_POINTS
    from bi_intent.model_io import load_model
    from bi_intent.ros.conversions import keypoints_from_msg, keypoints_to_msg, posterior_to_msg
    model = load_model(MODELS / model_file)
    objs, T = ds.scene.objects, ds.scene.base_T_camera.copy()
    T.flags.writeable = False       # as the node passes it (conversions.MatrixCache)
    frames_cam = [(float(t), p) for tr in ds.split("test") for t, p in zip(tr.t, tr.frames())]
    wire = []
    for k, (_, p) in enumerate(frames_cam):
        buf = io.BytesIO()
        keypoints_to_msg(p, rospy.Time(1, k), ds.scene.frame).serialize(buf)
        wire.append(buf.getvalue())
    decode_us = per_call_us(lambda b: keypoints_from_msg(PersonKeypoints().deserialize(b)), wire, repeats, True)
    filt = IntentFilter(model, objs, ds.scene.camera)
    ex = filt.extractor
    head = ex.head
    cam_faces = [[tuple(float(v) for v in p[n]) for n in FACE_POINTS] for _, p in frames_cam
                 if all(p.get(n) is not None and np.all(np.isfinite(p[n])) for n in FACE_POINTS)]
    R, t = T[:3, :3], T[:3, 3]
    faces = [([tuple(R @ np.array(q) + t) for q in face], face) for face in cam_faces]
    K = head.K
    imgs = [np.array([(K[0, 0] * x / z + K[0, 2], K[1, 1] * y / z + K[1, 2]) for x, y, z in face])
            for face in cam_faces]
    pnp_us = per_call_us(lambda im: cv2.solvePnP(FACE_MODEL_ARRAY, im, K, None,
                                                 flags=cv2.SOLVEPNP_SQPNP), imgs, repeats, True)
    head_us = per_call_us(lambda fc: head.direction(fc[0], T, fc[1]), faces, repeats, True)
    filt.reset()
    feat_us = per_call_us(lambda x: ex.extract(x[0], x[1], T, T), frames_cam, repeats, True)
    filt.reset()
    feats = [ex.extract(x[0], x[1], T, T) for x in frames_cam]
    filt.reset()
    step_us = per_call_us(filt.step, feats, repeats, True)
    # the posterior right after the step on the same frame, as update() does (a model may
    # reuse the step's scores for the evidence)
    post_us = np.subtract(per_call_us(lambda f: (filt.step(f), filt.posterior(f)), feats, repeats, True),
                          step_us)
    posts = [filt.posterior(f) for f in feats]
    stamp, cache, buf = rospy.Time(1, 0), {}, io.BytesIO()

    def message(post):
        buf.seek(0)
        buf.truncate()
        posterior_to_msg(post, stamp, "base_link", cache).serialize(buf)
    msg_us = per_call_us(message, posts, repeats, True)
    filt.reset()
    upd_us = per_call_us(lambda x: filt.update(x[0], x[1], T, T), frames_cam, repeats, True)
    filt.reset()
    whole_us = per_call_us(lambda x: message(filt.update(x[0], x[1], T, T)), frames_cam, repeats, True)
    share = len(faces) / len(frames_cam)
    rows = [("keypoints message decoded (bytes -> points), as rospy + the node do", decode_us),
            ("head pose (solvePnP on the camera-frame face), per face seen", head_us),
            ("  of which solvePnP (SQPNP) alone, the same faces", pnp_us),
            ("rest of the features (keypoints to base, palm, velocity, angles)",
             np.subtract(feat_us, np.multiply(head_us, share))),
            ("step (the filter update proper)", step_us),
            ("Posterior and per-modality evidence", post_us),
            ("IntentPosterior message built and serialised", msg_us)]
    print(f"\nwhere one frame's library time goes ({model.name}, {model_file}, {len(objs)} objects, "
          f"{len(frames_cam)} frames, {share:.0%} with a face; us per frame, median and minimum of "
          f"{repeats} runs; budget 100 us, issue 14)")
    line = lambda what, us: print(f"  {what:68s} {us[0]:8.1f} {us[1]:8.1f}")
    print(f"  {'':68s} {'median':>8s} {'min':>8s}")
    for what, us in rows:
        line(what, us)
    total = np.sum([feat_us, step_us, post_us, msg_us], axis=0)
    line("total: features + step + posterior + message out", total)
    line("total with the keypoints message in", total + np.asarray(decode_us))
    line("IntentFilter.update measured whole (no message)", upd_us)
    line("IntentFilter.update and the message out, measured whole", whole_us)


def pnp_alternatives(ds, repeats):
    """solvePnP variants against the one the features use (SQPnP from scratch every frame): us
    per call on the test split's faces, and the head direction's angle to SQPnP's. The warm
    starts begin each trajectory, and each run of frames after a lost face, from SQPnP."""
    import cv2
    from bi_intent.features import FACE_MODEL_ARRAY, FACE_POINTS, HeadPose
    K = HeadPose(ds.scene.camera).K
    runs, run = [], []
    for tr in ds.split("test"):
        for p in tr.frames():
            if all(p.get(n) is not None and np.all(np.isfinite(p[n])) for n in FACE_POINTS):
                pc = np.array([p[n] for n in FACE_POINTS], float)
                run.append(np.column_stack([K[0, 0] * pc[:, 0] / pc[:, 2] + K[0, 2],
                                            K[1, 1] * pc[:, 1] / pc[:, 2] + K[1, 2]]))
            elif run:
                runs.append(run)
                run = []
        if run:
            runs.append(run)
            run = []
    X = FACE_MODEL_ARRAY

    def sqpnp(im, _prev):
        return cv2.solvePnP(X, im, K, None, flags=cv2.SOLVEPNP_SQPNP)[1:]

    def sqpnp_lm(im, _prev):
        r, t = sqpnp(im, None)
        return cv2.solvePnPRefineLM(X, im, K, None, r, t)

    def epnp(im, _prev):
        return cv2.solvePnP(X, im, K, None, flags=cv2.SOLVEPNP_EPNP)[1:]

    def iterative(im, prev):
        return cv2.solvePnP(X, im, K, None, prev[0].copy(), prev[1].copy(), useExtrinsicGuess=True,
                            flags=cv2.SOLVEPNP_ITERATIVE)[1:]

    def refine(fn, iterations):
        crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_COUNT, iterations, 1e-10)
        return lambda im, prev: fn(X, im, K, None, prev[0].copy(), prev[1].copy(), criteria=crit)

    cases = [("SQPnP (the features' solver)", sqpnp), ("SQPnP then solvePnPRefineLM", sqpnp_lm),
             ("EPnP", epnp), ("ITERATIVE from the previous pose", iterative),
             ("RefineLM from the previous pose, 2 iterations", refine(cv2.solvePnPRefineLM, 2)),
             ("RefineLM from the previous pose, 5 iterations", refine(cv2.solvePnPRefineLM, 5)),
             ("RefineVVS from the previous pose, 1 iteration", refine(cv2.solvePnPRefineVVS, 1)),
             ("RefineVVS from the previous pose, 2 iterations", refine(cv2.solvePnPRefineVVS, 2))]
    ref = [[sqpnp(im, None) for im in run] for run in runs]
    z_ref = np.array([cv2.Rodrigues(r)[0][:, 2] for rr in ref for r, _ in rr])
    n = sum(len(run) for run in runs)
    print(f"\nsolvePnP variants on the {n} faces of the default test split ({len(runs)} runs of frames "
          f"with a face), median of {repeats} runs; angle of the head direction to SQPnP's, deg")
    print(f"  {'variant':48s} {'us':>7s} {'median':>8s} {'p99':>8s} {'max':>8s}")
    for name, fn in cases:
        def one_pass():
            out = []
            for run, rr in zip(runs, ref):
                prev = rr[0]
                for im in run:
                    prev = fn(im, prev)
                    out.append(prev)
            return out
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            poses = one_pass()
            times.append((time.perf_counter() - t0) / n * 1e6)
        z = np.array([cv2.Rodrigues(r)[0][:, 2] for r, _ in poses])
        ang = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", z, z_ref), -1.0, 1.0)))
        print(f"  {name:48s} {statistics.median(times):7.1f} {np.median(ang):8.3f} "
              f"{np.percentile(ang, 99):8.3f} {ang.max():8.3f}")


if __name__ == "__main__":
    main()
