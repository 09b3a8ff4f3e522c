"""The paper's tabletop layout (section IV-C), in the UR5's base_link frame (metres, x forward).

One home for these numbers: the planner's world, the benchmark scenarios and the pybullet
simulator (hrc_sim) all import them.

- The UR5 stands at one end of a table; base_link is on the table top (z = 0), x points along
  the table toward the person, who stands at the far end (around x = PERSON_X) facing -x.
- Three objects the person may reach for stand on a line across the table, 12 inches
  (0.3048 m) apart, in front of the robot: cereal box (y < 0), banana (centre), milk jug (y > 0).
- The bowl, the drop location of the robot's task, is beside the robot's base.

Each object is given by the centre of its bounding box and its size (x, y, z); the banana is a
low box, the milk jug a box around the jug. ``OBJECT_POSITIONS`` are the points the intent
model uses as targets (the bounding box centres).
"""

import numpy as np

OBJECT_SPACING = 0.3048            # 12 inches, the paper's horizontal separation
TABLE_TOP_Z = 0.0                  # base_link stands on the table top
TABLE_SIZE = (1.60, 1.40, 0.05)    # x (length), y (width), thickness
TABLE_CENTER = (0.55, 0.0, TABLE_TOP_Z - TABLE_SIZE[2] / 2)   # spans x in [-0.25, 1.35]
OBJECT_ROW_X = 0.55                # the objects' line across the table

OBJECT_SIZES = {
    "cereal": (0.07, 0.19, 0.28),
    "banana": (0.07, 0.18, 0.04),
    "milk": (0.10, 0.10, 0.24),
}
OBJECT_NAMES = ("cereal", "banana", "milk")
OBJECT_POSITIONS = {   # bounding-box centres
    "cereal": (OBJECT_ROW_X, -OBJECT_SPACING, TABLE_TOP_Z + OBJECT_SIZES["cereal"][2] / 2),
    "banana": (OBJECT_ROW_X, 0.0, TABLE_TOP_Z + OBJECT_SIZES["banana"][2] / 2),
    "milk": (OBJECT_ROW_X, OBJECT_SPACING, TABLE_TOP_Z + OBJECT_SIZES["milk"][2] / 2),
}
OBJECT_AFFORDANCES = {"cereal": "both", "banana": "flexion", "milk": "neutral"}

BOWL_NAME = "bowl"
BOWL_SIZE = (0.16, 0.16, 0.07)
BOWL_POSITION = (0.10, -0.42, TABLE_TOP_Z + BOWL_SIZE[2] / 2)   # beside the base, drop location

PERSON_X = 1.30                    # where the person stands (far end of the table)
PERSON_SHOULDER = (1.25, -0.20, 0.45)   # right shoulder of a person facing -x, above the table
PERSON_WRIST_REST = (1.05, -0.10, 0.18)  # the working wrist resting before a reach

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
