"""The task's joint configurations from the tabletop layout, by top-down IK (bi_robot.ik).

Per object: the pre-grasp (tcp APPROACH_HEIGHT above its top, bi_tabletop's
pregrasp_pose), the grasp (the simulator's grasp point: GRASP_DEPTH below the top) and the drop
pose (tcp over the object's drop spot, DROP_OFFSETS, so that its bottom is DROP_MARGIN above
the bowl's rim or the table), and the
boxes that keep a held object clear of the others (carried_object_boxes). Each IK
solution is seeded from the configuration the arm comes from (the pre-grasp from home, the grasp
from the pre-grasp, the drop from the lift, i.e. the pre-grasp), and bi_robot.ik refuses a
solution on another branch than its seed's, so the arm keeps one branch (elbow up, wrist down)
throughout. The drop's yaw is free up to a half turn: the held box is set down with the
footprint it stood on (its world yaw modulo pi: the banana and the cereal with their long side
along y, side by side on the table), at the half turn that moves the joints least from the lift.
"""
import numpy as np

import bi_tabletop as tt
from bi_robot.ik import TopDownIK

from hrc_demo.executive import Poses

GRASP_DEPTH = 0.03
# where each object is put down: the bowl (16 cm wide) holds one; the others are set down beside
# it, in the drop zone the simulator counts as "at the drop location" (hrc_sim in_drop_zone).
# Both on the side of the bowl facing the objects' row: the way from the cereal to a spot behind
# the bowl (-0.16 m) crossed the bowl, and the planner, which does not know what the robot has
# put in it, dragged the hanging cereal box (25 cm below the tcp) through the milk standing there.
# 15 cm apart, so that the wrist over the banana's spot keeps clear of a cereal box set down
# first (carried_object_boxes has them at these spots too).
DROP_OFFSETS = {"milk": (0.0, 0.0), "banana": (0.15, 0.0), "cereal": (0.30, 0.0)}
DROP_MARGIN = 0.05



def drop_spot(name):
    """(x, y, z) of the surface `name` is set down on: the bowl's rim for the bowl's object,
    the table beside it for the others (DROP_OFFSETS)."""
    bowl = np.array(tt.BOWL_POSITION, float)
    dx, dy = DROP_OFFSETS.get(name, (0.0, 0.0))
    z = bowl[2] + tt.BOWL_SIZE[2] / 2 if (dx, dy) == (0.0, 0.0) else tt.TABLE_TOP_Z
    return np.array([bowl[0] + dx, bowl[1] + dy, z])


def task_poses(objects=tt.OBJECT_NAMES, ik=None):
    ik = ik or TopDownIK(rest=tt.HOME_Q)
    home = np.array(tt.HOME_Q, float)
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
        spot = drop_spot(name)
        q_drop = ik.solve_free_yaw(spot + np.array([0.0, 0.0, hang + DROP_MARGIN]),
                                   ik.fk(q_grasp)[1], seed=q_pre)
        grasp[name] = (q_pre, q_grasp)
        drop[name] = q_drop
        carry[name] = carried_object_boxes(name, size, hang)
        held[name] = (float(hang), float(max(size[0], size[1]) / 2))
    targets = {n: np.array(tt.OBJECT_POSITIONS[n], float) for n in objects}
    return Poses(grasp=grasp, carry=carry, drop=drop, home=home, held=held, targets=targets)


def carried_object_boxes(name, size, hang):
    """Boxes the planner avoids while `name` hangs `hang` m below the tcp: every other object's
    box raised by `hang` and widened by the held object's footprint (the Minkowski sum of the
    box with the held object's box, seen from the tcp), where it stands on the table and, for
    those set down beside the bowl, where the robot may have put it before (drop_spot; the
    planner's world has the objects at their places only). chomp_lite does not model a held
    object; the gripper's links staying clear of these keeps the object clear of the others.
    The bowl's own object is left out: no transport crosses the bowl (DROP_OFFSETS)."""
    out = []
    for other in tt.OBJECT_NAMES:
        if other == name:
            continue
        s = np.array(tt.OBJECT_SIZES[other], float)
        grown = s + np.array([size[0], size[1], hang])
        places = [np.array(tt.OBJECT_POSITIONS[other], float)]
        if DROP_OFFSETS.get(other, (0.0, 0.0)) != (0.0, 0.0):
            places.append(drop_spot(other) + np.array([0.0, 0.0, s[2] / 2]))
        out += [(c + np.array([0.0, 0.0, hang / 2]), grown) for c in places]
    return out
