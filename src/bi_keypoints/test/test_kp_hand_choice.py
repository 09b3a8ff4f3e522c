import pytest

from bi_keypoints.hand_choice import choose_hand
from bi_keypoints.landmarks import HandDetection

R = HandDetection("right", 0.9, {"wrist": (100, 100)})
L = HandDetection("left", 0.8, {"wrist": (500, 100)})


def test_fixed_policies():
    assert choose_hand([L, R], "right") == (R, "right")
    assert choose_hand([L, R], "left") == (L, "left")
    assert choose_hand([L], "right") == (None, "right")  # working hand not in view: invalid
    weak_r = HandDetection("right", 0.4, {})
    assert choose_hand([weak_r, R], "right")[0] is R


def test_nearest_uses_3d_distance_to_any_object():
    objects = [(0.4, 0.1, 1.0), (-0.5, 0.0, 0.9)]
    wr = [(-0.3, 0.0, 0.9), (0.35, 0.1, 1.0)]  # R's wrist far, L's wrist near object 0
    assert choose_hand([R, L], "nearest", wr, objects) == (L, "left")
    wr = [(-0.45, 0.0, 0.9), (0.0, 0.1, 1.0)]
    assert choose_hand([R, L], "nearest", wr, objects) == (R, "right")


def test_nearest_falls_back():
    assert choose_hand([R, L], "nearest", [None, None], [(0, 0, 1)], "left") == (L, "left")
    assert choose_hand([R, L], "nearest", [(0, 0, 1), (1, 0, 1)], [], "right") == (R, "right")
    assert choose_hand([L], "nearest", [None], None, "right") == (L, "left")  # the only hand
    assert choose_hand([], "nearest", [], [(0, 0, 1)], "right") == (None, "right")


def test_bad_policy_names():
    with pytest.raises(ValueError, match="hand policy 'both'"):
        choose_hand([], "both")
    with pytest.raises(ValueError, match="fallback hand"):
        choose_hand([], "nearest", fallback="nearest")


def test_mediapipe_handedness_to_the_persons_hand():
    from bi_keypoints.landmarks import person_hand_label
    # MediaPipe labels as if the image were mirrored; a RealSense image is not
    assert person_hand_label("Left") == "right" and person_hand_label("Right") == "left"
    assert person_hand_label("Left", mirrored=True) == "left"
    with pytest.raises(ValueError, match="handedness"):
        person_hand_label("Both")
