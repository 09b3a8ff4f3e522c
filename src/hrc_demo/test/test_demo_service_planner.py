"""The executive node's planner port (ServicePlanner) on the reaction's path, without a master:
its fast checks give the library port's answers, a preempted check stops, the straight line is
taken only with CHOMP's margin."""
import numpy as np
import pytest

import bi_tabletop as tt
from hrc_demo.planning import LibraryPlanner, ServicePlanner
from hrc_demo.poses import task_poses


@pytest.fixture(scope="module")
def ports():
    lib = LibraryPlanner(time_limit=1.0)
    svc = ServicePlanner("/no_such_planner_service", 1.0)   # no call is made in these tests
    return lib, svc, task_poses()


def tcp_at(lib, q):
    return np.array(lib.planner.kin.link_pose(np.asarray(q, float), "tcp")[:3, 3])


def milk_approach(lib, poses):
    r = lib.plan(poses.home, poses.grasp["milk"][0], [])
    assert r.success
    return r.path


def one_by_one(lib, q, spheres):
    """The definition of enclosing, sphere by sphere, no fast path."""
    need = lib.planner.params.min_clearance
    return [i for i, s in enumerate(spheres)
            if lib.planner.build_scene([s]).check(np.asarray(q, float)).person_distance <= need]


def test_enclosing_fast_path_gives_the_sphere_by_sphere_answer(ports):
    lib, svc, poses = ports
    path = milk_approach(lib, poses)
    q = path.positions[len(path.positions) // 2]
    tcp = tcp_at(lib, q)
    pre = np.array(tt.pregrasp_pose("milk")[:3, 3])
    far = [(np.array([0.6, -0.6, 0.3]), 0.05), (np.array([0.7, 0.5, 0.2]), 0.08)]
    cases = [far, far + [(pre, 0.25)], [(pre, 0.25)], far + [(tcp, 0.10)]]
    for spheres in cases:
        for qq in (q, path.positions[-1], poses.home):
            assert svc.enclosing(qq, spheres) == lib.enclosing(qq, spheres) == \
                one_by_one(lib, qq, spheres)
    assert lib.enclosing(path.positions[-1], [(pre, 0.25)]) == [0]   # the inside case is tested


def test_preemptible_check_agrees_and_stops_when_preempted(ports):
    lib, svc, poses = ports
    path = milk_approach(lib, poses)
    pre = np.array(tt.pregrasp_pose("milk")[:3, 3])
    cut = [(pre + [0.0, 0.0, 0.15], 0.08)]          # over the milk: the approach ends in it
    clear = [(np.array([0.6, -0.6, 0.3]), 0.05)]
    q0 = path.positions[0]
    assert lib.valid(path, 0.0, cut, q0) is False and lib.valid(path, 0.0, clear, q0) is True
    svc.preempt = lambda: False
    try:
        for spheres in (cut, clear):
            svc.preempted = False
            assert svc.valid(path, 0.0, spheres, q0) == lib.valid(path, 0.0, spheres, q0)
            assert svc.preempted is False
        svc.preempt = lambda: True                  # a task state waits: stop, keep the motion
        assert svc.valid(path, 0.0, cut, q0) is True and svc.preempted is True
    finally:
        svc.preempt, svc.preempted = None, False
    assert svc.valid(path, 0.0, cut, q0) is False   # not preemptible: the whole check


def test_reaction_plans_take_the_straight_line_only_with_chomps_margin(ports):
    lib, svc, poses = ports
    p = lib.planner.params
    start = milk_approach(lib, poses).positions[10]
    with svc.in_process():
        free = svc.plan(start, poses.home, [])
    assert free.success and free.reason == "straight line"
    # the line itself: every waypoint on the joint-space segment from start to home
    Q, a, b = free.path.positions, np.asarray(start, float), np.asarray(poses.home, float)
    s = (Q - a) @ (b - a) / ((b - a) @ (b - a))
    assert np.allclose(a + s[:, None] * (b - a), Q, atol=1e-9)
    assert np.allclose(free.path.positions[0], start) and np.allclose(free.path.positions[-1],
                                                                      poses.home)
    # a sphere the straight line passes closer than CHOMP's margin (but clear of the planner's
    # minimum): not taken as it is; the answer is an optimised, verified path
    line = np.linspace(np.asarray(start, float), poses.home, 30)
    mid = tcp_at(lib, line[15])
    near = None
    for off in np.arange(0.05, 0.40, 0.01):
        for direction in ([1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, -1]):
            cand = [(mid + off * np.array(direction, float), 0.05)]
            d = lib.planner.build_scene(cand).verify_path(line, p.verify_resolution,
                                                          (-np.inf,) * 3).person_distance
            if p.min_clearance + 0.005 < d < p.collision_clearance - 0.005:
                near = cand
                break
        if near:
            break
    assert near is not None
    with svc.in_process():
        r = svc.plan(start, poses.home, near)
    assert r.success and r.reason != "straight line"
    assert lib.valid(r.path, 0.0, near, start)
    # a goal inside the person's obstacle fails as the library says, no second attempt needed
    pre = np.array(tt.pregrasp_pose("banana")[:3, 3])
    with svc.in_process():
        f = svc.plan(start, poses.grasp["banana"][0], [(pre, 0.15)])
    assert not f.success and "goal in collision" in f.reason


def test_a_goal_inside_the_person_fails_before_the_planner(ports, monkeypatch):
    """The shared scene says so (the library's code); chomp_lite is not asked. A start inside
    the obstacle is left to the planner (the escape's case)."""
    from chomp_lite.failures import PlanFailure
    lib, svc, poses = ports
    start = milk_approach(lib, poses).positions[10]
    pre = np.array(tt.pregrasp_pose("banana")[:3, 3])
    asked = []
    real = svc.planner.plan
    monkeypatch.setattr(svc.planner, "plan", lambda *a, **k: asked.append(1) or real(*a, **k))
    with svc.in_process():
        f = svc.plan(start, poses.grasp["banana"][0], [(pre, 0.15)], ["banana"])
    assert not f.success and f.code is PlanFailure.GOAL_IN_COLLISION_PERSON and asked == []
    assert lib.plan(start, poses.grasp["banana"][0], [(pre, 0.15)], ["banana"]).code is \
        PlanFailure.GOAL_IN_COLLISION_PERSON                      # the library's answer too
    around_start = [(tcp_at(lib, start), 0.15)]
    with svc.in_process():
        svc.plan(start, poses.grasp["banana"][0], around_start, ["banana"])
    assert asked                                                  # the planner decided


def test_prepared_waypoints_are_taken_only_when_they_pass_from_the_start(ports):
    """A reaction offered waypoints planned ahead from a nearby start: a line clear of the
    person by the margin goes first ("straight line": as fast, and no gating); near a sphere
    (closer than the check requires), they are not offered: the answer is verified against the
    sphere all the same. (Taken: the next test.)"""
    lib, svc, poses = ports
    goal = poses.grasp["banana"][0]
    start = np.asarray(poses.home, float) + 0.05
    ahead = lib.planner.plan(poses.home, goal, spheres=[], time_limit=2.0)
    assert ahead.success and len(ahead.trajectory) > 2
    with svc.in_process():
        r = svc.plan(start, goal, [((0.0, -0.9, 0.3), 0.05)], ["banana"], prepared=ahead.trajectory)
    assert r.success and r.reason == "straight line"
    assert np.allclose(r.path.positions[0], start) and np.allclose(r.path.positions[-1], goal)
    for k in range(len(ahead.trajectory) // 4, len(ahead.trajectory) * 3 // 4):
        on_it = [(tcp_at(lib, ahead.trajectory[k]), 0.03)]
        sc = lib.planner.build_scene(on_it)
        if sc.check(np.vstack([start, goal])).person_distance > lib.planner.params.min_clearance:
            break                                       # a sphere on the path, clear of its ends
    else:
        pytest.fail("no sphere on the prepared path clear of its ends")
    with svc.in_process():
        r2 = svc.plan(start, goal, on_it, ["banana"], prepared=ahead.trajectory)
    assert r2.success and r2.reason != "prepared"
    assert lib.valid(r2.path, 0.0, on_it, start)


def test_prepared_waypoints_to_a_goal_at_the_edge_of_the_obstacle_are_taken(ports):
    """The demo's claim: the next pre-grasp 1 cm from the person's obstacle. The planner's check
    then requires just under 1 cm (its requirement lowered to the goal's distance), and so does
    the gate before it: waypoints that keep that are taken with no iteration, verified."""
    lib, svc, poses = ports
    goal = np.asarray(poses.grasp["banana"][0], float)
    start = np.asarray(poses.home, float) + 0.05
    ahead = lib.planner.plan(poses.home, goal, spheres=[], time_limit=2.0)
    assert ahead.success
    centre = tcp_at(lib, goal) + np.array([0.25, 0.0, 0.0])        # beyond the goal, off the path
    d0 = lib.planner.build_scene([(centre, 0.01)]).check(goal).person_distance
    edge = [(centre, 0.01 + d0 - 0.01)]                            # 1 cm from the goal's arm
    d_goal = lib.planner.build_scene(edge).check(goal).person_distance
    assert 0.005 < d_goal < lib.planner.params.min_clearance
    with svc.in_process():
        r = svc.plan(start, goal, edge, ["banana"], prepared=ahead.trajectory)
    assert r.success and r.reason == "prepared"
    assert np.allclose(r.path.positions[0], start) and np.allclose(r.path.positions[-1], goal)
    assert lib.valid(r.path, 0.0, edge, start)


def test_one_configuration_is_checked_once_per_scene(ports):
    """check_config: a reaction's questions about the same start in the same scene cost one
    check; another scene or another configuration is checked again; the memo stays bounded."""
    lib, svc, poses = ports
    spheres = [(np.array([0.6, -0.6, 0.3]), 0.05)]
    scene = svc.scene(spheres)
    calls = []
    real = scene.check
    scene.check = lambda *a, **k: calls.append(1) or real(*a, **k)
    try:
        q = np.array(poses.home, float)
        first = svc.check_config(scene, q)
        assert svc.check_config(scene, q.copy()) is first and len(calls) == 1
        assert svc.enclosing(q, spheres) == [] and len(calls) == 1     # the same answer reused
        svc.check_config(scene, q + 0.01)
        assert len(calls) == 2
        other = svc.planner.build_scene(spheres)
        assert svc.check_config(other, q) is not first
        for k in range(2 * svc.CHECKS_KEPT):
            svc.check_config(scene, q + 0.001 * (k + 2))
        assert len(svc._checks) == svc.CHECKS_KEPT
        assert first.person_distance == real(q).person_distance
    finally:
        del scene.check
