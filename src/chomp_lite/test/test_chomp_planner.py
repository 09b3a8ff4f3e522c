"""The planner: verified results, warm starts, restarts, and every bad input answered."""
import os

import numpy as np
import pytest

import bi_tabletop as tt
from chomp_lite.failures import PlanFailure
from chomp_lite.make_scenarios import pregrasp_configs
from chomp_lite.parameters import ChompParameters
from chomp_lite.planner import Planner
from chomp_lite.scenarios import load_scenarios

SCENARIOS = os.path.join(os.path.dirname(__file__), "..", "config", "scenarios.yaml")


@pytest.fixture(scope="module")
def planner():
    return Planner(ChompParameters(planning_time_limit=3.0))


@pytest.fixture(scope="module")
def scenarios():
    return {s.name: s for s in load_scenarios(SCENARIOS)}


@pytest.fixture(scope="module")
def configs(planner):
    return pregrasp_configs(planner.kin)


def dense_person_clearance(planner, traj, spheres):
    return planner.build_scene(spheres).verify_path(traj, 0.005, (-np.inf,) * 3).person_distance


def test_plans_around_the_person_and_verifies(planner, scenarios):
    sc = scenarios["milk_to_cereal_person_banana"]
    spheres, boxes = sc.spheres_and_boxes(0)
    straight = np.vstack([sc.start, sc.goal])
    assert dense_person_clearance(planner, straight, spheres) < 0       # the straight path cuts
    r = planner.plan(sc.start, sc.goal, spheres, boxes)
    assert r.success, r.reason
    assert r.code is PlanFailure.NONE
    np.testing.assert_allclose(r.trajectory[0], sc.start)
    np.testing.assert_allclose(r.trajectory[-1], sc.goal)
    assert np.all(r.trajectory >= planner.kin.lower) and np.all(r.trajectory <= planner.kin.upper)
    # an independent, finer check than the planner's own
    assert dense_person_clearance(planner, r.trajectory, spheres) >= planner.params.min_clearance
    assert r.min_clearance == pytest.approx(min(r.person_clearance, r.static_clearance))
    assert r.static_clearance > 0 and r.self_distance > 0
    assert np.all(np.diff(r.times) > 0) and r.times[0] == 0
    np.testing.assert_allclose(r.velocities[[0, -1]], 0, atol=1e-9)
    vmax = planner.params.velocity_scaling * planner.kin.max_velocity
    assert np.all(np.abs(r.velocities) <= vmax * 1.05)
    assert r.path_length >= np.linalg.norm(sc.goal - sc.start)


def test_warm_start_replans_in_fewer_iterations(planner, scenarios):
    sc = scenarios["bowl_to_milk_person_cereal_moving"]
    sp0, bx = sc.spheres_and_boxes(0)
    cold = planner.plan(sc.start, sc.goal, sp0, bx)
    assert cold.success, cold.reason
    sp1, _ = sc.spheres_and_boxes(2)          # the person moved 4 cm
    warm = planner.plan(sc.start, sc.goal, sp1, bx, warm_start=cold.trajectory)
    again = planner.plan(sc.start, sc.goal, sp1, bx)
    assert warm.success and again.success
    assert warm.warm_started and not again.warm_started
    assert warm.iterations < again.iterations or warm.iterations <= 1
    assert dense_person_clearance(planner, warm.trajectory, sp1) >= planner.params.min_clearance


def test_restarts_escape_where_the_straight_start_fails(planner, configs):
    # a sphere on the straight path where the descent from the straight line stalls (found by
    # a search over spheres along the scenarios' legs); seeded restarts get around it
    q0, q1 = configs["bowl"], configs["milk"]
    spheres = [((0.528, -0.163, 0.439), 0.122)]
    no_restart = Planner(ChompParameters(enable_failure_recovery=False, homotopy_inits=False,
                                         sampled_fallback=0), kinematics=planner.kin)
    r0 = no_restart.plan(q0, q1, spheres)
    assert not r0.success and "attempt 1 (straight)" in r0.reason
    pl = Planner(ChompParameters(seed=1, planning_time_limit=3.0), kinematics=planner.kin)
    r = pl.plan(q0, q1, spheres)
    assert r.success, r.reason
    assert r.attempts > 1
    assert dense_person_clearance(pl, r.trajectory, spheres) >= pl.params.min_clearance


def test_failed_plan_is_never_a_colliding_success(planner, configs):
    # walls across the workspace between the bowl and the milk, on both sides of the base:
    # start and goal are free, every path is blocked
    from chomp_lite.geometry import BoxObstacle
    walls = [BoxObstacle(np.array([0.75, -0.2, 0.6]), np.array([1.1, 0.04, 1.4]), name="wall_front"),
             BoxObstacle(np.array([-0.75, -0.2, 0.6]), np.array([1.1, 0.04, 1.4]), name="wall_back")]
    q0, q1 = configs["bowl"], configs["milk"]
    scene = planner.build_scene([], walls)
    assert scene.check(q0).static_distance > 0.01 and scene.check(q1).static_distance > 0.01
    pl = Planner(ChompParameters(planning_time_limit=0.5, max_recovery_attempts=3), kinematics=planner.kin)
    r = pl.plan(q0, q1, boxes=walls)
    assert not r.success
    assert len(r.trajectory) == 0 and "no verified trajectory" in r.reason
    assert r.code in (PlanFailure.TIMEOUT, PlanFailure.NO_VERIFIED_PATH)
    assert (r.code is PlanFailure.TIMEOUT) == ("time limit" in r.reason)
    # and a budget too small to clear the person: refused, not returned half-done
    sc_sph = [((0.528, -0.163, 0.439), 0.122)]
    tiny = Planner(ChompParameters(max_iterations=1, enable_failure_recovery=False, homotopy_inits=False,
                                   sampled_fallback=0), kinematics=planner.kin)
    r = tiny.plan(q0, q1, sc_sph)
    assert not r.success and "short of the clearances" in r.reason
    assert r.code is PlanFailure.NO_VERIFIED_PATH and r.code.retry_may_help


# ---------------------------------------------------------------- bad input, each with a reason
def test_nan_in_request(planner, configs):
    q = configs["milk"].copy()
    q[3] = np.nan
    r = planner.plan(q, configs["cereal"])
    assert not r.success and "NaN" in r.reason and "wrist_1_joint" in r.reason
    assert r.code is PlanFailure.BAD_INPUT and not r.code.retry_may_help
    r = planner.plan(configs["milk"], configs["cereal"], [((0.5, np.nan, 0.2), 0.1)])
    assert not r.success and "spheres[0]" in r.reason
    assert r.code is PlanFailure.BAD_OBSTACLE
    r = planner.plan(configs["milk"], configs["cereal"], [((0.5, 0.0, 0.2), np.nan)])
    assert not r.success and "radius" in r.reason


def test_wrong_sizes(planner, configs):
    r = planner.plan([0.0] * 5, configs["cereal"])
    assert not r.success and "start has 5 values" in r.reason
    assert r.code is PlanFailure.BAD_INPUT


def test_goal_outside_joint_limits(planner, configs):
    g = configs["cereal"].copy()
    g[2] = 3.5                                  # elbow limit is +-pi
    r = planner.plan(configs["milk"], g)
    assert not r.success and "goal outside joint limits" in r.reason and "elbow_joint" in r.reason
    assert r.code is PlanFailure.GOAL_OUT_OF_LIMITS and r.code.endpoint == "goal"
    r = planner.plan(g, configs["milk"])
    assert r.code is PlanFailure.START_OUT_OF_LIMITS and "start outside" in r.reason


def test_goal_unreachable_in_the_table(planner, configs):
    target = tt.pregrasp_pose("banana")
    target[2, 3] = -0.05                         # tcp under the table top
    g, _ = planner.kin.ik(target, configs["banana"])
    r = planner.plan(configs["milk"], g)
    assert not r.success and "goal in collision" in r.reason and "unreachable" in r.reason
    assert r.code is PlanFailure.GOAL_IN_COLLISION_STATIC


def test_start_in_collision_with_an_object(planner, configs):
    target = tt.pregrasp_pose("milk")
    target[2, 3] = tt.OBJECT_POSITIONS["milk"][2]          # gripper inside the milk jug
    q, _ = planner.kin.ik(target, configs["milk"])
    r = planner.plan(q, configs["cereal"])
    assert not r.success and "start in collision" in r.reason and "milk" in r.reason
    assert r.code is PlanFailure.START_IN_COLLISION_STATIC and not r.code.involves_person


def test_obstacle_enclosing_the_start(planner, configs):
    tcp = planner.kin.link_pose(configs["milk"], "tcp")[:3, 3]
    r = planner.plan(configs["milk"], configs["cereal"], [(tcp, 0.25)])
    assert not r.success and "encloses the start" in r.reason and "spheres[0]" in r.reason
    assert r.code is PlanFailure.START_IN_COLLISION_PERSON and r.code.involves_person
    r = planner.plan(configs["cereal"], configs["milk"], [(tcp, 0.25)])
    assert r.code is PlanFailure.GOAL_IN_COLLISION_PERSON and "encloses the goal" in r.reason


def test_empty_obstacle_list_plans_against_the_static_world(planner, configs):
    # no person: the table and objects are still avoided and the result verified
    r = planner.plan(configs["bowl"], configs["milk"], [])
    assert r.success, r.reason
    assert np.isinf(r.person_clearance) and r.static_clearance >= planner.params.static_clearance


def test_bad_box_and_warm_start(planner, configs):
    r = planner.plan(configs["bowl"], configs["milk"], boxes=[((0.5, 0, 0.2), (0.1, -0.1, 0.1))])
    assert not r.success and "boxes[0]" in r.reason and "size" in r.reason
    assert r.code is PlanFailure.BAD_OBSTACLE
    r = planner.plan(configs["bowl"], configs["milk"], warm_start=np.zeros((3, 5)))
    assert not r.success and "warm_start" in r.reason
    assert r.code is PlanFailure.BAD_INPUT
    r = planner.plan(configs["bowl"], configs["milk"], exclude_static=["toaster"])
    assert not r.success and "toaster" in r.reason
    assert r.code is PlanFailure.BAD_OBSTACLE


def test_self_collision_has_its_code(planner, configs):
    # upper arm straight up, elbow folded back: the forearm lies in the upper arm (table clear)
    q = np.array([0.0, -1.571, 3.0, 0.0, 0.0, 0.0])
    v = planner.build_scene().check(q, (0.0, 0.0, 0.0))
    assert v.static_distance > 0 and v.self_distance < 0
    r = planner.plan(configs["cereal"], q)
    assert r.code is PlanFailure.GOAL_SELF_COLLISION and "goal in self-collision" in r.reason
    r = planner.plan(q, configs["cereal"])
    assert r.code is PlanFailure.START_SELF_COLLISION and r.code.endpoint == "start"
