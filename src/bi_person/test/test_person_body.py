"""The person's body model: capsules from the keypoints."""
import numpy as np

from bi_person.body import FOREARM, UPPER_ARM, PersonModel, elbow_position


def test_elbow_keeps_the_segment_lengths_and_bends_down():
    rng = np.random.default_rng(0)
    shoulder = np.array([1.2, 0.2, 0.2])
    for _ in range(50):
        wrist = shoulder + rng.uniform(-0.5, 0.5, 3)
        if np.linalg.norm(wrist - shoulder) < 0.1:
            continue
        e = elbow_position(shoulder, wrist, np.array([0.0, 1.0, 0.0]))
        assert abs(np.linalg.norm(e - shoulder) - UPPER_ARM) < 1e-6
        if np.linalg.norm(wrist - shoulder) < UPPER_ARM + FOREARM:
            assert abs(np.linalg.norm(wrist - e) - FOREARM) < 1e-6
            axis = (wrist - shoulder) / np.linalg.norm(wrist - shoulder)
            foot = shoulder + axis * np.dot(e - shoulder, axis)
            assert e[2] <= foot[2] + 1e-6       # the elbow hangs below the shoulder-wrist line


def test_person_model_needs_face_and_wrist_and_keeps_last_points():
    pm = PersonModel("right")
    assert pm.update({"nose": np.array([1.0, 0.0, 0.4])}) is None
    caps = pm.update({"wrist": np.array([0.7, 0.1, 0.1]), "nose": None})
    names = [c.name for c in caps]
    assert names == ["head", "upper_arm", "forearm", "hand"]
    forearm = caps[2]
    assert np.allclose(forearm.b, [0.7, 0.1, 0.1])     # the forearm ends at the wrist
    # the right shoulder of a person facing -x is on their right: +y
    assert caps[1].a[1] > 0.1
