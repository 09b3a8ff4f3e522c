"""The obstacle check's certificate (hrc_demo.planning._Checker.valid): a rest of a path verified
clear of the person's spheres by the strict margin answers later checks whose spheres lie inside
the verified ones grown by CERT_SLACK, without a check; it never says valid where a fresh check
says invalid. Real chomp_lite scenes, no ROS."""
import numpy as np
import pytest

import bi_tabletop as tt
from hrc_demo.planning import LibraryPlanner
from hrc_demo.poses import task_poses


@pytest.fixture(scope="module")
def approach():
    lib = LibraryPlanner(time_limit=1.0)
    poses = task_poses()
    r = lib.plan(poses.home, poses.grasp["milk"][0], [])
    assert r.success
    return lib, r.path


def fresh(path, t, spheres, q):
    """The same question to a checker with no certificate."""
    return LibraryPlanner(time_limit=1.0).valid(path, t, spheres, q)


def refuse(*_a, **_k):
    raise AssertionError("a scene was built: the certificate did not answer")


def test_a_hand_that_moves_less_than_the_slack_needs_no_check(approach):
    lib, path = approach
    hand = np.array([0.75, -0.55, 0.35])            # far from the milk's approach
    q0 = path.positions[0]
    lib._cert = None
    assert lib.valid(path, 0.0, [(hand, 0.06)], q0) is True
    assert lib._cert is not None and lib._cert[0] is path
    build, lib.planner.build_scene = lib.planner.build_scene, refuse
    try:
        lib._scenes.clear()
        moved = hand + [0.012, -0.008, 0.005]                # 1.5 cm: inside the grown sphere
        assert lib.valid(path, 0.0, [(moved, 0.06)], q0) is True
        # later along the same path, the robot on it: still answered without a scene
        t = 0.5 * path.duration
        q_t = np.array([np.interp(t, path.times, path.positions[:, j]) for j in range(6)])
        assert lib.valid(path, t, [(moved, 0.06)], q_t) is True
    finally:
        lib.planner.build_scene = build


def test_beyond_the_slack_or_off_the_path_the_check_is_made(approach):
    lib, path = approach
    hand = np.array([0.75, -0.55, 0.35])
    q0 = path.positions[0]
    lib._cert = None
    assert lib.valid(path, 0.0, [(hand, 0.06)], q0) is True
    calls = []
    build = lib.planner.build_scene
    lib.planner.build_scene = lambda *a, **k: calls.append(1) or build(*a, **k)
    try:
        lib._scenes.clear()
        assert lib.valid(path, 0.0, [(hand + [0.04, 0, 0], 0.06)], q0) is True   # 4 cm: checked
        assert len(calls) == 1
        lib._cert = None
        assert lib.valid(path, 0.0, [(hand, 0.06)], q0) is True         # certified again
        lib._scenes.clear()
        calls.clear()
        assert lib.valid(path, 0.0, [(hand, 0.06)], q0 + 0.05) is True   # robot off its path
        assert len(calls) == 1
        # a grown sphere is not inside the verified one: checked, and found cutting the path
        pre = np.array(tt.pregrasp_pose("milk")[:3, 3])
        lib._cert = (path, 0, (np.array([pre]), np.array([0.01])))   # as if verified tiny
        lib._scenes.clear()
        assert lib.valid(path, 0.0, [(pre, 0.15)], q0) is False
    finally:
        lib.planner.build_scene = build


def test_the_certificate_never_says_valid_where_a_fresh_check_does_not(approach):
    """Seeded random walks of a hand sphere about the approach: every answer with the
    certificate equals a fresh checker's, and the certificate answered some of them."""
    lib, path = approach
    rng = np.random.default_rng(7)
    mid = path.positions[len(path.positions) // 2]
    tcp = np.array(lib.planner.kin.link_pose(mid, "tcp")[:3, 3])
    answered = lib.certified
    for walk in range(6):
        lib._cert = None
        centre = tcp + rng.uniform(-0.25, 0.25, 3) + [0.0, 0.0, 0.1]
        radius = float(rng.uniform(0.04, 0.1))
        for step in range(8):
            centre = centre + rng.normal(0.0, 0.012, 3)
            t = min(path.duration, 0.1 * step * path.duration)
            q = np.array([np.interp(t, path.times, path.positions[:, j]) for j in range(6)])
            got = lib.valid(path, t, [(centre, radius)], q)
            assert got == fresh(path, t, [(centre, radius)], q), (walk, step)
    assert lib.certified > answered          # the certificate answered some of them
