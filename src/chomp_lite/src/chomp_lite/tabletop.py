"""The paper's tabletop layout (section IV-C) for the planner, in the UR5's base_link frame.

The layout numbers themselves (objects, table, bowl, the person's points) have their one home
in the pure-Python package bi_tabletop, which the dataset generator (bi_intent_ros) imports as
well; this module re-exports every one of them unchanged, so the planner's world, the benchmark
scenarios, the pybullet simulator (hrc_sim) and the demo (hrc_demo) keep importing
``chomp_lite.tabletop``. What is the robot's own is defined here: the pre-grasp height, the
task sequence, the home configuration, and the layout as axis-aligned collision boxes.

Each object is given by the centre of its bounding box and its size (x, y, z); the banana is a
low box, the milk jug a box around the jug. ``OBJECT_POSITIONS`` are the points the intent
model uses as targets (the bounding-box centres).
"""

import numpy as np
from bi_tabletop import (BOWL_NAME, BOWL_POSITION, BOWL_SIZE, OBJECT_AFFORDANCES,  # noqa: F401
                         OBJECT_NAMES, OBJECT_POSITIONS, OBJECT_ROW_X, OBJECT_SIZES,
                         OBJECT_SPACING, PERSON_NECK, PERSON_SHOULDER, PERSON_WRIST_REST,
                         PERSON_X, TABLE_CENTER, TABLE_SIZE, TABLE_TOP_Z)

APPROACH_HEIGHT = 0.10             # tcp height above an object's top for a pre-grasp
DEFAULT_TASK_SEQUENCE = ("milk", "banana", "cereal")   # each to the bowl, as in the paper's demo

# A comfortable elbow-up configuration above the table, used as IK seed and home pose.
HOME_Q = (0.0, -1.9, 1.9, -1.571, -1.571, 0.0)


def table_box():
    """(name, centre, size) of the table."""
    return ("table", np.array(TABLE_CENTER, float), np.array(TABLE_SIZE, float))


def static_boxes(include=None, exclude=()):
    """[(name, centre, size)] of the table, the objects and the bowl (axis-aligned boxes).

    ``exclude`` drops named items (an object the robot holds or the person took)."""
    items = [table_box()]
    for n in OBJECT_NAMES:
        items.append((n, np.array(OBJECT_POSITIONS[n], float), np.array(OBJECT_SIZES[n], float)))
    items.append((BOWL_NAME, np.array(BOWL_POSITION, float), np.array(BOWL_SIZE, float)))
    names = {n for n, _, _ in items}
    for n in exclude:
        if n not in names:
            raise ValueError(f"tabletop: cannot exclude unknown item '{n}' (known: {sorted(names)})")
    return [it for it in items if it[0] not in exclude and (include is None or it[0] in include)]


def pregrasp_pose(name):
    """4x4 tcp pose above an object (or the bowl): gripper pointing down, fingers closing along y."""
    if name == BOWL_NAME:
        c, s = np.array(BOWL_POSITION), BOWL_SIZE
    else:
        c, s = np.array(OBJECT_POSITIONS[name]), OBJECT_SIZES[name]
    T = np.eye(4)
    # tcp z down (-z base), tcp x along base x, tcp y along -y: a right-handed frame
    T[:3, :3] = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    T[:3, 3] = c + np.array([0.0, 0.0, s[2] / 2 + APPROACH_HEIGHT])
    return T
