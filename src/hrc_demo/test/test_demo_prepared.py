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


# ---------------------------------------------------------------- the obstacle a claim brings
def _policy_obstacle(wrist, target_name, targets, p=0.9):
    from ur5_virtual_obstacle.policy import ObstaclePolicy
    return ObstaclePolicy().decide(0.0, wrist, target_name, p, targets)


TARGETS = {"milk": np.array([0.55, 0.30, 0.12]), "banana": np.array([0.55, 0.0, 0.02])}


def test_claim_spheres_are_obstacle_node_s_ellipsoid_grown_by_the_margin():
    wrist = np.array([0.95, 0.2, 0.15])
    ob = _policy_obstacle(wrist, "milk", TARGETS)
    got = prep.claim_spheres(wrist, TARGETS["milk"])
    assert len(got) == len(ob.spheres.radii)
    assert np.allclose([c for c, _ in got], ob.spheres.centers)
    assert np.allclose([r for _, r in got], ob.spheres.radii + prep.CLAIM_MARGIN)
    plain = prep.claim_spheres(wrist, TARGETS["milk"], margin=0.0)
    assert np.allclose([r for _, r in plain], ob.spheres.radii)


def test_the_wrist_is_read_back_from_the_obstacle_it_was_built_from():
    from ur5_virtual_obstacle.policy import KIND_NONE
    wrist = np.array([0.95, 0.2, 0.15])
    ob = _policy_obstacle(wrist, "milk", TARGETS)
    e = ob.ellipsoid
    args = (e.center, e.semi_axes, e.rotation)
    assert np.allclose(prep.wrist_of(ob.kind, "milk", *args, TARGETS), wrist)
    assert np.allclose(prep.wrist_of(ob.kind, "milk", *args, {}), wrist)   # not floored: c - a x
    near = TARGETS["milk"] + [0.05, 0.0, 0.0]                                # a floored: only 2c - T
    ob2 = _policy_obstacle(near, "milk", TARGETS)
    e2 = ob2.ellipsoid
    assert np.allclose(prep.wrist_of(ob2.kind, "milk", e2.center, e2.semi_axes, e2.rotation,
                                     TARGETS), near)
    hand = _policy_obstacle(wrist, "milk", TARGETS, p=0.3)                  # not confident
    h = hand.ellipsoid
    assert np.allclose(prep.wrist_of(hand.kind, "", h.center, h.semi_axes, h.rotation, TARGETS),
                       wrist)
    assert prep.wrist_of(KIND_NONE, "", np.zeros(3), np.zeros(3), np.eye(3), TARGETS) is None


def test_a_failed_preparation_is_tried_against_the_fallback_spheres():
    st, seen = PreparedPlans(), []
    grown, plain = [((0.5, 0.0, 0.3), 0.13)], [((0.5, 0.0, 0.3), 0.1)]

    def plan(start, goal, spheres):
        seen.append(spheres[0][1])
        return None if spheres[0][1] > 0.12 else np.linspace(start, goal, 3)

    assert prepare_one(st, [("banana", GOAL)], START, grown, 0.0, plan,
                       lambda goal, sph: plain) == "banana"
    assert seen == [0.13, 0.1] and st.take("banana", GOAL, START, 0.0) is not None
    seen.clear()
    assert prepare_one(st, [("cereal", GOAL)], START, plain, 0.0, plan, None) == "cereal"
    assert seen == [0.1]                          # it planned: no second try
    seen.clear()
    prepare_one(st, [("milk", GOAL)], START, grown, 0.0, plan, lambda goal, sph: sph)
    assert seen == [0.13]                         # the same spheres: not tried again


def test_the_second_try_leaves_out_the_spheres_about_the_goal():
    tcp = np.array([0.55, 0.0, 0.14])
    near = (tcp + [0.1, 0.0, 0.0], 0.04)                       # 10 cm off: within r + reach
    far = (tcp + [0.0, 0.4, 0.0], 0.04)
    assert prep.away_from([near, far], tcp) == [far]
    assert prep.away_from([near, far], tcp, reach=0.05) == [near, far]


def test_the_motions_home_match_a_goal_that_moved_with_the_wrist_roll():
    st = PreparedPlans()
    wanted = [(prep.WAIT, GOAL)]
    prepare_one(st, wanted, START, [], 0.0, lambda s, g, sp: np.linspace(s, g, 3))
    rolled = GOAL + [0, 0, 0, 0, 0, 0.2]
    assert st.take(prep.WAIT, rolled, START, 0.1) is not None
    assert st.take(prep.WAIT, GOAL + [0, 0, 0, 0, 0, prep.GOAL_TOLERANCE + 0.05], START, 0.1) is None
    prepare_one(st, [("banana", GOAL)], START, [], 0.0, lambda s, g, sp: np.linspace(s, g, 3))
    assert st.take("banana", rolled, START, 0.1) is None       # a subtask's goal: exact


def test_a_plan_prepared_for_the_claim_s_obstacle_passes_its_check_with_no_iteration(lib, poses):
    """The demo's case in the library: the robot heading for the milk, the wrist on its way
    there; planned against claim_spheres, the banana's approach passes the check against the
    obstacle of a wrist 4 cm further along (and 1 cm off) the line, from a start further on
    the way to the milk."""
    home = np.asarray(poses.home, float)
    goal = np.asarray(poses.grasp["banana"][0], float)
    milk = poses.targets["milk"]
    w0 = np.array([0.95, 0.25, 0.15])
    on_the_way = np.asarray(poses.grasp["milk"][0], float) - home
    start = home + 0.5 * on_the_way
    ahead = lib.planner.plan(start, goal, spheres=prep.claim_spheres(w0, milk), time_limit=2.0)
    assert ahead.success
    w1 = w0 + 0.04 * (milk - w0) / np.linalg.norm(milk - w0) + [0.0, 0.0, 0.01]
    now = prep.claim_spheres(w1, milk, margin=0.0)
    later = start + 0.05 * on_the_way
    assert np.abs(later - start).max() > 0.03
    r = lib.planner.plan(later, goal, spheres=now, warm_start=ahead.trajectory,
                         exclude_static=("banana",))
    assert r.success and r.iterations == 0
    assert r.person_clearance > lib.planner.params.min_clearance


def test_a_plan_is_made_again_when_the_wrist_it_was_planned_for_moved_on():
    st = PreparedPlans()
    basis = np.r_[0.9, 0.2, 0.1, 0.55, 0.3, 0.12]          # wrist, then the object
    st.put("banana", GOAL, START, W, t=0.0, basis=basis)
    assert not st.stale("banana", GOAL, START, 0.1, basis + 0.01)
    assert st.stale("banana", GOAL, START, 0.1, basis + [prep.BASIS_OFFSET + 0.01, 0, 0, 0, 0, 0])
    assert st.stale("banana", GOAL, START, 0.1, None)        # the person left
    st.put("cereal", GOAL, START, W, t=0.0)                   # planned with nobody in view
    assert not st.stale("cereal", GOAL, START, 0.1)
    assert st.stale("cereal", GOAL, START, 0.1, basis)        # the person came into view

