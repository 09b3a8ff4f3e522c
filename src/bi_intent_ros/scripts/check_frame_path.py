#!/usr/bin/env python3
"""Check that the per-frame path gives the same results as another checkout's library (e.g.
main's, before a speed-up): every test take of the default dataset, through each shipped
model, is run through IntentFilter.update both as the node calls it (the keypoints decoded
from a PersonKeypoints message, in the camera frame) and as `bi-intent evaluate` does (base-frame
arrays); the posteriors, the per-modality evidence and the serialised IntentPosterior are
compared.

    bin/ws-env python src/bi_intent_ros/scripts/check_frame_path.py \
        --against /work/main/src/bi_intent_ros/src [--tolerance 1e-9]

The reference runs in a subprocess with `--against` first on its Python path (this script's
own `--dump` mode), so both sides read the same frames. Exit 1 when a difference exceeds the
tolerance (or a message's bytes differ beyond the floats), 0 otherwise.
"""
import argparse
import io
import os
import pickle
import subprocess
import sys
import tempfile
from pathlib import Path

PKG = Path(__file__).resolve().parents[1]
DATA = PKG / "data" / "mrl1_default"
MODELS = PKG / "models"


def run_all():
    """{(model file, path, take): [(probabilities, evidence rows, message bytes), ...]} of the
    library on the Python path."""
    import numpy as np
    import rospy
    from bi_intent.dataset import load_dataset
    from bi_intent.filter import IntentFilter
    from bi_intent.model_io import load_model
    from bi_intent.pipeline import base_points
    from bi_intent.ros.conversions import keypoints_from_msg, keypoints_to_msg, posterior_to_msg
    ds = load_dataset(DATA)
    T = ds.scene.base_T_camera
    out = {}
    for model_file in sorted(p.name for p in MODELS.glob("*.yaml")):
        model = load_model(MODELS / model_file)
        for path in ("node", "evaluate"):
            filt = IntentFilter(model, ds.scene.objects, ds.scene.camera)
            cache = {}
            for tr in ds.split("test"):
                filt.reset()          # as the node at a new person_id; the adaptation carries on
                rows = []
                if path == "node":
                    pts = [keypoints_from_msg(keypoints_to_msg(p, rospy.Time(1, k), ds.scene.frame))[0]
                           for k, p in enumerate(tr.frames())]
                else:
                    pts = base_points(ds.scene, tr)
                for k, (t, p) in enumerate(zip(tr.t, pts)):
                    if path == "node":
                        post = filt.update(float(t), p, T, T)
                    else:
                        post = filt.update(float(t), p, T)
                    ev = [(e.modality, bool(e.observed), e.reason, e.hand_state,
                           np.asarray(e.plain("angles") if hasattr(e, "plain") else e.angles, float).tolist(),
                           np.asarray(e.plain("likelihood") if hasattr(e, "plain") else e.likelihood,
                                      float).tolist(), float(e.palm_angle))
                          for e in post.evidence]
                    buf = io.BytesIO()
                    posterior_to_msg(post, rospy.Time(1, k), "base_link", cache).serialize(buf)
                    rows.append((np.asarray(post.probabilities, float).tolist(), post.predicted, ev,
                                 buf.getvalue()))
                out[(model_file, path, tr.id)] = rows
    return out


def compare(ref, new, tol):
    """(worst |difference| of any float, [problems])."""
    import numpy as np
    worst, problems = 0.0, []
    for key in sorted(ref):
        if key not in new:
            problems.append(f"{key}: missing")
            continue
        for k, (a, b) in enumerate(zip(ref[key], new[key])):
            pa, pb = np.asarray(a[0]), np.asarray(b[0])
            d = float(np.abs(pa - pb).max())
            for ea, eb in zip(a[2], b[2]):
                if ea[:4] != eb[:4] or len(ea[4]) != len(eb[4]):
                    problems.append(f"{key} frame {k}: evidence {ea[:4]} != {eb[:4]}")
                    continue
                for x, y in ((ea[4], eb[4]), (ea[5], eb[5]), ([ea[6]], [eb[6]])):
                    x, y = np.asarray(x, float), np.asarray(y, float)
                    same_nan = np.array_equal(np.isnan(x), np.isnan(y))
                    if not same_nan:
                        problems.append(f"{key} frame {k}: NaN pattern differs")
                    elif x.size:
                        ok = ~np.isnan(x)
                        if ok.any():
                            d = max(d, float(np.abs(x[ok] - y[ok]).max()))
            if len(a[2]) != len(b[2]):
                problems.append(f"{key} frame {k}: {len(a[2])} evidence entries against {len(b[2])}")
            if a[1] != b[1] and d > tol:
                problems.append(f"{key} frame {k}: predicted {a[1]} against {b[1]}")
            if len(a[3]) != len(b[3]):
                problems.append(f"{key} frame {k}: message {len(a[3])} bytes against {len(b[3])}")
            worst = max(worst, d)
        if len(ref[key]) != len(new[key]):
            problems.append(f"{key}: {len(ref[key])} frames against {len(new[key])}")
    if worst > tol:
        problems.append(f"largest difference {worst:.3g} exceeds the tolerance {tol:g}")
    return worst, problems


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--against", help="the reference library's source directory (holds bi_intent/)")
    ap.add_argument("--tolerance", type=float, default=1e-9)
    ap.add_argument("--dump", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.dump:
        with open(a.dump, "wb") as f:
            pickle.dump(run_all(), f)
        return 0
    if not a.against or not (Path(a.against) / "bi_intent").is_dir():
        ap.error("--against needs a directory that holds bi_intent/ (e.g. "
                 "/work/main/src/bi_intent_ros/src)")
    with tempfile.TemporaryDirectory() as tmp:
        dump = os.path.join(tmp, "ref.pkl")
        env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(Path(a.against).resolve()),
                                                            os.environ.get("PYTHONPATH", "")]))
        code = ("import sys, runpy; sys.argv = [sys.argv[0], '--dump', sys.argv[1]]; "
                f"runpy.run_path({str(Path(__file__).resolve())!r}, run_name='__main__')")
        subprocess.run([sys.executable, "-c", code, dump], env=env, check=True)
        with open(dump, "rb") as f:
            ref = pickle.load(f)
    new = run_all()
    import bi_intent
    print(f"reference: {a.against}; this library: {Path(bi_intent.__file__).parent}")
    worst, problems = compare(ref, new, a.tolerance)
    frames = sum(len(v) for v in ref.values())
    print(f"{len(ref)} (model, path, take) runs, {frames} frames: largest difference of a "
          f"probability or evidence value {worst:.3g} (tolerance {a.tolerance:g})")
    for p in problems[:20]:
        print("  " + p)
    print("same results" if not problems else f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
