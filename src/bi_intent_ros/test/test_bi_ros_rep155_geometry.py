"""bi_intent.ros.rep155: REP-155 frames -> keypoints whose library features are the frames' axes."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bi_ros_fixtures as F  # noqa: E402

from bi_intent.features import FeatureExtractor, HeadPose  # noqa: E402
from bi_intent.ros import rep155  # noqa: E402
from bi_geometry import make_transform  # noqa: E402
from bi_intent.dataset import FACE_POINTS  # noqa: E402


def random_pose(rng):
    q = rng.normal(size=4)
    return make_transform(rng.normal(size=3), q / np.linalg.norm(q))


@pytest.mark.parametrize("kind,axis", [("gaze", 2), ("face", 0)])
def test_head_direction_of_the_synthetic_face_is_the_frame_axis(kind, axis):
    rng = np.random.default_rng(7)
    head = HeadPose(None, "fit")
    for _ in range(25):
        T = random_pose(rng)
        pts = rep155.face_points(T, kind)
        d = head.direction([tuple(pts[n]) for n in FACE_POINTS])
        assert np.dot(d, T[:3, axis]) > 1 - 1e-9
        eyes = (pts["left_eye"] + pts["right_eye"]) / 2
        assert np.allclose(eyes, T[:3, 3])          # the sellion sits at the frame origin


def test_gaze_and_face_frames_related_like_hri_face_detect_agree():
    # hri_face_detect: gaze = face * rotation(rpy = -pi/2, 0, -pi/2): same face points
    face = random_pose(np.random.default_rng(1))
    R = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])  # gaze axes in face
    gaze = face.copy()
    gaze[:3, :3] = face[:3, :3] @ R
    a, b = rep155.face_points(face, "face"), rep155.face_points(gaze, "gaze")
    for n in a:
        assert np.allclose(a[n], b[n])


@pytest.mark.parametrize("hand", ["right", "left"])
def test_palm_normal_of_the_synthetic_hand_is_the_hand_frame_z(hand):
    rng = np.random.default_rng(11)
    ex = FeatureExtractor(F.objects(), None, hand=hand)
    for _ in range(25):
        T = random_pose(rng)
        pts = rep155.hand_points(T, T, hand)
        f = ex.extract(0.0, pts)
        assert f.hand_ok and np.dot(f.normal, T[:3, 2]) > 1 - 1e-9


def test_without_a_hand_frame_only_the_wrist_is_observed():
    T = random_pose(np.random.default_rng(2))
    pts = rep155.hand_points(T)
    assert np.allclose(pts["wrist"], T[:3, 3])
    assert pts["index_mcp"] is None and pts["pinky_mcp"] is None
    f = FeatureExtractor(F.objects(), None).extract(0.0, pts)
    assert not f.hand_ok and "index_mcp" in f.hand_reason


def test_frame_names():
    assert rep155.frame_names("f1", "b1") == ("gaze_f1", "r_wrist_b1")
    assert rep155.frame_names("f1", "b1", "left", True) == ("face_f1", "l_wrist_b1")
    assert rep155.frame_names("", "b1") == ("", "r_wrist_b1")
