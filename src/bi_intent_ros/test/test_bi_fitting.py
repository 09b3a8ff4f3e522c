"""The fitted front end and continuous_intention (issue 12): what is fitted comes from the train
split and goes into the model file, the fallbacks say why, bad input is a clear error, and our
model beats the paper's network fitted the same way."""
import math
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from bi_intent.continuous import (ADAPT_MAX_OFFSET_M, BoundContinuous, ContinuousModel, design,
                                  block_scores, FrameArrays, N_FEATURES, hat)
from bi_intent.dataset import Dataset, DatasetError, load_dataset, write_dataset
from bi_intent.features import DEFAULT_FEATURE_PARAMS, Frame
from bi_intent.filter import IntentFilter
from bi_intent.frontend import FeatureCache, FrontEndWarning, fit_front_end, grouped_folds, window_candidates
from bi_intent.generator import GeneratorConfig, generate
from bi_intent.model_io import ModelFileError, load_model, model_to_text, save_model
from bi_intent.pipeline import evaluate, train


def _ds(seed=3, per_object=4, **knobs):
    scene, trajs, splits = generate(seed, replace(GeneratorConfig(), per_object=per_object, **knobs))[:3]
    return Dataset(Path("."), scene, {t.id: t for t in trajs}, splits)


@pytest.fixture(scope="module")
def small():
    return _ds()


@pytest.fixture(scope="module")
def ours(small):
    return train(small, "continuous_intention")


def _rests(truth, n, rng, sd=0.002):
    rests = []
    for _ in range(n):
        o = np.array([rng.uniform(0.4, 0.7), rng.uniform(-0.3, 0.3), 0.05])
        af = int(rng.integers(3))
        g = truth.goals(o[None], np.array([af]))[0]
        rests.append((g + rng.normal(0, sd, 3), o, af))
    return rests


def test_grasp_model_recovers_a_constant_offset():
    from bi_intent.continuous import GraspModel
    truth = GraspModel((0.05, -0.02), (0.0, 0.0, 0.0), (0.08, 0.02, 0.05))
    rests = _rests(truth, 40, np.random.default_rng(4))
    fit = GraspModel.fit(rests)
    assert fit.p is None
    np.testing.assert_allclose(fit.c, truth.c, atol=0.003)
    np.testing.assert_allclose(fit.b, truth.b, atol=0.003)
    few = GraspModel.fit(rests[:5])                      # too few reaches: one height for all
    assert np.all(few.b == few.b[0])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_grasp_model_finds_the_person_the_reaches_come_from(seed):
    """The wrist stops a hand's length short of each object toward the person: the fitted person
    point and steps put every held-out goal within a few mm, where a constant offset misses by cm."""
    from bi_intent.continuous import GraspModel
    rng = np.random.default_rng(seed)
    person = np.array([rng.uniform(0.9, 1.2), rng.uniform(-0.3, 0.3)])
    truth = GraspModel((0.01, 0.0), (0.06, 0.09, 0.075), (0.1, 0.02, 0.05), person)
    fit = GraspModel.fit(_rests(truth, 60, rng), radial=True)
    assert fit.p is not None
    test = _rests(truth, 30, rng, sd=0.0)
    pos = np.array([o for _, o, _ in test])
    afs = np.array([af for _, _, af in test])
    want = np.array([g for g, _, _ in test])
    err = np.linalg.norm(fit.goals(pos, afs) - want, axis=1)
    assert GraspModel.fit(_rests(truth, 8, rng), radial=True).p is None      # too few reaches
    const_err = np.linalg.norm(GraspModel(np.median(want[:, :2] - pos[:, :2], axis=0), b=fit.b).goals(pos, afs)
                               - want, axis=1)
    assert np.median(err) < 0.005 < np.median(const_err)
    back = GraspModel.from_dict(fit.to_dict())
    np.testing.assert_allclose(back.goals(pos, afs), fit.goals(pos, afs))


def test_grasp_step_without_person_point_is_refused():
    from bi_intent.continuous import GraspModel
    with pytest.raises(ValueError, match="grasp.p"):
        GraspModel.from_dict({"c": [0, 0], "a": [0.05, 0, 0], "b": [0, 0, 0]})


def test_window_candidates_are_whole_frames_at_the_data_rate():
    for fps in (15.0, 20.0, 30.0, 120.0):
        ws = window_candidates(fps)
        assert ws == sorted(set(ws)) and ws[0] >= 1 / fps - 1e-12
        assert all(abs(w * fps - round(w * fps)) < 1e-9 for w in ws)
    # a rate read from timestamps is not exactly 30: the default window is not added twice
    ws = window_candidates(1 / np.median(np.diff(np.arange(50) / 30.0)), default=4 / 30)
    assert sum(abs(w - 4 / 30) < 1e-6 for w in ws) == 1
    assert len(window_candidates(30.0, default=0.5)) == len(window_candidates(30.0)) + 1


def test_fitted_front_end_is_stored_in_the_model_and_used_by_the_filter(small, tmp_path):
    model = train(small, "bayesian_intention", ("velocity",))
    fe = model.front_end
    assert fe["fitted"] and fe["folds"] == 5 and fe["grouping"] == "trajectory"
    assert fe["cv_accuracy"] >= fe["default_cv_accuracy"]          # the defaults are a candidate
    assert any(abs(model.feature_params["velocity_window_s"] - w) < 1e-12 for w in window_candidates(30.0)) \
        or model.feature_params["velocity_window_s"] == DEFAULT_FEATURE_PARAMS["velocity_window_s"]
    save_model(model, tmp_path / "m.yaml")
    back = load_model(tmp_path / "m.yaml")
    assert back.feature_params == model.feature_params and back.front_end == fe
    filt = IntentFilter(back, small.scene.objects, small.scene.camera)
    assert filt.extractor.window == model.feature_params["velocity_window_s"]
    assert filt.extractor.min_speed == model.feature_params["min_speed"]
    # a node override of a fitted value is refused, naming it
    with pytest.raises(ValueError, match="min_speed"):
        IntentFilter(back, small.scene.objects, small.scene.camera, min_speed=0.9)


def test_fixed_features_keep_the_constants(small):
    model = train(small, "bayesian_intention", ("velocity",), fixed_features=True)
    assert model.feature_params == DEFAULT_FEATURE_PARAMS and model.front_end is None


def test_a_one_trajectory_split_falls_back_with_a_warning(small):
    one = Dataset(small.root, small.scene, small.trajectories, {"train": small.splits["train"][:1],
                                                               "test": small.splits["test"]})
    with pytest.warns(FrontEndWarning, match="1 trajectory"):
        fit = fit_front_end(one, ("velocity",))
    assert not fit.fitted and fit.params == DEFAULT_FEATURE_PARAMS
    with pytest.raises(ValueError, match="at least 2"):
        train(one, "continuous_intention", ("velocity",))


def _cut(small, lo, hi):
    """small with each trajectory cut to the frames [lo(tr), hi(tr))."""
    trajs = {i: replace(tr, t=tr.t[lo(tr):hi(tr)], target=tr.target[lo(tr):hi(tr)],
                        points={n: p[lo(tr):hi(tr)] for n, p in tr.points.items()})
             for i, tr in small.trajectories.items()}
    return Dataset(small.root, small.scene, trajs, small.splits)


def test_no_frames_at_rest_is_said(small):
    def first(tr):
        return next(k for k, y in enumerate(tr.target) if y)
    # labelled from the first frame, but still before the reach and at the object: no warning
    fit = fit_front_end(_cut(small, first, len), ("velocity",))
    assert fit.fitted and not any("no frames at rest" in w for w in fit.warnings)
    # only mid-reach frames (the hand moves from the first frame to the last): said
    fit = fit_front_end(_cut(small, lambda tr: len(tr) // 2, lambda tr: len(tr) * 7 // 10), ("velocity",))
    assert fit.fitted and any("no frames at rest" in w for w in fit.warnings)


def test_grouped_folds_keep_a_person_in_one_fold():
    ids = [f"t{k}" for k in range(12)]
    people = {i: ("ann", "bob", "cy")[k % 3] for k, i in enumerate(ids)}
    folds, k, by = grouped_folds(ids, people)
    assert by == "person" and k == 3
    for p in ("ann", "bob", "cy"):
        assert len({folds[i] for i in ids if people[i] == p}) == 1
    folds, k, by = grouped_folds(ids, {})
    assert by == "trajectory" and k == 5


def test_fps_that_disagrees_with_the_timestamps_is_refused(small, tmp_path):
    scene = replace(small.scene, fps=60.0)
    write_dataset(tmp_path / "d", scene, small.trajectories, small.splits)
    with pytest.raises(DatasetError, match=r"scene.yaml: field 'fps' is 60.*30\.0"):
        load_dataset(tmp_path / "d")


def test_hat_basis_is_a_partition_of_unity_and_interpolates():
    rng = np.random.default_rng(0)
    knots = np.array([0.0, 0.1, 0.3, 1.0])
    x = rng.uniform(-0.5, 1.5, 200)
    H = hat(x, knots)
    np.testing.assert_allclose(H.sum(axis=1), 1.0)
    w = rng.normal(size=4)
    np.testing.assert_allclose(H @ w, np.interp(x, knots, w))


def test_design_and_fast_scores_agree(small, ours):
    cache = FeatureCache(small.scene, small.split("test"))
    frames = cache.frames(small.splits["test"][0], ours.feature_params)
    bound = ours.bind(small.scene.objects)
    arr = FrameArrays(frames)
    goals = ours.grasp.goals(bound.positions, bound.aff_idx)
    X = design(arr, goals, bound.aff_idx, ours.speed_ref, ours.modalities)
    assert X.shape == (len(frames), 3, N_FEATURES)
    S = block_scores(arr, goals, bound.aff_idx, ours.speed_ref, ours.modalities, ours.weights)
    np.testing.assert_allclose(X @ ours.weights, S, atol=1e-9)


def test_ours_runs_on_any_objects_and_survives_odd_frames(small, ours):
    from bi_intent.dataset import SceneObject
    objs = [SceneObject(f"o{k}", np.array([0.6, -0.6 + 0.03 * k, 0.05]), "both") for k in range(40)]
    filt = IntentFilter(ours, objs, small.scene.camera)
    for f in (Frame(0.0), Frame(0.1)):                            # nothing observed
        p = filt.step(f)
        assert np.isclose(np.sum(p), 1.0) and np.all(np.isfinite(p))
    post = filt.update(0.2, {"wrist": np.array([np.nan, 0, 0])}, None)
    assert np.isclose(post.probabilities.sum(), 1.0)


def test_model_file_roundtrip_and_content_validation(ours, tmp_path, small):
    path = save_model(ours, tmp_path / "c.yaml")
    back = load_model(path)
    assert model_to_text(back) == model_to_text(ours)
    frames = FeatureCache(small.scene, small.split("test")).frames(small.splits["test"][0], ours.feature_params)
    a, b = IntentFilter(ours, small.scene.objects), IntentFilter(back, small.scene.objects)
    for f in frames:
        np.testing.assert_allclose(a.step(f), b.step(f))
    d = ours.to_dict()
    d["weights"][3] = float("nan")
    with pytest.raises(ValueError, match="non-finite weights"):
        ContinuousModel.from_dict(d)


def test_adaptation_is_bounded_and_can_be_turned_off(ours, small):
    bound = BoundContinuous(ours, small.scene.objects, adapt=True)
    far = np.asarray(small.scene.objects[0].position) + [0.0, 0.0, 0.15]   # near enough to adapt
    post = np.array([1.0, 0.0, 0.0])
    for k in range(200):                          # reaches that end 30+ cm from object 0, again and again
        f = Frame(k * 0.05)
        f.wrist, f.velocity, f.speed, f.moved = tuple(far), (0.0, 0.0, 0.0), 0.0, 0.5
        if k % 20 < 5:                            # the reach (fast), then rest
            f.velocity, f.speed = (1.0, 0.0, 0.0), 1.0
        bound._observe(f, post)
    assert bound.adaptations >= 5
    assert bound.max_shift <= ADAPT_MAX_OFFSET_M
    assert np.linalg.norm(bound.offset) <= bound.max_shift + 1e-12
    assert np.linalg.norm(bound.offset) > 0.5 * bound.max_shift          # it did move, up to the bound
    off = BoundContinuous(ours, small.scene.objects, adapt=False)
    off.step([1 / 3] * 3, f)
    assert np.allclose(off.offset, 0.0) and off.adaptations == 0


def test_ours_beats_the_paper_network_fitted_the_same_way():
    for switches in (False, True):
        scene, trajs, splits = generate(21, replace(GeneratorConfig(), per_object=6), switches=switches)[:3]
        ds = Dataset(Path("."), scene, {t.id: t for t in trajs}, splits)
        res, _ = evaluate(ds, methods=["bayesian_intention", "continuous_intention"])
        m = res["methods"]
        assert m["continuous_intention"]["accuracy"] > m["bayesian_intention"]["accuracy"] + 5
        assert m["continuous_intention"]["f1"] > m["bayesian_intention"]["f1"]
        assert m["bayesian_intention"]["front_end"]["fitted"]


def test_the_plain_float_step_is_the_batched_one(small, ours):
    """scores_one (the node's hot path) against block_scores on every test frame, with the
    person adaptation moved off zero and on a frame with nothing observed."""
    cache = FeatureCache(small.scene, small.split("test"))
    bound = ours.bind(small.scene.objects)
    bound.offset = np.array([0.02, -0.01, 0.03])
    bound.speed_scale = 1.2
    for tid in small.splits["test"]:
        frames = cache.frames(tid, ours.feature_params) + [Frame(99.0)]
        batched = bound.scores(frames)
        for f, row in zip(frames, batched):
            np.testing.assert_allclose(bound.scores_one(f), row, atol=1e-9)


@pytest.mark.parametrize("kind, field, value, expect", [
    ("bayesian_intention", "counts", float("nan"), "counts"),
    ("bayesian_intention", "counts", -1.0, "counts"),
    ("bayesian_intention", "alpha", 0.0, "alpha"),
    ("switching_intention", "head_lr", float("nan"), "head_lr"),
    ("continuous_intention", "lam", float("nan"), "lam"),
])
def test_a_model_file_with_bad_numbers_is_refused_naming_the_field(small, tmp_path, kind, field, value, expect):
    """A model file whose checksum is right but whose numbers are not usable (NaN, negative,
    zero smoothing) is refused at load, before any posterior is computed."""
    import json, yaml
    from bi_intent.model_io import _checksum
    model = train(small, kind, ("velocity",), fixed_features=True)
    body = model.to_dict()
    if isinstance(body[field], list):
        body[field][0] = value
    else:
        body[field] = value
    doc = {"format": "bi-intent-model", "version": 1, "checksum": _checksum(body), "model": body}
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    with pytest.raises(ModelFileError, match=expect) as e:
        load_model(path)
    assert str(path) in str(e.value)


def test_the_node_s_filter_parameters_are_checked_against_the_model(small):
    from bi_intent.filter import check_filter_params
    fitted = train(small, "bayesian_intention", ("velocity",))
    check_filter_params(fitted, {"adapt": False, "hand": "right"})
    with pytest.raises(ValueError, match="velocity_window_s"):
        check_filter_params(fitted, {"velocity_window_s": 0.5})
    with pytest.raises(ValueError, match="adapt"):
        check_filter_params(fitted, {"adapt": "yes"})
    fixed = train(small, "bayesian_intention", ("velocity",), fixed_features=True)
    check_filter_params(fixed, {"min_speed": 0.1})               # constants may be overridden


def test_rest_noise_without_unlabelled_frames_comes_from_the_still_ends(small):
    """A recording labelled from its first frame has no unlabelled lead: the at-rest noise then
    comes from the still frames at the ends, and lands near the lead's estimate, far below the
    speed of a reach."""
    from bi_intent.frontend import rest_speed_noise
    trains = small.split("train")
    w = 4 / 30
    lead = rest_speed_noise(FeatureCache(small.scene, trains), [t.id for t in trains], w)
    full = [replace(t, target=[next(y for y in t.target if y)] * len(t.target)) for t in trains]
    cache = FeatureCache(small.scene, full)
    still = rest_speed_noise(cache, [t.id for t in full], w)
    assert lead is not None and still is not None
    assert lead / 3 < still < lead * 3
    moving = np.nanpercentile(np.concatenate([cache.speeds(t.id, w) for t in full]), 90)
    assert still < 0.3 * moving
    one = [replace(full[0], t=full[0].t[:5], target=full[0].target[:5],
                   points={n: p[:5] for n, p in full[0].points.items()})]
    assert rest_speed_noise(FeatureCache(small.scene, one), [one[0].id], w) is None   # too few frames


def test_a_richer_model_needs_a_gain_beyond_its_standard_error():
    from bi_intent.continuous import clearly_better
    assert clearly_better([2.0, 1.5, 2.5, 1.0, 2.0])             # consistent over the folds
    assert not clearly_better([6.0, -5.0, 4.0, -4.0, 1.0])       # a mean gain that is noise
    assert not clearly_better([-1.0, -2.0, -0.5])
    assert not clearly_better([3.0])                               # one fold says nothing


def test_evaluate_adapts_person_by_person(small, monkeypatch):
    from bi_intent.pipeline import test_order
    tests = small.splits["test"]
    # two test people whose reaches interleave in the split's order
    people = {i: ("ann" if k % 2 else "bob") for k, i in enumerate(tests)}
    ds = replace(small, people=people)
    order = [tr.id for tr in test_order(ds)]
    assert sorted(order) == sorted(tests)
    names = [people[i] for i in order]
    assert names == sorted(names, key=names.index) and len(set(names)) == 2    # one block each
    assert [i for i in order if people[i] == "bob"] == [i for i in tests if people[i] == "bob"]
    resets = []
    monkeypatch.setattr(IntentFilter, "reset_person", lambda self: resets.append(self.model.name))
    evaluate(ds, methods=["continuous_intention"])
    # where the person changes: once in the Table I replay, once in the live-stream replay
    assert resets == ["continuous_intention"] * 2
    resets.clear()
    evaluate(ds, methods=["continuous_intention"], adapt=False)
    assert resets == []


def test_a_frame_with_nothing_observed_holds_the_posterior(ours, small):
    from bi_intent.continuous import filter_scores
    bound = BoundContinuous(ours, small.scene.objects, adapt=False)
    post = [0.7, 0.2, 0.1]
    lost = Frame(1.0)                       # the wrist lost, no face, no hand: nothing observed
    assert bound.step(post, lost) == post
    seen = Frame(1.0)
    seen.wrist = tuple(np.asarray(small.scene.objects[2].position) + [0.0, 0.0, 0.1])
    assert bound.step(post, seen) != post   # a frame with evidence moves it
    # the batched filter of the cross-validation follows the same rule
    S = [np.array([[0.0, 2.0, 0.0], [0.5, 0.5, 0.5], [0.5, 0.5, 0.5]])]
    p = filter_scores(S, 1.0, 0.2)[0]
    np.testing.assert_allclose(p[1], p[0])
    np.testing.assert_allclose(p[2], p[0])
    assert p[0].argmax() == 1
