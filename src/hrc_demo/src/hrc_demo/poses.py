"""The task's joint configurations from the tabletop layout, by top-down IK (hrc_sim.ik).

Per object: the pre-grasp (tcp APPROACH_HEIGHT above its top, chomp_lite.tabletop's
pregrasp_pose), the grasp (the simulator's grasp point: GRASP_DEPTH below the top) and the drop
pose (tcp over the object's drop spot, DROP_OFFSETS, so that its bottom is DROP_MARGIN above
the bowl's rim or the table), and the
boxes that keep a held object clear of the others (carried_object_boxes). Each IK
solution is seeded from the previous one along the same vertical, so the arm keeps one branch
(elbow up, wrist down) and a descent is a short joint-space move.
"""
import numpy as np

from chomp_lite import tabletop as tt
from hrc_sim.ik import TopDownIK

from hrc_demo.executive import Poses

GRASP_DEPTH = 0.03
# where each object is put down: the bowl (16 cm wide) holds one; the others are set down beside
# it, in the drop zone the simulator counts as "at the drop location" (hrc_sim in_drop_zone)
DROP_OFFSETS = {"milk": (0.0, 0.0), "banana": (0.17, 0.0), "cereal": (-0.16, 0.0)}
DROP_MARGIN = 0.05



def task_poses(objects=tt.OBJECT_NAMES, ik=None):
    ik = ik or TopDownIK(rest=tt.HOME_Q)
    home = np.array(tt.HOME_Q, float)
    bowl = np.array(tt.BOWL_POSITION, float)
    bowl_top = bowl[2] + tt.BOWL_SIZE[2] / 2
    grasp, drop, carry, held = {}, {}, {}, {}
    for name in objects:
        pre_T = tt.pregrasp_pose(name)
        pos = np.array(tt.OBJECT_POSITIONS[name], float)
        size = np.array(tt.OBJECT_SIZES[name], float)
        top = pos[2] + size[2] / 2
        depth = min(GRASP_DEPTH, size[2] / 2)
        q_pre = ik.solve(pre_T[:3, 3], seed=home)
        q_grasp = ik.solve([pos[0], pos[1], top - depth], seed=q_pre)
        hang = size[2] - depth                     # object below the tcp when held
        dx, dy = DROP_OFFSETS.get(name, (0.0, 0.0))
        base_z = bowl_top if (dx, dy) == (0.0, 0.0) else tt.TABLE_TOP_Z
        q_drop = ik.solve([bowl[0] + dx, bowl[1] + dy, base_z + hang + DROP_MARGIN], seed=home)
        # yaw is free above the bowl: keep the wrist_3 angle of the grasp (no turn in transit)
        q_drop[5] = q_grasp[5]
        grasp[name] = (q_pre, q_grasp)
        drop[name] = q_drop
        carry[name] = carried_object_boxes(name, size, hang)
        held[name] = (float(hang), float(max(size[0], size[1]) / 2))
    return Poses(grasp=grasp, carry=carry, drop=drop, home=home, held=held)


def carried_object_boxes(name, size, hang):
    """Boxes the planner avoids while `name` hangs `hang` m below the tcp: every other object's
    box raised by `hang` and widened by the held object's footprint (the Minkowski sum of the
    box with the held object's box, seen from the tcp). chomp_lite does not model a held
    object; the gripper's links staying clear of these keeps the object clear of the others."""
    out = []
    for other in tt.OBJECT_NAMES:
        if other == name:
            continue
        c = np.array(tt.OBJECT_POSITIONS[other], float)
        s = np.array(tt.OBJECT_SIZES[other], float)
        grown = s + np.array([size[0], size[1], hang])
        out.append((c + np.array([0.0, 0.0, hang / 2]), grown))
    return out
