"""The library on a real face: scikit-image's astronaut photograph (512x512, Eileen Collins).

Face region checked (pixels of the 512x512 image, found by looking at the photograph): the skin
of the face spans x 175..275 and y 80..190 (brow to chin); the eyes lie on y 90..115, the chin
is the lowest point, near y 175. In the photograph she looks straight into the camera with the
head upright and a slight in-plane tilt: the line from her right to her left outer eye corner
descends about 3 degrees to the image right. The head-pose tolerances are 15 degrees for the
facing direction (against the line of sight to the head) and 5 degrees for the roll.
"""
import math

import numpy as np
import pytest
import skimage.data

from bi_keypoints.camera import Intrinsics
from bi_keypoints.landmarks import FACE_NAMES, HAND_NAMES, LandmarkDetector
from bi_keypoints.pipeline import KEYPOINT_NAMES, FrameMismatchError, KeypointPipeline, annotate

pytestmark = pytest.mark.filterwarnings("ignore:SymbolDatabase.GetPrototype")

FACE_BOX = (175, 275, 80, 190)  # x0, x1, y0, y1
INTR = Intrinsics(500, 500, 255.5, 255.5, 512, 512)


@pytest.fixture(scope="module")
def detector():
    with LandmarkDetector(static_image_mode=True) as d:
        yield d


@pytest.fixture(scope="module")
def astronaut():
    return skimage.data.astronaut()


def test_six_face_points_land_on_the_face(detector, astronaut):
    lm = detector.detect(astronaut)
    assert lm.face is not None and set(lm.face) == set(FACE_NAMES)
    x0, x1, y0, y1 = FACE_BOX
    for name, (u, v) in lm.face.items():
        assert x0 <= u <= x1 and y0 <= v <= y1, (name, u, v)
    f = lm.face
    # the person's left is the image right (camera not mirrored)
    assert f["right_eye"][0] < f["nose"][0] < f["left_eye"][0]
    assert f["right_mouth"][0] < f["nose"][0] < f["left_mouth"][0]
    assert 90 <= f["left_eye"][1] <= 115 and 90 <= f["right_eye"][1] <= 115
    eyes_v = (f["left_eye"][1] + f["right_eye"][1]) / 2
    mouth_v = (f["left_mouth"][1] + f["right_mouth"][1]) / 2
    assert eyes_v < f["nose"][1] < mouth_v < f["chin"][1]
    # eye corners roughly a face-width apart: 50..80 px on this 512 px photograph
    assert 50 < f["left_eye"][0] - f["right_eye"][0] < 80
    assert lm.hands == []  # no hand in the photograph


def test_head_pose_matches_the_visible_orientation(detector, astronaut):
    depth = np.full((512, 512), 0.75, np.float32)
    pipe = KeypointPipeline(detector, head_depth_scale=False)
    pose = pipe.process(astronaut, depth, INTR).head_pose
    assert pose is not None and pose.reprojection_error_px < 10
    to_camera = -pose.t / np.linalg.norm(pose.t)
    facing_err = math.degrees(math.acos(np.clip(np.dot(pose.facing(), to_camera), -1, 1)))
    assert facing_err < 15, facing_err
    # upright: head z (up) points to image up (-y optical)
    assert pose.R[1, 2] < -0.9
    # roll: head y axis (to her left) seen in the image follows her eye line (~3 deg)
    lm = detector.detect(astronaut).face
    eye_line = math.degrees(math.atan2(lm["left_eye"][1] - lm["right_eye"][1],
                                       lm["left_eye"][0] - lm["right_eye"][0]))
    head_y = math.degrees(math.atan2(pose.R[1, 1], pose.R[0, 1]))
    print("facing error %.1f deg, eye line %.1f deg, head y %.1f deg" % (facing_err, eye_line, head_y))
    assert 1 < eye_line < 6 and abs(head_y - eye_line) < 5, (head_y, eye_line)
    # a 90 mm eye span at 500 px focal length and ~62 px apart puts the head near 0.7 m
    assert 0.5 < pose.t[2] < 1.0


def test_plane_depth_deprojects_exactly_by_pinhole(detector, astronaut):
    z0 = np.float32(0.8125)
    depth = np.full((512, 512), z0, np.float32)
    r = KeypointPipeline(detector).process(astronaut, depth, INTR)
    assert r.valid_names() == list(FACE_NAMES)  # hand points invalid: no hand in view
    for name in HAND_NAMES:
        assert r.points[name] is None
    for name in FACE_NAMES:
        u, v = r.pixels[name]
        x, y, z = r.points[name]
        assert z == float(z0)
        assert x == (u - INTR.cx) * z / INTR.fx and y == (v - INTR.cy) * z / INTR.fy
    # head translation rescaled so the model nose tip sits at the measured nose depth
    assert abs(r.head_pose.transform((0.020, 0.0, -0.048))[2] - float(z0)) < 1e-9
    assert set(r.timings_ms) >= {"landmarks", "deprojection", "head_pose"}
    ann = annotate(astronaut, r, INTR)
    assert ann.shape == astronaut.shape and np.any(ann != astronaut)


def test_holes_in_depth_invalidate_only_those_points(detector, astronaut):
    depth = np.full((512, 512), 0.8, np.float32)
    r0 = KeypointPipeline(detector).process(astronaut, depth, INTR)
    u, v = (int(round(c)) for c in r0.pixels["chin"])
    depth[v - 6:v + 7, u - 6:u + 7] = 0.0
    r = KeypointPipeline(detector).process(astronaut, depth, INTR)
    assert r.points["chin"] is None
    assert all(r.points[n] is not None for n in FACE_NAMES if n != "chin")
    assert r.head_pose is not None  # pose needs 2-D points only


def test_no_face_no_hand_gives_invalid_points_and_no_pose(detector):
    coffee = skimage.data.coffee()  # a cup of coffee, no person
    h, w = coffee.shape[:2]
    intr = Intrinsics(500, 500, w / 2, h / 2, w, h)
    r = KeypointPipeline(detector).process(coffee, np.full((h, w), 0.8, np.float32), intr)
    assert all(r.points[n] is None for n in KEYPOINT_NAMES)
    assert r.head_pose is None and r.hand == "right" and r.pixels == {}


def test_mismatched_sizes_raise_a_clear_error(detector, astronaut):
    with pytest.raises(FrameMismatchError, match="colour is 512x512 but depth is 256x256"):
        KeypointPipeline(detector).process(astronaut, np.ones((256, 256), np.float32), INTR)
