"""Features of paper III-A: head direction (solvePnP and the fallback), palm angle and state,
velocity with its window and threshold, unobserved keypoints."""
import math

import numpy as np
import pytest

from bi_intent.dataset import FACE_POINTS
from bi_intent.features import FACE_MODEL_ARRAY, FeatureExtractor, Frame, HeadPose, angles_to
from bi_intent.generator import default_scene
from bi_geometry import quaternion_xyzw_to_matrix as quat_xyzw_to_matrix

from bi_testutil import objects

SCENE = default_scene()


def face_points(direction, nose=(1.05, 0.0, 0.6)):
    z = np.asarray(direction, float) / np.linalg.norm(direction)
    y = np.array([0, 0, 1.0]) - z[2] * z
    y /= np.linalg.norm(y)
    x = np.cross(y, z)
    R = np.column_stack([x, y, z])
    pts = np.asarray(nose) + FACE_MODEL_ARRAY @ R.T
    return dict(zip(FACE_POINTS, pts))


@pytest.mark.parametrize("method", ["pnp", "fit"])
@pytest.mark.parametrize("direction", [(-1, 0, -0.6), (-1, 0.4, -0.8), (-0.7, -0.5, -0.3), (-1, 0.1, 0.2)])
def test_head_direction_recovers_the_face_axis(method, direction):
    pts = face_points(direction)
    hp = HeadPose(SCENE.camera, method)
    d = hp.direction([tuple(pts[n]) for n in FACE_POINTS], SCENE.base_T_camera)
    want = np.asarray(direction, float) / np.linalg.norm(direction)
    assert math.degrees(math.acos(min(1.0, float(np.dot(d, want))))) < 0.01


def _pnp_direction_matrix_form(face, T, K):
    """The head direction through solvePnP written with matrices (cv2.Rodrigues), the form the
    plain-float code of HeadPose.direction replaces."""
    import cv2
    pc = (np.asarray(face, float) - T[:3, 3]) @ T[:3, :3]
    img = np.column_stack([K[0, 0] * pc[:, 0] / pc[:, 2] + K[0, 2], K[1, 1] * pc[:, 1] / pc[:, 2] + K[1, 2]])
    ok, rvec, _ = cv2.solvePnP(FACE_MODEL_ARRAY, img, K, None, flags=cv2.SOLVEPNP_SQPNP)
    R, _ = cv2.Rodrigues(rvec)
    d = T[:3, :3] @ R[:, 2]
    return d / np.linalg.norm(d)


@pytest.mark.parametrize("seed", range(5))
def test_head_pnp_plain_floats_match_the_matrix_form(seed):
    rng = np.random.default_rng(seed)
    hp = HeadPose(SCENE.camera, "pnp")
    for _ in range(20):
        direction = (-1.0, rng.uniform(-0.6, 0.6), rng.uniform(-0.8, 0.3))
        pts = face_points(direction, nose=(rng.uniform(0.9, 1.2), rng.uniform(-0.3, 0.3), rng.uniform(0.45, 0.75)))
        face = [tuple(pts[n] + rng.normal(0, 0.002, 3)) for n in FACE_POINTS]
        d = hp.direction(face, SCENE.base_T_camera)
        want = _pnp_direction_matrix_form(face, SCENE.base_T_camera, hp.K)
        np.testing.assert_allclose(d, want, atol=1e-9)
    behind = [tuple(SCENE.base_T_camera[:3, 3] - (pts[n] - SCENE.base_T_camera[:3, 3])) for n in FACE_POINTS]
    assert hp.direction(behind, SCENE.base_T_camera) is None          # behind the camera


def test_head_pnp_uses_pixels_only():
    """PnP sees the points through the camera: sliding every point along its camera ray (depth
    error) leaves the solvePnP direction unchanged while the 3-D fit moves."""
    direction = (-1, 0.3, -0.5)
    pts = face_points(direction)
    cam = SCENE.base_T_camera[:3, 3]
    rng = np.random.default_rng(1)
    moved = [tuple(cam + (pts[n] - cam) * (1 + rng.normal(0, 0.01))) for n in FACE_POINTS]
    want = np.asarray(direction, float) / np.linalg.norm(direction)
    d_pnp = HeadPose(SCENE.camera, "pnp").direction(moved, SCENE.base_T_camera)
    d_fit = HeadPose(None, "auto").direction(moved)
    err = lambda d: math.degrees(math.acos(min(1.0, float(np.dot(d, want)))))
    assert err(d_pnp) < 0.01          # same pixels -> same pose
    assert err(d_fit) > 0.5           # the 3-D fit follows the depth error


def test_head_fallback_without_intrinsics_and_pnp_requires_them():
    ex = FeatureExtractor(SCENE.objects, None)
    pts = face_points((-1, 0, -0.6))
    f = ex.extract(0.0, pts)
    assert f.head_ok and len(f.theta) == 3
    with pytest.raises(ValueError, match="intrinsics"):
        FeatureExtractor(SCENE.objects, None, head_method="pnp")
    f = FeatureExtractor(SCENE.objects, SCENE.camera, head_method="pnp").extract(0.0, pts, None)
    assert not f.head_ok and f.head_reason == "no base_T_camera for solvePnP"


def test_theta_is_the_angle_to_each_object():
    nose = np.array([1.05, 0.0, 0.6])
    milk = SCENE.objects[0].position
    pts = face_points(milk - nose, nose)
    f = FeatureExtractor(SCENE.objects, SCENE.camera).extract(0.0, pts, SCENE.base_T_camera)
    assert f.theta[0] < 1e-4
    for o, th in zip(SCENE.objects, f.theta):
        v = o.position - nose
        ref = math.acos(np.dot(v, milk - nose) / np.linalg.norm(v) / np.linalg.norm(milk - nose))
        assert th == pytest.approx(ref, abs=1e-4)


def hand(roll_deg, wrist=(0.8, 0.1, 0.05), fingers=(-1, 0, 0), right=True):
    a = np.asarray(fingers, float)
    a /= np.linalg.norm(a)
    up = np.array([0, 0, 1.0])
    side = np.cross(a, up)
    r = math.radians(roll_deg)
    n = math.cos(r) * up + math.sin(r) * side
    thumb = np.cross(n, a) * (1 if right else -1)
    w = np.asarray(wrist, float)
    return {"wrist": w, "index_mcp": w + 0.085 * a + 0.025 * thumb, "pinky_mcp": w + 0.075 * a - 0.035 * thumb}


@pytest.mark.parametrize("roll, state", [(10, "flexion"), (45, "flexion"), (60, "neutral"), (90, "neutral"),
                                         (125, "neutral"), (140, "other"), (175, "other")])
def test_palm_angle_and_state(roll, state):
    ex = FeatureExtractor(SCENE.objects, None)
    f = ex.extract(0.0, hand(roll))
    assert math.degrees(f.gamma) == pytest.approx(roll, abs=1e-6)
    assert ("flexion", "neutral", "other")[f.state] == state


def test_left_hand_flips_the_cross_product():
    f = FeatureExtractor(SCENE.objects, None, hand="left").extract(0.0, hand(20, right=False))
    assert math.degrees(f.gamma) == pytest.approx(20, abs=1e-6)
    f = FeatureExtractor(SCENE.objects, None, hand="right").extract(0.0, hand(20, right=False))
    assert math.degrees(f.gamma) == pytest.approx(160, abs=1e-6)


def test_thresholds_are_parameters():
    f = FeatureExtractor(SCENE.objects, None, gamma_h=math.radians(30)).extract(0.0, hand(40))
    assert f.state == 1
    with pytest.raises(ValueError, match="gamma_h < gamma_v"):
        FeatureExtractor(SCENE.objects, None, gamma_h=2.0, gamma_v=1.0)


def _reach(ex, n, fps=30.0, slow=0.1, fast=0.6, knee=3, drop=()):
    """Wrist moving toward object 1: `slow` m/s for `knee` frames, then `fast`; frames in
    `drop` unobserved."""
    target = SCENE.objects[1].position
    start = np.array([0.9, 0.0, 0.05])
    u = (target - start) / np.linalg.norm(target - start)
    out = []
    for k in range(n):
        t = k / fps
        w = start + u * (slow * min(t, knee / fps) + fast * max(0.0, t - knee / fps))
        out.append(ex.extract(t, {"wrist": None if k in drop else w}))
    return out


def test_velocity_window_threshold_and_beta():
    ex = FeatureExtractor(SCENE.objects, None, velocity_window_s=4 / 30, min_speed=0.25)
    out = _reach(ex, 10, knee=5)
    assert out[0].vel_reason == "no wrist history"
    assert out[3].vel_reason == "window not full"           # 3 frames of a 4-frame window
    assert out[4].vel_reason == "hand not moving"           # 0.1 m/s < 0.25
    last = out[-1]
    assert last.vel_ok and last.speed == pytest.approx(0.6, rel=1e-6)   # 4-frame window, all fast
    assert last.beta[1] == pytest.approx(0.0, abs=1e-6)


def test_no_velocity_from_a_partial_window_after_a_dropout():
    """After a dropped detection the velocity still comes from a full window's span (the
    samples on both sides of the gap), never from a one-frame difference."""
    ex = FeatureExtractor(SCENE.objects, None, velocity_window_s=4 / 30, min_speed=0.25)
    out = _reach(ex, 14, drop=(8, 9))
    assert out[8].vel_reason == "wrist missing" and out[9].vel_reason == "wrist missing"
    assert out[10].vel_ok and out[10].speed == pytest.approx(0.6, rel=1e-6)
    # a gap longer than the windows restarts the history: the first frames after it have none
    ex.reset()
    out = _reach(ex, 30, drop=tuple(range(6, 20)))
    assert out[20].vel_reason == "no wrist history"
    assert out[21].vel_reason == "window not full"
    assert out[24].vel_ok


def test_velocity_window_is_a_time_whatever_the_frame_rate():
    for fps in (15.0, 30.0, 120.0):
        ex = FeatureExtractor(SCENE.objects, None, velocity_window_s=0.2, min_speed=0.25)
        out = _reach(ex, int(fps), fps=fps, knee=0)
        first = next(k for k, f in enumerate(out) if f.vel_ok)
        assert 0.9 * 0.2 - 1e-9 <= first / fps <= 0.2 + 1e-9     # a full window (90 % of it)
        assert out[-1].speed == pytest.approx(0.6, rel=1e-6)


def test_legacy_velocity_window_in_frames_is_read_as_30_fps():
    from bi_intent.features import check_feature_params
    p = check_feature_params({"velocity_window": 6})
    assert p["velocity_window_s"] == pytest.approx(0.2) and "velocity_window" not in p
    with pytest.raises(ValueError, match="velocity_window_s"):
        check_feature_params({"velocity_window_s": -1})


def test_reach_so_far_features():
    ex = FeatureExtractor(SCENE.objects, None, long_window_s=0.2)
    out = _reach(ex, 20, knee=0)
    assert out[0].moved == 0.0 and out[-1].moved == pytest.approx(0.6 * 19 / 30, rel=1e-6)
    assert np.linalg.norm(out[-1].displacement) == pytest.approx(0.6 * 0.2, rel=1e-6)


@pytest.mark.parametrize("name, modality", [("chin", "head"), ("left_mouth", "head"), ("index_mcp", "hand"),
                                            ("wrist", "hand")])
def test_missing_or_nan_keypoint_makes_its_modality_unobserved(name, modality):
    pts = dict(face_points((-1, 0, -0.6)), **hand(20))
    for bad in (None, np.array([np.nan, 0, 0])):
        p = dict(pts)
        p[name] = bad
        f = FeatureExtractor(SCENE.objects, SCENE.camera).extract(0.0, p, SCENE.base_T_camera)
        ok = f.head_ok if modality == "head" else f.hand_ok
        reason = f.head_reason if modality == "head" else f.hand_reason
        assert not ok and reason == f"{name} missing"
        assert (f.hand_ok if modality == "head" else f.head_ok)


def test_angles_small_and_large_paths_agree():
    objs = objects(40, seed=3)
    pos = [tuple(o.position) for o in objs]
    pos_np = np.array(pos)
    a_small = angles_to((1.0, 0.1, 0.5), (-1.0, 0.2, -0.4), pos[:16], pos_np[:16])
    a_large = angles_to((1.0, 0.1, 0.5), (-1.0, 0.2, -0.4), pos, pos_np)
    np.testing.assert_allclose(a_small, a_large[:16], atol=1e-12)


def test_quaternion_convention_is_xyzw():
    R = quat_xyzw_to_matrix([0, 0, math.sin(math.pi / 4), math.cos(math.pi / 4)])   # 90 deg about z
    np.testing.assert_allclose(R @ [1, 0, 0], [0, 1, 0], atol=1e-12)


def test_update_survives_odd_input():
    """A node feeds whatever arrives: odd points and times give unobserved modalities, not errors."""
    from bi_intent.filter import IntentFilter
    from bi_intent.model_io import load_model
    filt = IntentFilter(load_model(), SCENE.objects, SCENE.camera)
    good = dict(face_points((-1, 0, -0.6)), **hand(20))
    cases = [
        {n: np.array([0.5, 0.0, 0.3]) for n in good},            # every point the same
        {n: [1.0, 2.0] for n in good},                            # 2-vectors
        {n: "x" for n in good},
        {},
        dict(good, wrist=np.array([np.inf, 0, 0])),
    ]
    for k, pts in enumerate(cases):
        post = filt.update(1.0 - 0.1 * k, pts, SCENE.base_T_camera)        # time going backwards too
        assert abs(post.probabilities.sum() - 1) < 1e-9
    post = filt.update(2.0, good, None)                                     # no transform: 3-D fit
    ev = {e.modality: e for e in post.evidence}
    assert ev["head"].observed and ev["hand_orientation"].observed


def _same_frame(a, b):
    for name in Frame.__slots__:
        x, y = getattr(a, name), getattr(b, name)
        if isinstance(x, (tuple, list)) or isinstance(y, (tuple, list)):
            np.testing.assert_allclose(np.asarray(x, float), np.asarray(y, float), atol=1e-9, err_msg=name)
        elif isinstance(x, float):
            assert x == pytest.approx(y, abs=1e-9, nan_ok=True), name
        else:
            assert x == y, name


def test_camera_frame_keypoints_give_the_base_frame_features():
    """extract(..., base_T_points=T) on camera-frame keypoints (the node's path: only the points
    read are moved, in floats) equals extract on the same keypoints moved to the base frame
    first, frame by frame over a test trajectory with its dropouts, and with odd points."""
    from pathlib import Path
    from bi_conversions import transform_points
    from bi_intent.dataset import load_dataset
    ds = load_dataset(Path(__file__).resolve().parents[1] / "data" / "mrl1_default")
    T = ds.scene.base_T_camera
    for camera in (ds.scene.camera, None):          # solvePnP and the 3-D fit
        a = FeatureExtractor(ds.scene.objects, camera)
        b = FeatureExtractor(ds.scene.objects, camera)
        tr = ds.split("test")[0]
        frames = list(tr.frames())
        frames[3] = dict(frames[3], chin=None, wrist=np.array([np.nan, 0.0, 0.0]))
        frames[4] = dict(frames[4], nose=[1.0, 2.0], index_mcp="x")
        seen = 0
        for t, cam in zip(tr.t, frames):
            base = transform_points({n: p if _finite3(p) else None for n, p in cam.items()}, T)
            base.update({n: p for n, p in cam.items() if not _finite3(p)})   # odd ones as given
            fa = a.extract(float(t), base, T if camera else None)
            fb = b.extract(float(t), cam, T if camera else None, base_T_points=T)
            _same_frame(fa, fb)
            seen += fa.head_ok
        assert seen > len(frames) // 2


def _finite3(p):
    try:
        return p is not None and len(p) == 3 and bool(np.all(np.isfinite(np.asarray(p, float))))
    except (TypeError, ValueError):
        return False


def test_rows_of_a_read_only_transform_are_kept_and_a_writable_one_is_read_again():
    """_rows keeps the rows of the read-only 4 x 4 the node passes every frame; a writable one
    may change in place, so it is read each time."""
    from bi_intent.features import _rows
    T = np.eye(4)
    T[:3, 3] = (0.1, 0.2, 0.3)
    assert _rows(T)[0][3] == 0.1
    T[0, 3] = 0.5                                    # writable, changed in place
    assert _rows(T)[0][3] == 0.5
    R = T.copy()
    R.flags.writeable = False
    first = _rows(R)
    assert _rows(R) is first and first[0][3] == 0.5
    S = T.copy()
    S[1, 3] = -1.0
    S.flags.writeable = False
    assert _rows(S)[1][3] == -1.0                    # another array: its own rows


@pytest.mark.parametrize("p, ok", [((1.0, 2.0, 3.0), True), (np.array([1.0, 2.0, 3.0]), True),
                                   ((math.nan, 0.0, 0.0), False), ((0.0, math.inf, 0.0), False),
                                   ((0.0, 0.0, -math.inf), False), ((1.0, 2.0), False), (None, False),
                                   (("a", 0.0, 0.0), False)])
def test_valid_keypoints_are_finite_float_triples(p, ok):
    from bi_intent.features import _valid
    v = _valid(p)
    assert (v is not None) == ok
    if ok:
        assert v == (1.0, 2.0, 3.0) and all(type(x) is float for x in v)
