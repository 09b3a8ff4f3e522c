"""The paper's tabletop layout (section IV), in the UR5's base_link frame (metres).

The one home of these numbers: the synthetic dataset generator (bi_intent.generator, whose
scene.yaml gives the intent model its targets), the planner's world and benchmark scenarios
(chomp_lite), the pybullet simulator (hrc_sim) and the demo executive (hrc_demo) all take them
from here, so the objects the robot and the simulated person handle are the intent model's
targets. The numbers are plain tuples; three functions give the robot's side the layout as
numpy geometry (`static_boxes`, `table_box`: axis-aligned collision boxes; `pregrasp_pose`: the
tcp above an object for a top-down grasp). No ROS.

- The UR5 stands at one end of a table; base_link is on the table top (z = 0), x points along
  the table toward the person, y to the person's right (the person faces -x), z up.
- Three objects the person may reach for stand on a line across the table, 12 inches
  (0.3048 m) apart, in front of the robot: cereal box (y < 0), banana (centre), milk jug (y > 0).
- The bowl, the drop location of the robot's task, is beside the robot's base.
- The person (right-handed) leans over the far end of the table: PERSON_NECK is the head's
  pivot, PERSON_SHOULDER the working (right) shoulder, PERSON_WRIST_REST where that wrist rests
  before a reach. The simulator builds the person's body from the replayed dataset keypoints,
  which the generator made from these three points.

Each object is given by the centre of its bounding box and its size (x, y, z); the banana is a
low box lying across the table (long axis along y), the milk jug a box around the jug.
``OBJECT_POSITIONS`` are the points the intent model uses as targets (the bounding-box centres).
"""
import numpy as np

OBJECT_SPACING = 0.3048            # 12 inches, the paper's horizontal separation (IV-B)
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
OBJECT_POSITIONS = {   # bounding-box centres, standing on the table top
    "cereal": (OBJECT_ROW_X, -OBJECT_SPACING, TABLE_TOP_Z + OBJECT_SIZES["cereal"][2] / 2),
    "banana": (OBJECT_ROW_X, 0.0, TABLE_TOP_Z + OBJECT_SIZES["banana"][2] / 2),
    "milk": (OBJECT_ROW_X, OBJECT_SPACING, TABLE_TOP_Z + OBJECT_SIZES["milk"][2] / 2),
}
OBJECT_AFFORDANCES = {"cereal": "both", "banana": "flexion", "milk": "neutral"}

BOWL_NAME = "bowl"
BOWL_SIZE = (0.16, 0.16, 0.07)
BOWL_POSITION = (0.10, -0.42, TABLE_TOP_Z + BOWL_SIZE[2] / 2)   # beside the base, drop location

PERSON_X = 1.30                         # where the person stands (far end of the table)
PERSON_NECK = (1.10, 0.0, 0.52)         # head pivot, 0.52 m above the table top
PERSON_SHOULDER = (1.00, 0.20, 0.35)    # right (working) shoulder: y > 0 for a person facing -x
PERSON_WRIST_REST = (0.85, 0.10, 0.06)  # the working wrist resting on the table before a reach

# The robot's side of the scene
APPROACH_HEIGHT = 0.10             # tcp height above an object's top for a pre-grasp
# A comfortable elbow-up configuration above the table: the task's home pose and IK seed
# (the planner's scenarios start there too)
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
    elif name in OBJECT_POSITIONS:
        c, s = np.array(OBJECT_POSITIONS[name]), OBJECT_SIZES[name]
    else:
        raise ValueError(f"tabletop: no object '{name}' (known: {list(OBJECT_NAMES) + [BOWL_NAME]})")
    T = np.eye(4)
    # tcp z down (-z base), tcp x along base x, tcp y along -y: a right-handed frame
    T[:3, :3] = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    T[:3, 3] = c + np.array([0.0, 0.0, s[2] / 2 + APPROACH_HEIGHT])
    return T


__all__ = [
    "APPROACH_HEIGHT", "BOWL_NAME", "BOWL_POSITION", "BOWL_SIZE", "HOME_Q",
    "OBJECT_AFFORDANCES", "OBJECT_NAMES",
    "OBJECT_POSITIONS", "OBJECT_ROW_X", "OBJECT_SIZES", "OBJECT_SPACING", "PERSON_NECK",
    "PERSON_SHOULDER", "PERSON_WRIST_REST", "PERSON_X", "TABLE_CENTER", "TABLE_SIZE",
    "TABLE_TOP_Z", "pregrasp_pose", "static_boxes", "table_box",
]
