"""bi_intent.ros.intent_pipeline: what the intent node does per message, without ROS."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bi_ros_fixtures as F  # noqa: E402

from bi_intent import model_io  # noqa: E402
from bi_intent.dataset import load_dataset  # noqa: E402
from bi_intent.filter import IntentFilter  # noqa: E402
from bi_intent.pipeline import run  # noqa: E402
from bi_intent.ros import intent_pipeline as P  # noqa: E402
from bi_geometry import invert_transform  # noqa: E402

DATA = F.PKG_DIR / "data" / "mrl1_default"


def pipeline(objects=None, **kw):
    return P.IntentPipeline(F.diagonal_model(), F.objects() if objects is None else objects,
                            IntentFilter, **kw)


def base_frame(k, target="banana"):
    """(camera-frame points, base_T_camera) of frame k of a reach, in the test camera."""
    T = F.camera_pose()
    cTb = invert_transform(T)
    pts = {n: (None if p is None else cTb[:3, :3] @ p + cTb[:3, 3])
           for n, p in F.person_points(target, k).items()}
    return pts, T


def test_same_predictions_as_evaluate_loop_on_the_default_dataset():
    """The node's per-message path (camera points + base_T_camera, person_id per trajectory,
    ROS-like stamps) gives exactly bi_intent.pipeline.run's predictions (evaluate's loop)."""
    ds = load_dataset(DATA)
    model = model_io.load_model()
    pipe = P.IntentPipeline(model, ds.scene.objects, IntentFilter, camera=ds.scene.camera,
                            camera_frame=ds.scene.frame, max_age=0)
    offset = 1000.0
    for tid in ds.splits["test"][:4]:
        traj = ds.trajectories[tid]
        want, _, _ = run(model, ds.scene, traj)
        got = []
        for k in range(len(traj)):
            pts = {n: (None if np.isnan(traj.points[n][k]).any() else traj.points[n][k])
                   for n in traj.points}
            stamp = offset + traj.t[k] - traj.t[0]
            res = pipe.step(stamp, stamp, pts, ds.scene.base_T_camera, tid, ds.scene.frame)
            got.append(res.posterior.predicted)
        offset = stamp + 1.0 / 30
        assert got == want, tid
    assert pipe.counts["reset"] == 3


def test_no_transform_publishes_nothing_and_starts_when_it_arrives():
    pipe = pipeline()
    pts, T = base_frame(0)
    for k in range(5):
        res = pipe.step(10.0 + k, 10.0 + k, pts, None)
        assert res.posterior is None and res.reason == P.NO_TRANSFORM
    assert pipe.counts[P.NO_TRANSFORM] == 5
    fresh = IntentFilter(F.diagonal_model(), F.objects())
    for k in range(5, 9):
        pts, T = base_frame(k - 5)
        res = pipe.step(10.0 + k, 10.0 + k, pts, T)
        ref = fresh.update(10.0 + k, F.person_points("banana", k - 5))
        np.testing.assert_allclose(res.posterior.probabilities, ref.probabilities, atol=1e-12)


def test_stale_and_out_of_order_stamps_are_dropped_and_counted():
    pipe = pipeline(max_age=1.0)
    pts, T = base_frame(0)
    assert pipe.step(100.0, 100.0, pts, T).posterior is not None
    assert pipe.step(99.5, 100.1, pts, T).reason == P.OUT_OF_ORDER
    assert pipe.step(100.0, 100.1, pts, T).reason == P.OUT_OF_ORDER      # duplicate stamp
    assert pipe.step(98.0, 100.2, pts, T).reason == P.TOO_OLD
    assert pipe.step(100.3, 100.3, pts, T).posterior is not None
    assert (pipe.counts[P.OUT_OF_ORDER], pipe.counts[P.TOO_OLD], pipe.counts["published"]) == (2, 1, 2)
    assert pipe.last_stamp == 100.3


def test_a_stamp_an_hour_ahead_is_dropped_and_does_not_blind_the_node():
    pipe = pipeline(max_age=1.0, max_future=0.5)
    pts, T = base_frame(0)
    assert pipe.step(100.0, 100.0, pts, T).posterior is not None
    assert pipe.step(3700.0, 100.03, pts, T).reason == P.FUTURE        # one hour ahead
    assert pipe.step(100.6, 100.06, pts, T).reason == P.FUTURE         # just past the window
    for k in range(1, 5):                                               # the next frames go on
        now = 100.0 + k / 30
        assert pipe.step(now, now, pts, T).posterior is not None, k
    assert pipe.counts[P.FUTURE] == 2
    assert pipe.last_stamp == pytest.approx(100.0 + 4 / 30)


def test_a_source_clock_ahead_is_processed_while_one_far_stamp_still_is_not():
    """A camera host 2 s ahead (every stamp; the node passes its clock's typical offset) is
    processed; the same source's one stamp an hour ahead is still from the future."""
    from bi_conversions.clock import StampClock
    pipe = pipeline(max_age=1.0, max_future=0.5)
    clock = StampClock("person/keypoints")
    pts, T = base_frame(0)
    reasons = []
    for k in range(20):
        now = 100.0 + 0.033 * k
        stamp = 3700.0 if k == 10 else now + 2.0
        clock.observe(stamp, now)
        reasons.append(pipe.step(stamp, now, pts, T, source_ahead=clock.typical_offset()).reason)
    assert reasons[10] == P.FUTURE
    assert [r for k, r in enumerate(reasons) if k != 10] == [""] * 19
    # without the offset the same stamps are all from the future: the old behaviour
    assert pipeline(max_age=1.0, max_future=0.5).step(102.0, 100.0, pts, T).reason == P.FUTURE


def test_a_stamp_inside_the_future_window_blinds_at_most_until_now_catches_up():
    pipe = pipeline(max_age=1.0, max_future=0.5)
    pts, T = base_frame(0)
    assert pipe.step(100.4, 100.0, pts, T).posterior is not None        # 0.4 s ahead: taken
    assert pipe.step(100.1, 100.1, pts, T).reason == P.OUT_OF_ORDER
    assert pipe.step(100.45, 100.45, pts, T).posterior is not None      # now passed it


def test_reset_and_a_new_person_start_a_new_stamp_order():
    pipe = pipeline(max_age=1.0, max_future=0.5)
    pts, T = base_frame(0)
    assert pipe.step(100.4, 100.0, pts, T, person_id="a").posterior is not None
    assert pipe.step(100.1, 100.1, pts, T, person_id="a").reason == P.OUT_OF_ORDER
    pipe.reset()                                                        # ~reset
    assert pipe.step(100.12, 100.12, pts, T, person_id="a").posterior is not None
    assert pipe.step(100.5, 100.13, pts, T, person_id="a").posterior is not None
    assert pipe.step(100.15, 100.15, pts, T, person_id="b").posterior is not None  # new person
    assert pipe.counts["reset"] == 2


def test_ros_time_going_back_is_recovered_by_itself():
    """A sim clock that restarts (a replay looping its /clock): the last stamp now lies far
    ahead of ROS time; it is forgotten rather than dropping every later frame."""
    pipe = pipeline(max_age=1.0, max_future=0.5)
    pts, T = base_frame(0)
    assert pipe.step(500.0, 500.0, pts, T).posterior is not None
    assert pipe.step(10.0, 10.0, pts, T).posterior is not None
    assert pipe.counts[P.CLOCK_BACK] == 1
    assert pipe.step(10.0, 10.01, pts, T).reason == P.OUT_OF_ORDER     # duplicates still dropped


def test_a_non_finite_stamp_is_dropped():
    pipe = pipeline(max_age=0, max_future=0)                            # window off
    pts, T = base_frame(0)
    assert pipe.step(float("nan"), 1.0, pts, T).reason == P.BAD_STAMP
    assert pipe.step(float("inf"), 1.0, pts, T).reason == P.BAD_STAMP
    assert pipe.step(1.0, 1.0, pts, T).posterior is not None


def test_nan_keypoints_skip_only_their_modality():
    pipe = pipeline()
    pts, T = base_frame(3)
    pts["chin"] = None
    post = pipe.step(1.0, 1.0, pts, T).posterior
    ev = {e.modality: e for e in post.evidence}
    assert not ev["head"].observed and "chin" in ev["head"].reason
    assert ev["hand_orientation"].observed
    assert np.isclose(post.probabilities.sum(), 1.0)


def test_empty_objects_stop_publishing_until_objects_return():
    pipe = pipeline(objects=[])
    pts, T = base_frame(0)
    assert pipe.filter is None
    assert pipe.step(1.0, 1.0, pts, T).reason == P.NO_OBJECTS
    pipe.set_objects(F.objects())
    assert pipe.step(1.1, 1.1, pts, T).posterior is not None
    pipe.set_objects([])
    assert pipe.step(1.2, 1.2, pts, T).reason == P.NO_OBJECTS
    assert pipe.counts[P.NO_OBJECTS] == 2


def test_removing_an_object_keeps_the_others_relative_mass():
    pipe = pipeline()
    for k in range(6):
        pts, T = base_frame(k, "milk")
        post = pipe.step(1.0 + k / 30, 1.0 + k / 30, pts, T).posterior
    p = dict(zip(post.names, post.probabilities))
    pipe.set_objects(F.objects(("cereal", "milk")))
    kept = dict(zip(pipe.filter.names, pipe.filter.probabilities))
    assert list(kept) == ["cereal", "milk"]
    assert kept["milk"] / kept["cereal"] == pytest.approx(p["milk"] / p["cereal"], rel=1e-9)
    assert sum(kept.values()) == pytest.approx(1.0)
    # an object coming back gets the uniform share 1/n, the kept ones share the rest
    pipe.set_objects(F.objects())
    back = dict(zip(pipe.filter.names, pipe.filter.probabilities))
    assert back["banana"] == pytest.approx(1 / 3)
    assert back["milk"] / back["cereal"] == pytest.approx(p["milk"] / p["cereal"], rel=1e-9)


def test_same_objects_again_do_not_touch_the_posterior():
    pipe = pipeline()
    pts, T = base_frame(4)
    before = pipe.step(1.0, 1.0, pts, T).posterior.probabilities
    pipe.set_objects(F.objects())
    np.testing.assert_array_equal(pipe.filter.probabilities, before)


def test_a_new_person_id_restarts_from_the_prior():
    pipe = pipeline()
    for k in range(5):
        pts, T = base_frame(k)
        pipe.step(1.0 + k, 1.0 + k, pts, T, person_id="a")
    pts, T = base_frame(0, "milk")
    got = pipe.step(10.0, 10.0, pts, T, person_id="b").posterior
    ref = IntentFilter(F.diagonal_model(), F.objects()).update(10.0, F.person_points("milk", 0))
    np.testing.assert_allclose(got.probabilities, ref.probabilities, atol=1e-12)
    assert pipe.counts["reset"] == 1


def test_camera_intrinsics_are_used_only_for_points_in_the_camera_frame():
    ds = load_dataset(DATA)
    model = model_io.load_model()
    pipe = P.IntentPipeline(model, ds.scene.objects, IntentFilter, camera=ds.scene.camera,
                            camera_frame=ds.scene.frame, max_age=0)
    pts = F.person_points("milk", 0)
    # points already in the base frame (REP-155 adapter): identity transform, 3-D fit head pose
    post = pipe.step(1.0, 1.0, pts, np.eye(4), "", "base_link").posterior
    head = next(e for e in post.evidence if e.modality == "head")
    assert head.observed
    goal = np.array(F.POSITIONS["milk"]) - F.HEAD
    assert np.dot(head.vector, goal / np.linalg.norm(goal)) > 0.999


def test_objects_the_model_does_not_know_are_refused_and_nothing_changes():
    pipe = P.IntentPipeline(F.diagonal_model(("milk", "banana")), F.objects(("milk", "banana")),
                            IntentFilter)
    pts, T = base_frame(2)
    before = pipe.step(1.0, 1.0, pts, T).posterior.probabilities
    with pytest.raises(ValueError, match="cereal"):
        pipe.set_objects(F.objects())
    assert [o.name for o in pipe.objects] == ["milk", "banana"]
    np.testing.assert_array_equal(pipe.filter.probabilities, before)
