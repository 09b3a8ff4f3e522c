"""How soon continuous_intention settles on the target once an intent starts (issue 12, the early
fraction): the head's turn toward an object (features.Frame.turn), the switch rate while the hand
rests (eps_rest), and the irregular layout of the benchmark's depth-camera variant."""
import itertools
import math
from dataclasses import replace

import numpy as np
import pytest

from bi_intent.continuous import REST_SPEED, ContinuousModel, FrameArrays, GraspModel, N_FEATURES, at_rest, \
    filter_scores
from bi_intent.features import HEAD_TURN_WINDOW_S, FeatureExtractor, Frame
from bi_intent.frontend import FeatureCache
from bi_intent.generator import REACH_MAX_M, SCENE_KNOBS, GeneratorConfig, target_objects
from bi_intent.robustness import IRREGULAR6_M, VARIANTS

from test_bi_features import SCENE, face_points
from test_bi_fitting import _ds


NOSE = np.array([1.05, 0.0, 0.6])


def _turning_head(yaw_deg_per_s, fps=30.0, seconds=0.5):
    """Frames of a head that looks at the middle object of the row and turns about the
    vertical at a constant rate (positive: toward +y), the face seen, nothing else."""
    ex = FeatureExtractor(SCENE.objects, SCENE.camera)
    mid = sorted(SCENE.objects, key=lambda o: o.position[1])[1].position
    a = np.asarray(mid, float) - NOSE
    out = []
    for k in range(int(seconds * fps)):
        yaw = math.radians(yaw_deg_per_s * k / fps)
        c, s = math.cos(yaw), math.sin(yaw)
        d = (c * a[0] - s * a[1], s * a[0] + c * a[1], a[2])
        out.append(ex.extract(k / fps, face_points(d, NOSE), SCENE.base_T_camera))
    return out, math.hypot(a[0], a[1]) / np.linalg.norm(a)


def test_a_head_turning_toward_an_object_says_so_and_a_still_one_does_not():
    names = [o.name for o in SCENE.objects]
    ys = {o.name: o.position[1] for o in SCENE.objects}
    toward, away = max(names, key=ys.get), min(names, key=ys.get)     # +y and -y ends of the row
    frames, horizontal = _turning_head(-40.0)
    assert frames[0].turn is None                      # no full window of head directions yet
    late = [f for f in frames if f.t >= HEAD_TURN_WINDOW_S + 0.05]
    assert late and all(f.turn is not None for f in late)
    for f in late:
        assert f.turn_speed == pytest.approx(math.radians(40.0) * horizontal, rel=0.1)
        assert f.turn[names.index(toward)] > 0.6 and f.turn[names.index(away)] < -0.6
    still = _turning_head(0.0)[0][-1]
    assert still.turn_speed < 1e-6


def test_a_gap_in_the_face_restarts_the_head_turn_window():
    ex = FeatureExtractor(SCENE.objects, SCENE.camera)
    face = face_points((-1.0, 0.0, -0.6))
    for k in range(10):
        f = ex.extract(k / 30.0, face, SCENE.base_T_camera)
    assert f.turn_speed < 1e-6
    f = ex.extract(10 / 30.0 + 1.0, face, SCENE.base_T_camera)   # a second without samples
    assert f.turn is None and math.isnan(f.turn_speed)


def _model(eps, eps_rest):
    w = np.zeros(N_FEATURES)
    return ContinuousModel("continuous_intention", ("velocity",), w, GraspModel(), 1.0, eps, 0.05, 1.0,
                           eps_rest=eps_rest)


def _frame(t, speed):
    f = Frame(t)
    f.wrist, f.velocity, f.speed = (0.5, 0.0, 0.1), (speed, 0.0, 0.0), speed
    return f


def test_a_resting_hand_mixes_with_eps_rest_a_moving_one_with_eps():
    objs = SCENE.objects
    m = _model(1e-4, 0.5)
    b = m.bind(objs, adapt=False)
    b.scores_one = lambda f: [2.0, 0.0, 0.0]          # the same evidence on every frame
    post = [0.0, 0.0, 1.0]
    slow, fast = _frame(0.0, 0.5 * REST_SPEED * m.speed_ref), _frame(0.0, 2.0 * REST_SPEED * m.speed_ref)
    at_rest_post, moving_post = b.step(post, slow), b.step(post, fast)
    # at rest, half the posterior goes back to uniform before the evidence; moving, 1e-4 of it
    assert at_rest_post[2] < 0.35 and moving_post[2] > 0.99
    e = math.exp(-2.0)                                # the other objects' evidence against object 0's
    assert at_rest_post[0] == pytest.approx((1 / 6) / (1 / 6 + (1 / 6 + 2 / 3) * e))


def test_the_batched_filter_follows_the_step_s_rest_rule():
    """filter_scores with at_rest's flags (the cross-validation) against BoundContinuous.step
    frame by frame, on a generated trajectory's frames: a still lead, the reach, the rest."""
    ds = _ds(seed=5, per_object=2, observed="wrist")
    tid = ds.splits["train"][0]
    frames = FeatureCache(ds.scene, ds.split("train")).frames(tid, {"min_speed": 0.0})
    rng = np.random.default_rng(0)
    m = ContinuousModel("continuous_intention", ("velocity",), rng.normal(0, 0.5, N_FEATURES), GraspModel(),
                        1.0, 0.01, 0.05, 1.0, eps_rest=0.3)
    b = m.bind(ds.scene.objects, adapt=False)
    S = np.array(b.scores(frames))
    rest = at_rest(FrameArrays(frames), m.speed_ref)
    assert rest.any() and not rest.all()
    batched = filter_scores([S], m.lam, m.eps, [rest], m.eps_rest)[0]
    post = [1.0 / len(ds.scene.objects)] * len(ds.scene.objects)
    for f, want in zip(frames, batched):
        post = b.step(post, f)
        np.testing.assert_allclose(post, want, atol=1e-9)


def test_eps_rest_is_in_the_model_file_and_an_old_file_keeps_one_rate():
    m = _model(0.01, 0.2)
    d = m.to_dict()
    assert d["eps_rest"] == 0.2 and ContinuousModel.from_dict(d).eps_rest == 0.2
    del d["eps_rest"]                                  # written before eps_rest: one switch rate
    assert ContinuousModel.from_dict(d).eps_rest == 0.01
    d["eps_rest"] = 1.5
    with pytest.raises(ValueError, match="eps_rest"):
        ContinuousModel.from_dict(d)


def test_the_cross_validation_chooses_eps_rest_on_the_train_split():
    from bi_intent.pipeline import train
    ds = _ds(seed=4, per_object=4)
    ours = train(ds, "continuous_intention")
    fe = ours.front_end
    assert ours.eps_rest == fe["eps_rest"] and ours.eps == fe["eps"]
    assert ours.eps_rest >= ours.eps
    assert all(r["eps_rest"] >= r["eps"] for r in fe["windows"].values())


# ------------------------------------------------------------------ the irregular layout

def test_points_layout_places_the_objects_at_the_given_offsets():
    cfg = GeneratorConfig(layout="points", n_objects=3, points_m=(0.0, -0.1, 0.05, 0.0, -0.02, 0.12))
    objs = target_objects(cfg)
    assert [o.name for o in objs] == ["obj_00", "obj_01", "obj_02"]
    d = objs[1].position[:2] - objs[0].position[:2]
    np.testing.assert_allclose(d, [0.05, 0.1])
    assert len({o.position[2] for o in objs}) == 1


@pytest.mark.parametrize("kw, msg", [
    (dict(n_objects=2, points_m=(0.0, 0.0, 0.03, 0.0)), "closer than"),
    (dict(n_objects=2, points_m=(0.0, 0.0, 0.1)), "x0,y0"),
    (dict(n_objects=3, points_m=(0.0, 0.0, 0.1, 0.0)), "n_objects=3 but points_m holds 2"),
    (dict(n_objects=2, points_m=(0.0, 0.0, 0.0, 0.9)), "from the shoulder"),
])
def test_bad_points_are_clear_errors(kw, msg):
    with pytest.raises(ValueError, match=msg):
        GeneratorConfig(layout="points", **kw)


def test_points_need_the_points_layout_and_a_test_person_cannot_move_them():
    with pytest.raises(ValueError, match="layout=points only"):
        GeneratorConfig(layout="row", n_objects=2, points_m=(0.0, 0.0, 0.1, 0.0))
    assert "points_m" in SCENE_KNOBS


def test_the_depth_camera_variant_is_shaped_like_the_first_real_set():
    v = {x.name: x for x in VARIANTS}["depth20_irregular"]
    cfg = replace(GeneratorConfig(), **v.knobs)
    objs = target_objects(cfg)
    assert len(objs) == 6 and cfg.fps == 20.0 and cfg.observed == "wrist" and cfg.label_from == "start"
    pts = np.array([o.position[:2] for o in objs])
    d = [float(np.linalg.norm(a - b)) for a, b in itertools.combinations(pts, 2)]
    assert min(d) == pytest.approx(0.13, abs=0.002) and max(d) == pytest.approx(0.50, abs=0.005)
    # no two boxes overlap (footprints with a gap between them), every goal within reach
    assert min(d) > max(o.size[0] for o in objs) + 0.05
    test = replace(cfg, **v.test_knobs)
    assert 0.02 <= np.linalg.norm(test.grasp_offset_m) <= 0.03 and test.speed_scale == 1.2
    assert len(IRREGULAR6_M) == 12 and REACH_MAX_M >= 0.6


def test_the_head_turn_is_computed_only_for_a_model_that_reads_it():
    from bi_intent.filter import IntentFilter
    from bi_intent.pipeline import train
    ds = _ds(seed=4, per_object=4)
    ours = train(ds, "continuous_intention")
    bn = train(ds, "bayesian_intention")
    tr = ds.split("test")[0]
    from bi_intent.pipeline import base_points
    pts = base_points(ds.scene, tr)
    for model, want in ((ours, True), (bn, False)):
        filt = IntentFilter(model, ds.scene.objects, ds.scene.camera)
        frames = [filt.features(float(t), p, ds.scene.base_T_camera) for t, p in zip(tr.t, pts)]
        assert any(f.turn is not None for f in frames) == want
    wrist_only = train(ds, "continuous_intention", ("velocity",))
    assert not wrist_only.uses_head_turn and ours.uses_head_turn
