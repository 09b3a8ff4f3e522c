"""S, S_p and each of its terms against cases computed by hand from the published figures."""
import dataclasses
import math

import numpy as np
import pytest

from bi_person.body import Capsule
from bi_safety.params import SsmParams
from bi_safety.separation import (ArmModel, SafetyInputError, protective_distance, speed_scale,
                                  stop_time)

V_REF = 183.0 * math.pi / 180.0          # the UR5 manual's joint speed of table A.1, rad/s


@pytest.fixture(scope="module")
def arm():
    return ArmModel()


def ball(center, radius=0.05, name="hand"):
    c = np.asarray(center, float)
    return Capsule(name, c, c.copy(), radius)


def test_decelerations_come_from_the_ur5_stop_table():
    a = SsmParams().decelerations()
    assert a[0] == pytest.approx(V_REF / 0.244)
    assert a[1] == pytest.approx(V_REF / 0.530)
    assert a[2] == pytest.approx(V_REF / 0.164)
    assert a[3:] == pytest.approx([V_REF / 0.530] * 3)     # wrists: the slowest published joint


def test_stop_time_is_the_slowest_joint_at_the_published_deceleration():
    p = SsmParams()
    assert stop_time([V_REF, 0, 0, 0, 0, 0], p) == pytest.approx(0.244)   # the table's own case
    assert stop_time([0, 1.0, 0, 0, 0, 0], p) == pytest.approx(0.530 / V_REF)
    # joint 0 at 2 rad/s (0.153 s) against wrist 3 at 1 rad/s (0.166 s): the wrist is slower
    assert stop_time([2.0, 0, 0, 0, 0, -1.0], p) == pytest.approx(max(2 * 0.244, 0.530) / V_REF)
    assert stop_time(np.zeros(6), p) == 0.0


def test_each_term_of_the_protective_distance():
    p = SsmParams()
    t = protective_distance(1.6, 0.5, [0, 1.0, 0, 0, 0, 0], p, age=0.05)
    T_s = 0.530 / V_REF                                   # 0.1659 s
    assert t.T_s == pytest.approx(T_s)
    assert t.S_h == pytest.approx(1.6 * (0.1 + T_s + 0.05))   # v_h (T_r + T_s + age)
    assert t.S_r == pytest.approx(0.5 * 0.1)                  # v_r T_r
    assert t.S_s == pytest.approx(0.5 * 0.5 * T_s)            # linear slow-down: v_r T_s / 2
    assert t.C == pytest.approx(0.10)
    assert t.Z_d == pytest.approx(3 * 0.012)
    assert t.Z_r == pytest.approx(0.0001)
    assert t.S_p == pytest.approx(1.6 * (0.15 + T_s) + 0.05 + 0.25 * T_s + 0.1 + 0.036 + 0.0001)
    # a joint state 0.04 s old: the arm may have moved v_r x 0.04 since, on top of S_r
    late = protective_distance(1.6, 0.5, [0, 1.0, 0, 0, 0, 0], p, age=0.05, state_age=0.04)
    assert late.S_r == pytest.approx(0.5 * (0.1 + 0.04))
    assert late.S_p - t.S_p == pytest.approx(0.5 * 0.04)
    # at rest only the person's reaction term and the constants remain
    rest = protective_distance(1.6, 0.0, np.zeros(6), p)
    assert rest.S_p == pytest.approx(0.16 + 0.1 + 0.036 + 0.0001)


def test_the_stop_model_is_on_the_safe_side_of_the_published_distances():
    """At the table's speed the model's stopping angle (a linear slow-down over T_s) is not
    below the measured one for any of the three joints."""
    p = SsmParams()
    for j, (t_pub, d_pub) in enumerate(zip(p.stop_time_s, p.stop_distance_rad)):
        dq = np.zeros(6)
        dq[j] = V_REF
        assert p.stop_distance_factor * V_REF * stop_time(dq, p) >= d_pub


def test_separation_behind_the_base(arm):
    # q = 0: the arm lies along +x; a 5 cm ball 0.5 m behind the base at 5 cm height is nearest
    # to the base's capsule (vertical axis at the origin, radius 7.5 cm)
    s = arm.separation(np.zeros(6), np.zeros(6), [ball([-0.5, 0.0, 0.05])])
    assert s.distance == pytest.approx(0.5 - 0.075 - 0.05)
    assert s.arm_link == "base_link"
    assert s.robot_speed == 0.0
    # base_link is bolted down: joint 0 turning does not move it
    s = arm.separation(np.zeros(6), [1.0, 0, 0, 0, 0, 0], [ball([-0.5, 0.0, 0.05])])
    assert s.robot_speed == 0.0
    # 0.6 m above the base, the top of the shoulder's housing (vertical axis on joint 0's axis,
    # up to z = 0.129, radius 6 cm) is nearest: its axis point stands still under joint 0, its
    # surface moves at 1 rad/s x 6 cm
    s = arm.separation(np.zeros(6), [1.0, 0, 0, 0, 0, 0], [ball([0.0, 0.0, 0.6])])
    assert s.arm_link == "shoulder_link"
    assert s.distance == pytest.approx(0.6 - 0.129 - 0.06 - 0.05, abs=1e-3)
    assert s.robot_speed == pytest.approx(0.06)


def test_separation_beside_the_wrist(arm):
    # beside wrist 1 (axis along y from y=-0.006 at x=0.817, z=0.089, radius 4.5 cm)
    s = arm.separation(np.zeros(6), [1.0, 0, 0, 0, 0, 0], [ball([0.817, -0.3, 0.089])])
    assert s.distance == pytest.approx(0.3 - 0.006 - 0.045 - 0.05, abs=1e-3)   # URDF in mm
    assert s.arm_link == "wrist_1_link"
    # the base turning at +1 rad/s moves that point along +y, away from the person at -y:
    # only the capsule's surface turning (1 rad/s x 4.5 cm) counts toward them
    assert s.robot_speed == pytest.approx(0.045, abs=1e-3)
    # at -1 rad/s it comes at them with its 0.817 m lever, plus the radius
    toward = arm.separation(np.zeros(6), [-1.0, 0, 0, 0, 0, 0], [ball([0.817, -0.3, 0.089])])
    assert toward.robot_speed == pytest.approx(0.817 + 0.045, abs=2e-3)
    # per capsule: every arm capsule has its gap and speed, the nearest pair is their minimum
    assert s.gaps.shape == s.speeds.shape == (len(arm.r),)
    assert s.distance == pytest.approx(s.gaps.min())
    assert np.all(s.speeds >= 0)
    assert np.linalg.norm(s.person_point - s.arm_point) == pytest.approx(s.distance, abs=1e-9)


def test_separation_takes_the_nearest_of_several_capsules(arm):
    far, near = ball([-0.9, 0.0, 0.05], name="head"), ball([-0.5, 0.0, 0.05])
    s = arm.separation(np.zeros(6), np.zeros(6), [far, near])
    assert s.person_part == "hand" and s.distance == pytest.approx(0.375)
    assert arm.separation(np.zeros(6), np.zeros(6), []).distance == math.inf


def test_speed_scale_is_one_far_zero_at_s_p_and_linear_between():
    assert speed_scale(0.5, 0.5, 0.3) == 0.0
    assert speed_scale(0.4, 0.5, 0.3) == 0.0
    assert speed_scale(0.65, 0.5, 0.3) == pytest.approx(0.5)
    assert speed_scale(0.8, 0.5, 0.3) == 1.0
    assert speed_scale(5.0, 0.5, 0.3) == 1.0
    assert speed_scale(math.inf, 0.5, 0.3) == 1.0
    assert speed_scale(math.nan, 0.5, 0.3) == 0.0
    assert speed_scale(1.0, math.nan, 0.3) == 0.0
    xs = np.linspace(0.3, 1.0, 50)
    assert np.all(np.diff([speed_scale(x, 0.5, 0.3) for x in xs]) >= 0)


def test_bad_numbers_are_errors_that_name_the_input(arm):
    p = SsmParams()
    with pytest.raises(SafetyInputError, match="joint velocities"):
        stop_time([0, np.nan, 0, 0, 0, 0], p)
    with pytest.raises(SafetyInputError, match="joint positions"):
        arm.separation([0, 0, np.nan, 0, 0, 0], np.zeros(6), [ball([1, 0, 0])])
    with pytest.raises(SafetyInputError, match="person capsules"):
        arm.separation(np.zeros(6), np.zeros(6), [ball([np.nan, 0, 0])])
    with pytest.raises(SafetyInputError, match="person speed"):
        protective_distance(np.nan, 0.0, np.zeros(6), p)
    with pytest.raises(SafetyInputError, match="joint state age"):
        protective_distance(1.6, 0.0, np.zeros(6), p, state_age=-0.1)


def test_parameters_are_validated_by_name():
    with pytest.raises(ValueError, match="human_speed"):
        SsmParams(human_speed=-1.0)
    with pytest.raises(ValueError, match="reaction_time"):
        SsmParams(reaction_time=math.nan)
    with pytest.raises(ValueError, match="stop_time_s"):
        SsmParams(stop_time_s=(0.2, 0.3))
    with pytest.raises(ValueError, match="stop_category"):
        SsmParams(stop_category=3)
    p = SsmParams(stop_time_s=[0.2, 0.3, 0.1])               # a list becomes a tuple
    assert p.stop_time_s == (0.2, 0.3, 0.1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.human_speed = 2.0


def test_ros_parameters_load_through_the_same_checks():
    from bi_conversions.params import load
    p, rest = load(SsmParams, {"human_speed": 2.0, "stop_time_s": [0.3, 0.6, 0.2], "x": 1}, "src")
    assert p.human_speed == 2.0 and p.stop_time_s == (0.3, 0.6, 0.2) and rest == {"x": 1}
    with pytest.raises(ValueError, match="src: ~stop_time_s"):
        load(SsmParams, {"stop_time_s": [0.3]}, "src")
