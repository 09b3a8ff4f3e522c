"""Shared pieces of the bi_intent_ros tests (pytest and rostest nodes): a small scene, a real
DiscreteBN model built from counts, synthetic keypoints looking / moving toward an object, and
rviz's own marker checks (marker_utils.cpp) ported to Python."""
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from bi_intent.dataset import SceneObject
from bi_intent.models import DiscreteBN, MODALITIES, N_STATES
from bi_intent.ros import rep155

TEST_DIR = Path(__file__).resolve().parent
PKG_DIR = TEST_DIR.parent
REPO = PKG_DIR.parents[1]
NAMES = ("cereal", "milk", "banana")
POSITIONS = {"cereal": (0.55, 0.30, 0.05), "milk": (0.55, 0.0, 0.05), "banana": (0.55, -0.30, 0.05)}
AFFORD = {"cereal": "both", "milk": "neutral", "banana": "flexion"}


def objects(names=NAMES):
    return [SceneObject(n, np.array(POSITIONS[n], float), AFFORD[n], np.array([0.08, 0.08, 0.2]))
            for n in names]


def diagonal_model(names=NAMES, strength=20.0):
    """A bayesian_intention DiscreteBN whose counts say: each modality's argmin is the target."""
    n = len(names)
    counts = np.ones((n, n, N_STATES, n))
    for i in range(n):
        counts[i, i, :, i] += strength
    return DiscreteBN("bayesian_intention", MODALITIES, list(names), counts)


def look_at(origin, target, up=(0.0, 0.0, 1.0)):
    """4x4 pose of a gaze_ frame (optical: z forward, x right, y down) at origin facing target."""
    z = np.asarray(target, float) - np.asarray(origin, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, up)          # right of a viewer looking along z with `up` up
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, y, z])
    T[:3, 3] = origin
    return T


HEAD = np.array([1.2, 0.0, 0.45])      # the person stands across the table from the robot


def person_points(target, k, hand_start=(0.95, 0.0, 0.25), step=0.01):
    """Base-frame keypoints of frame k of a reach toward `target` (head looking at it, wrist
    moving toward it by `step` m per frame, palm down)."""
    goal = np.array(POSITIONS[target])
    pts = dict(rep155.face_points(look_at(HEAD, goal), "gaze"))
    start = np.array(hand_start)
    d = (goal - start) / np.linalg.norm(goal - start)
    wrist = start + d * step * k
    hand = np.eye(4)
    hand[:3, :3] = np.column_stack([d, np.cross([0, 0, 1.0], d), [0, 0, 1.0]])
    hand[:3, 3] = wrist
    pts.update(rep155.hand_points(hand, hand, "right"))
    return pts


def camera_pose():
    """base_T_camera of the test scene: a camera 1.6 m in front of the table looking back."""
    T = np.eye(4)
    # optical axes in the base frame: x right = +y, y down = -z, z forward = -x
    T[:3, :3] = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    T[:3, 3] = (1.8, 0.0, 0.6)
    return T


def assert_marker_valid(m):
    """rviz's checks (marker_utils.cpp): finite floats, unit quaternion, non-zero scale, visible
    colour, a frame id; DELETE/DELETEALL need only the frame id."""
    assert m.header.frame_id, f"marker {m.ns}/{m.id} has no frame_id"
    if m.action != m.ADD:
        return
    o = m.pose.orientation
    q = math.sqrt(o.x ** 2 + o.y ** 2 + o.z ** 2 + o.w ** 2)
    assert abs(q - 1.0) < 1e-6, f"marker {m.ns}/{m.id}: quaternion norm {q}"
    vals = [m.pose.position.x, m.pose.position.y, m.pose.position.z, m.scale.x, m.scale.y,
            m.scale.z] + [c for p in m.points for c in (p.x, p.y, p.z)]
    assert all(math.isfinite(v) for v in vals), f"marker {m.ns}/{m.id} has NaN/Inf"
    assert m.scale.x > 0 and m.scale.y > 0 and m.scale.z > 0, f"marker {m.ns}/{m.id}: zero scale"
    assert m.color.a > 0, f"marker {m.ns}/{m.id} is fully transparent"
    if m.type == m.ARROW and m.points:
        assert len(m.points) == 2, f"arrow {m.ns}/{m.id} needs 0 or 2 points"


def run_cli(*args, timeout=300):
    """Run `bin/bi-intent ARGS` (the real command line) and return the CompletedProcess."""
    return subprocess.run([str(REPO / "bin" / "bi-intent"), *map(str, args)], cwd=REPO,
                          capture_output=True, text=True, timeout=timeout,
                          env=dict(os.environ))


def python():
    return sys.executable
