"""hrc_demo.poses: the task's joint poses from bi_robot.ik; every pose on the home branch, the
drops keep the grasp's footprint, and the set-down spots fit the simulator's drop zone."""
import inspect

import numpy as np
import pytest

import bi_tabletop as tt
from bi_geometry.quaternions import quaternion_xyzw_to_matrix
from bi_robot.ik import TopDownIK, same_branch
from hrc_demo.poses import DROP_OFFSETS, carried_object_boxes, drop_spot, task_poses
from hrc_sim.simulator import Simulator


@pytest.fixture(scope="module")
def poses():
    return task_poses()


def yaw(ik, q):
    R = quaternion_xyzw_to_matrix(ik.fk(q)[1])
    return float(np.arctan2(R[1, 0], R[0, 0]))


def test_every_pose_is_on_the_home_branch_and_the_drop_keeps_the_footprint(poses):
    ik = TopDownIK(rest=tt.HOME_Q)
    for name in tt.OBJECT_NAMES:
        q_pre, q_grasp = poses.grasp[name]
        for q in (q_pre, q_grasp, poses.drop[name]):
            assert same_branch(q, poses.home), name
        turn = (yaw(ik, poses.drop[name]) - yaw(ik, q_grasp)) % np.pi
        assert min(turn, np.pi - turn) < 1e-3, name              # yaw modulo a half turn
        spot = drop_spot(name)
        np.testing.assert_allclose(ik.fk(poses.drop[name])[0][:2], spot[:2], atol=2e-3)


def test_the_spots_beside_the_bowl_fit_the_drop_zone_and_leave_room(poses):
    mx, my = inspect.signature(Simulator).parameters["drop_zone_margin"].default
    bowl, half = np.array(tt.BOWL_POSITION), np.array(tt.BOWL_SIZE) / 2
    lo, hi = bowl[:2] - half[:2] - (mx, my), bowl[:2] + half[:2] + (mx, my)
    boxes = [(bowl[:2] - half[:2], bowl[:2] + half[:2])]
    for name, off in DROP_OFFSETS.items():
        c, h = drop_spot(name)[:2], np.array(tt.OBJECT_SIZES[name][:2]) / 2
        assert np.all(lo <= c) and np.all(c <= hi), name         # the centre in the zone
        if off == (0.0, 0.0):
            continue
        for a, b in boxes:                                        # no overlap, 3 cm between
            assert np.any((c - h > b + 0.03) | (c + h < a - 0.03)), name
        boxes.append((c - h, c + h))


def test_a_carried_object_avoids_the_others_where_they_stand_and_where_they_are_set_down():
    size = np.array(tt.OBJECT_SIZES["banana"])
    boxes = carried_object_boxes("banana", size, 0.01)
    centres = [tuple(np.round(c[:2], 3)) for c, _ in boxes]
    assert tuple(np.round(tt.OBJECT_POSITIONS["cereal"][:2], 3)) in centres
    assert tuple(np.round(drop_spot("cereal")[:2], 3)) in centres
    assert tuple(np.round(drop_spot("milk")[:2], 3)) not in centres    # in the bowl: not crossed
