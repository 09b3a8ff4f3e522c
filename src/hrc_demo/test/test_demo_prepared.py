"""Plans prepared ahead (hrc_demo.prepared) and the check scenes shared by one reaction
(hrc_demo.planning._Checker.scene): the store's rules, the preparing turn, and with the real
chomp_lite planner that a prepared plan is only ever a warm start, verified when it is used."""
import numpy as np
import pytest

from hrc_demo import prepared as prep
from hrc_demo.prepared import PreparedPlans, prepare_one

GOAL = np.full(6, 1.0)
START = np.zeros(6)
W = np.linspace(START, GOAL, 4)


def test_a_plan_is_taken_near_its_start_for_its_goal_while_young():
    st = PreparedPlans()
    st.put("banana", GOAL, START, W, t=10.0)
    assert np.allclose(st.take("banana", GOAL, START + 0.01, 10.1), W)
    assert st.take("milk", GOAL, START, 10.1) is None                       # another subtask
    assert st.take("banana", GOAL + 0.1, START, 10.1) is None               # another goal
    assert st.take("banana", GOAL, START + prep.MAX_START_OFFSET + 0.01, 10.1) is None
    assert st.take("banana", GOAL, START, 10.0 + prep.MAX_AGE + 0.01) is None
    got = st.take("banana", GOAL, START, 10.1)
    got[:] = 0.0                                                            # a copy
    assert np.allclose(st.take("banana", GOAL, START, 10.1), W)


def test_stale_before_it_is_unusable():
    st = PreparedPlans()
    assert st.stale("banana", GOAL, START, 0.0)
    st.put("banana", GOAL, START, W, t=0.0)
    assert not st.stale("banana", GOAL, START, 0.1)
    assert st.stale("banana", GOAL, START + prep.REFRESH_OFFSET + 0.01, 0.1)
    assert st.stale("banana", GOAL, START, prep.REFRESH_AGE + 0.01)
    assert prep.REFRESH_OFFSET < prep.MAX_START_OFFSET and prep.REFRESH_AGE < prep.MAX_AGE


def test_bad_waypoints_are_refused_with_the_subtask_named():
    st = PreparedPlans()
    for bad in (np.zeros((1, 6)), np.zeros((3, 5)), np.full((3, 6), np.nan)):
        with pytest.raises(ValueError, match="banana"):
            st.put("banana", GOAL, START, bad, t=0.0)
    assert len(st) == 0


def test_one_plan_per_turn_the_first_stale_in_order():
    st, calls = PreparedPlans(), []

    def plan(start, goal, spheres):
        calls.append(float(goal[0]))
        return np.linspace(start, goal, 3)

    wanted = [("banana", GOAL), ("cereal", 2 * GOAL)]
    assert prepare_one(st, wanted, START, [], 0.0, plan) == "banana"
    assert prepare_one(st, wanted, START, [], 0.05, plan) == "cereal"
    assert prepare_one(st, wanted, START, [], 0.1, plan) == ""               # both fresh
    assert calls == [1.0, 2.0]
    prepare_one(st, [("cereal", 2 * GOAL)], START, [], 0.15, plan)          # banana not wanted
    assert st.take("banana", GOAL, START, 0.15) is None
    assert st.take("cereal", 2 * GOAL, START, 0.15) is not None


def test_a_failed_plan_lets_the_next_subtask_have_its_turn():
    st = PreparedPlans()
    plan = lambda start, goal, spheres: None if goal[0] == 1.0 else np.linspace(start, goal, 3)
    wanted = [("banana", GOAL), ("cereal", 2 * GOAL)]
    assert prepare_one(st, wanted, START, [], 0.0, plan) == "banana"
    assert st.take("banana", GOAL, START, 0.0) is None                      # failed: nothing to take
    assert prepare_one(st, wanted, START, [], 0.05, plan) == "cereal"
    assert st.take("cereal", 2 * GOAL, START, 0.05) is not None
    assert prepare_one(st, wanted, START, [], 0.05 + prep.REFRESH_AGE, plan) == "banana"


# ---------------------------------------------------------------- with chomp_lite
@pytest.fixture(scope="module")
def lib():
    from hrc_demo.planning import LibraryPlanner
    return LibraryPlanner(time_limit=2.0)


@pytest.fixture(scope="module")
def poses():
    from hrc_demo.poses import task_poses
    return task_poses()


def test_a_prepared_plan_is_verified_from_the_start_it_is_used_from(lib, poses):
    """Planned ahead from home against no person, used 0.05 rad further on: chomp_lite moves
    it onto the start and returns it with no iteration when it passes the dense check; with a
    sphere put on its way meanwhile, the plan used is not it, and clears the sphere."""
    home, goal = np.asarray(poses.home, float), np.asarray(poses.grasp["banana"][0], float)
    ahead = lib.planner.plan(home, goal, spheres=[], time_limit=2.0)
    assert ahead.success
    st = PreparedPlans()
    st.put("banana", goal, home, ahead.trajectory, t=0.0)
    start = home + 0.05
    warm = st.take("banana", goal, start, 0.1)
    r = lib.planner.plan(start, goal, spheres=[], warm_start=warm, exclude_static=("banana",))
    assert r.success and r.iterations == 0 and r.initialization == "warm"
    assert np.allclose(r.trajectory[0], start)
    # a sphere put on the prepared path (around its middle waypoint's tool point)
    mid = ahead.trajectory[len(ahead.trajectory) // 2]
    sphere = [(tuple(np.asarray(lib.planner.kin.link_pose(mid, "tcp"))[:3, 3]), 0.05)]
    scene = lib.planner.build_scene(sphere, exclude_static=("banana",))
    res = lib.planner.params.verify_resolution
    moved = np.vstack([start, warm[1:]])
    assert scene.verify_path(moved, res, (0.0, -np.inf, -np.inf)).person_distance <= 0.0
    plan = lib.plan(start, goal, sphere, ignore=["banana"], warm_start=warm)
    assert plan.success                 # optimised from it: clear of the sphere, verified
    assert scene.verify_path(plan.path.positions, res,
                             (0.0, -np.inf, -np.inf)).person_distance > 0.0


def test_one_scene_per_obstacle_set(lib):
    a = [((0.5, 0.2, 0.3), 0.1), ((0.6, 0.2, 0.3), 0.1)]
    same = [(np.array(c), r) for c, r in a]                 # equal values, another list
    sc = lib.scene(a)
    assert lib.scene(same) is sc
    assert lib.scene(a[:1]) is not sc
    from hrc_demo.planning import SCENES_KEPT
    for k in range(SCENES_KEPT + 1):
        lib.scene([((0.5, 0.2, 0.3 + 0.01 * k), 0.1)])
    assert lib.scene(a) is not sc                          # the oldest went out
    assert len(lib._scenes) <= SCENES_KEPT
    with pytest.raises(ValueError):
        lib.scene([((0.5, 0.2), 0.1)])
