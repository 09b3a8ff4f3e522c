"""`bi-intent bench-robustness`: the sensor-and-person benchmark of issue 12.

Each variant is a generated mrl-1 dataset that changes one thing about the sensor or the person
(frame rate, keypoint noise, reach speed, number and spacing of the objects, only the wrist
observed, a test person unlike the train person). On each, with the train split only:
  - `bayesian_intention` (the paper's network) with the fixed feature constants (`defaults`);
  - the same network with the front end fitted on the train split (`fitted`, frontend.py);
  - the same network with the front end chosen by looking at the test split (`oracle`: the
    fitted procedure's candidates and more, scored on the test split; a ceiling, never a
    result), and the noise floor of that ceiling: the candidate an oracle picks on a second,
    independent test split of the same size, scored on the first;
  - `continuous_intention` (ours), fitted on the train split, and on the person variant also
    without its adaptation.
Every figure is per-frame accuracy on the test split, in percent.
"""
import math
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .dataset import Dataset
from .features import DEFAULT_FEATURE_PARAMS
from .frontend import (MIN_SPEED_GRID, REST_MULTIPLES, FeatureCache, _parents, _with_min_speed,
                       filter_codes, rest_speed_noise, score_posteriors, window_candidates)
from .generator import GeneratorConfig, generate, person_names
from .metrics import early_fraction, score
from .models import DiscreteBN, MODALITIES

ALL = ",".join(MODALITIES)


@dataclass(frozen=True)
class Variant:
    name: str
    what: str                                   # one line for the table
    knobs: dict = field(default_factory=dict)   # GeneratorConfig overrides (train and test)
    test_knobs: dict = field(default_factory=dict)   # overrides of the test person only
    modalities: str = ALL
    per_object: int = 20


# (x, y) offsets from the row's centre (m): closest pair 0.130 m, farthest 0.498 m
IRREGULAR6_M = (0.00, -0.25, 0.06, -0.10, -0.05, 0.00, 0.08, 0.06, -0.04, 0.13, 0.05, 0.245)

VARIANTS = (
    Variant("baseline", "the default camera and person, 30 FPS"),
    Variant("fps15", "15 FPS", {"fps": 15.0}),
    Variant("fps20", "20 FPS", {"fps": 20.0}),
    Variant("fps60", "60 FPS", {"fps": 60.0}),
    Variant("fps120", "120 FPS", {"fps": 120.0}, per_object=12),
    Variant("noise_x0.5", "keypoint and depth noise x0.5", {"noise_scale": 0.5}),
    Variant("noise_x2", "noise x2", {"noise_scale": 2.0}),
    Variant("noise_x3", "noise x3", {"noise_scale": 3.0}),
    Variant("speed_x0.6", "reaches x0.6 as fast", {"speed_scale": 0.6}),
    Variant("speed_x1.5", "reaches x1.5 as fast", {"speed_scale": 1.5}),
    Variant("row6", "6 objects in a row, 10 cm apart", {"layout": "row", "n_objects": 6, "spacing_m": 0.10},
            per_object=10),
    Variant("row12", "12 objects in a row, 5 cm apart", {"layout": "row", "n_objects": 12, "spacing_m": 0.05},
            per_object=6),
    Variant("grid12", "12 objects on a grid, 10 cm pitch", {"layout": "grid", "n_objects": 12, "spacing_m": 0.10},
            per_object=6),
    Variant("grid49", "49 objects on a 7 x 7 grid, 5 cm pitch, wrist only",
            {"layout": "grid", "n_objects": 49, "spacing_m": 0.05, "observed": "wrist"}, modalities="velocity",
            per_object=3),
    Variant("wrist", "only the wrist observed", {"observed": "wrist"}, modalities="velocity"),
    Variant("person", "6 objects 10 cm apart; test person: grasp point 6 cm along the row and 3 cm higher, "
            "reaches x1.4 as fast", {"layout": "row", "n_objects": 6, "spacing_m": 0.10},
            test_knobs={"grasp_offset_m": (0.0, 0.06, 0.03), "speed_scale": 1.4}, per_object=10),
    # as the first real set of issue 12 is described: a depth camera at 20 Hz, the wrist only,
    # every frame labelled (the still ones before the reach too), trained on one person and
    # tested on another
    Variant("depth20_person", "20 FPS, only the wrist, labelled from the first frame; 6 objects 10 cm "
            "apart; test person as above",
            {"fps": 20.0, "observed": "wrist", "label_from": "start", "layout": "row", "n_objects": 6,
             "spacing_m": 0.10},
            test_knobs={"grasp_offset_m": (0.0, 0.06, 0.03), "speed_scale": 1.4}, modalities="velocity",
            per_object=10),
    # the first real set as issue 12 describes it, with a person difference of our own choosing
    # (a guess, not a fit): 6 objects 13-50 cm apart (closest and farthest pair; no straight row
    # of 6 has both), irregular in two staggered rows; a short still lead (about a tenth of each
    # take before the wrist moves); the test person's grasp points 2.5 cm off (1.5 cm higher, 2 cm
    # along y) and reaches x1.2 as fast
    Variant("depth20_irregular", "20 FPS, only the wrist, labelled from the first frame; 6 objects "
            "13-50 cm apart, irregular; short still lead; test person: grasp point 2.5 cm off, x1.2 as fast",
            {"fps": 20.0, "observed": "wrist", "label_from": "start", "layout": "points", "n_objects": 6,
             "points_m": IRREGULAR6_M, "idle_s": (0.05, 0.1), "head_lead_s": 0.1, "head_lead_sd_s": 0.03,
             "hold_s": (0.3, 0.6)},
            test_knobs={"grasp_offset_m": (0.0, 0.02, 0.015), "speed_scale": 1.2}, modalities="velocity",
            per_object=10),
)


TEST_SCALE = 4    # the test split holds this many times the trajectories of the usual 1/3 split


def variant_dataset(v, seed=0, per_object=None, test_scale=TEST_SCALE):
    """The variant's dataset (in memory): scene, trajectories, splits (and people). The train
    split has the usual 2/3 of `per_object` trajectories per object; the test split is
    `test_scale` times the usual 1/3, so that a test figure, and the oracle's choice above all (the
    best of some 40 candidates scored on the test split), is not decided by a few trajectories."""
    from .generator import _split_ids
    p0 = per_object or v.per_object
    knobs = dict(v.knobs, per_object=p0 * test_scale)
    cfg = replace(GeneratorConfig(), **knobs)
    test_cfg = replace(cfg, **v.test_knobs) if v.test_knobs else None
    scene, trajs, splits = generate(seed, cfg, test_cfg=test_cfg)
    if test_scale != 1:
        names = sorted({t.id.rsplit("_", 1)[0] for t in trajs})
        quota = _split_ids({n: [f"{n}_{k:02d}" for k in range(p0)] for n in names})["train"]
        count = {n: sum(1 for i in quota if i.rsplit("_", 1)[0] == n) for n in names}
        train = [i for n in names for i in sorted(i for i in splits["train"] if i.rsplit("_", 1)[0] == n)[:count[n]]]
        splits = {"train": sorted(train), "test": splits["test"]}
        keep = set(splits["train"]) | set(splits["test"])
        trajs = [t for t in trajs if t.id in keep]
    people = person_names(splits) if test_cfg is not None else {}
    return Dataset(Path(f"<{v.name}>"), scene, {t.id: t for t in trajs}, splits, people=people)


def reach_order(ids):
    """Test trajectories in the order a person would do them: the k-th reach to every object,
    then the (k+1)-th (ids are OBJECT_KK)."""
    return sorted(ids, key=lambda i: (i.rsplit("_", 1)[-1], i))


def _bn_accuracy(ds, train_cache, test_caches, params, modalities):
    """Train the network on the train split with `params` (once), its recursion on each test
    split: (accuracy %, early fraction median), or a list of them when `test_caches` is a list."""
    index = {o.name: i for i, o in enumerate(ds.scene.objects)}
    p0 = dict(params, min_speed=0.0)

    def coded(cache):
        return [_with_min_speed(_parents(cache.frames(i, p0), ds.trajectories[i].target, index),
                                params["min_speed"]) for i in cache.ids]
    names = [o.name for o in ds.scene.objects]
    bound = DiscreteBN.fit_codes("bayesian_intention", modalities, names, coded(train_cache)).bind(ds.scene.objects)
    out = []
    for cache in (test_caches if isinstance(test_caches, list) else [test_caches]):
        te = coded(cache)
        acc, _, early = score_posteriors(filter_codes(bound, te), [y for _, y in te])
        out.append((acc, early))
    return out if isinstance(test_caches, list) else out[0]


def oracle_candidates(ds, train_cache, modalities, params):
    """The front end's candidates the oracle chooses from: every window of
    frontend.fit_front_end, each with the absolute min_speed grid, the defaults and 1-4 times
    its at-rest noise (a broader set than the fitted procedure's, never narrower)."""
    fps = 1.0 / np.median(np.concatenate([np.diff(ds.trajectories[i].t) for i in train_cache.ids]))
    windows = window_candidates(fps, default=DEFAULT_FEATURE_PARAMS["velocity_window_s"])
    if "velocity" not in modalities:
        windows = [DEFAULT_FEATURE_PARAMS["velocity_window_s"]]
    out = []
    for w in windows:
        q = rest_speed_noise(train_cache, train_cache.ids, w)
        speeds = set(MIN_SPEED_GRID) | {DEFAULT_FEATURE_PARAMS["min_speed"]}
        if q is not None:
            speeds |= {round(m * q, 4) for m in REST_MULTIPLES}
        out += [dict(params, velocity_window_s=w, min_speed=ms) for ms in sorted(speeds)]
    return out


def oracle(ds, train_cache, test_cache, modalities, params, other_cache=None):
    """The candidates (oracle_candidates) each scored on the TEST split: (accuracy, early,
    params) of the best, a ceiling (it looks at the answers), and the noise floor of that
    ceiling, or None without `other_cache` (an independent test split of the same variant and
    size): the test accuracy of the candidate that is best on that one, what an oracle scores
    on test data it did not see."""
    best = other = None
    caches = [test_cache] + ([other_cache] if other_cache is not None else [])
    for cand in oracle_candidates(ds, train_cache, modalities, params):
        scored = _bn_accuracy(ds, train_cache, caches, cand, modalities)
        (acc, early) = scored[0]
        if best is None or acc > best[0]:
            best = (acc, early, cand)
        if other_cache is not None and (other is None or scored[1][0] > other[0]):
            other = (scored[1][0], acc)
    return best + (other[1] if other is not None else None,)


def split_test(ds):
    """ds with its test split halved (alternate ids): (ds with the second half as its test
    split, the first half's ids)."""
    ids = sorted(ds.splits["test"])
    splits = dict(ds.splits, test=ids[1::2])
    return replace(ds, splits=splits), ids[0::2]


def run_model(ds, model, test_cache, adapt=True, halves=False):
    """A trained model through IntentFilter.step on the test split's frames (its own feature
    parameters), the trajectories in reach order through one filter: (accuracy %, early
    median), and with `halves` also the accuracy on the first and the second half of the reaches."""
    from .filter import IntentFilter
    filt = IntentFilter(model, ds.scene.objects, ds.scene.camera, adapt=adapt)
    labels = [o.name for o in ds.scene.objects]
    y_true, y_pred, early, per = [], [], [], []
    for i in reach_order(test_cache.ids):
        filt.reset()
        preds = []
        for f in test_cache.frames(i, model.feature_params):
            p = filt.step(f)
            preds.append(labels[int(np.argmax(p))])
        tr = ds.trajectories[i]
        y_true += tr.target
        y_pred += preds
        per.append((tr.target, preds))
        early.append(early_fraction(tr.target, preds))
    out = (score(y_true, y_pred, labels)["accuracy"], float(np.median(early)))
    if not halves:
        return out
    h = len(per) // 2
    part = [score(sum((t for t, _ in per[a:b]), []), sum((p for _, p in per[a:b]), []), labels)["accuracy"]
            for a, b in ((0, h), (h, len(per)))]
    return out + tuple(part)


def adaptation_study(v, seed, per_object, ours, ds, test_cache, say):
    """On a variant with a test person: ours with and without adaptation on the first and the
    second half of that person's reaches, and the within-person figure (trained on the test
    person's own train split)."""
    from .pipeline import train
    out = {}
    acc, early, a1, a2 = run_model(ds, ours, test_cache, adapt=True, halves=True)
    out.update(adapt_first_half=a1, adapt_second_half=a2)
    acc, early, n1, n2 = run_model(ds, ours, test_cache, adapt=False, halves=True)
    out.update(no_adapt_first_half=n1, no_adapt_second_half=n2)
    same = Variant(v.name + "_within", v.what, dict(v.knobs, **v.test_knobs), {}, v.modalities, v.per_object)
    ds2 = variant_dataset(same, seed, per_object)
    within = train(ds2, "continuous_intention", tuple(v.modalities.split(",")))
    out["within_person"] = run_model(ds2, within, FeatureCache(ds2.scene, ds2.split("test")), adapt=False)[0]
    say(f"{v.name}: adaptation first/second half {a1:.1f}/{a2:.1f}, without {n1:.1f}/{n2:.1f}, "
        f"within-person {out['within_person']:.1f}")
    return out


def bench_variant(v, seed=0, per_object=None, say=None):
    from .pipeline import train
    say = say or (lambda m: None)
    t0 = time.monotonic()
    # twice the test data, in two halves: the figures on one, the other to choose an oracle on
    # (the noise floor of the fitted-oracle gap)
    ds, other_ids = split_test(variant_dataset(v, seed, per_object, test_scale=2 * TEST_SCALE))
    mods = tuple(v.modalities.split(","))
    trains, tests = ds.split("train"), ds.split("test")
    cache = FeatureCache(ds.scene, trains)
    test_cache = FeatureCache(ds.scene, tests)
    other_cache = FeatureCache(ds.scene, [ds.trajectories[i] for i in other_ids])
    row = {"variant": v.name, "what": v.what, "objects": len(ds.scene.objects), "modalities": list(mods),
           "train_trajectories": len(trains), "test_trajectories": len(tests), "fps": ds.scene.fps}
    defaults = dict(DEFAULT_FEATURE_PARAMS)
    row["bn_defaults"], row["bn_defaults_early"] = _bn_accuracy(ds, cache, test_cache, defaults, mods)
    bn = train(ds, "bayesian_intention", mods, cache=cache)
    row["bn_fitted"], row["bn_fitted_early"] = _bn_accuracy(ds, cache, test_cache, bn.feature_params, mods)
    row["fitted_params"] = _params(bn.feature_params)
    row["fitted_front_end"] = bn.front_end
    acc, early, cand, floor = oracle(ds, cache, test_cache, mods, bn.feature_params, other_cache)
    row["bn_oracle"], row["bn_oracle_early"], row["oracle_params"] = acc, early, _params(cand)
    row["bn_oracle_other_half"] = floor
    ours = train(ds, "continuous_intention", mods, cache=cache)
    row["ours"], row["ours_early"] = run_model(ds, ours, test_cache, adapt=True)
    row["ours_params"] = _params(ours.feature_params)
    row["ours_fit"] = {k: ours.front_end[k] for k in ("lam", "eps", "eps_rest", "speed_ref", "grasp", "cv_accuracy")}
    if v.test_knobs:
        row["ours_no_adapt"], row["ours_no_adapt_early"] = run_model(ds, ours, test_cache, adapt=False)
        row["adaptation"] = adaptation_study(v, seed, per_object, ours, ds, test_cache, say)
    row["seconds"] = round(time.monotonic() - t0, 1)
    say(f"{v.name}: BN defaults {row['bn_defaults']:.1f}, fitted {row['bn_fitted']:.1f}, oracle "
        f"{row['bn_oracle']:.1f}; ours {row['ours']:.1f} ({row['seconds']} s)")
    return row


def _params(p):
    return {"velocity_window_s": round(p["velocity_window_s"], 4), "min_speed": round(p["min_speed"], 4),
            "gamma_h_deg": round(math.degrees(p["gamma_h"]), 1), "gamma_v_deg": round(math.degrees(p["gamma_v"]), 1)}


def table(rows):
    out = ["| variant | objects | BN defaults % | BN fitted % | BN oracle % (ceiling) | fitted - oracle | "
           "other half's oracle - oracle | ours % | fitted window s / min_speed m/s | oracle window s / min_speed m/s |",
           "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        ours = f"{r['ours']:.1f}"
        if "ours_no_adapt" in r:
            ours += f" ({r['ours_no_adapt']:.1f} without adaptation)"
        fp, op = r["fitted_params"], r["oracle_params"]
        out.append(f"| {r['what']} | {r['objects']} | {r['bn_defaults']:.1f} | {r['bn_fitted']:.1f} | "
                   f"{r['bn_oracle']:.1f} | {r['bn_fitted'] - r['bn_oracle']:+.1f} | "
                   f"{r['bn_oracle_other_half'] - r['bn_oracle']:+.1f} | {ours} | "
                   f"{fp['velocity_window_s']:.3f} / {fp['min_speed']:.3f} | "
                   f"{op['velocity_window_s']:.3f} / {op['min_speed']:.3f} |")
    return "\n".join(out)


def _args(p):
    p.add_argument("--json", required=True, help="results file to write")
    p.add_argument("--variants", default=None, help=f"comma list (default all: {', '.join(v.name for v in VARIANTS)})")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--per-object", type=int, default=None, help="trajectories per object (default: per variant)")
    p.add_argument("--quick", action="store_true", help="baseline and wrist only, 6 trajectories per object")
    p.add_argument("--force", action="store_true", help="overwrite an existing results file")


def _run(a):
    from .cli import Progress, _refuse_existing
    _refuse_existing(a.json, a.force, "results file")
    by_name = {v.name: v for v in VARIANTS}
    names = [s.strip() for s in a.variants.split(",")] if a.variants else list(by_name)
    if a.quick:
        names, a.per_object = ["baseline", "wrist"], a.per_object or 6
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise SystemExit(f"bi-intent bench-robustness: unknown variant(s) {', '.join(unknown)}; "
                         f"known: {', '.join(by_name)}")
    say = Progress()
    rows = [bench_variant(by_name[n], a.seed, a.per_object, say) for n in names]
    from bi_cli import write_json
    write_json(a.json, {"seed": a.seed, "variants": rows})
    print(table(rows))
    close = sum(r["bn_fitted"] - r["bn_oracle"] >= -1.0 for r in rows)
    floor = sum(r["bn_oracle_other_half"] - r["bn_oracle"] >= -1.0 for r in rows)
    print(f"fitted within 1 point of the oracle on {close} of {len(rows)} variants; the oracle chosen on "
          f"the other test half (the same size, unseen by this one) on {floor} of {len(rows)}")
    for r in rows:
        if "adaptation" in r:
            ad = r["adaptation"]
            print(f"{r['variant']}: ours on the test person's first / second half of reaches: with adaptation "
                  f"{ad['adapt_first_half']:.1f} / {ad['adapt_second_half']:.1f} %, without "
                  f"{ad['no_adapt_first_half']:.1f} / {ad['no_adapt_second_half']:.1f} %; trained on that "
                  f"person (within-person) {ad['within_person']:.1f} %")
    print(f"wrote {a.json}")
    return 0


def register_command():
    from .cli import register
    register("bench-robustness", "the sensor-and-person benchmark (generated variants)", _args, _run)


if __name__ == "__main__":
    sys.exit("run as: bi-intent bench-robustness --json OUT")
