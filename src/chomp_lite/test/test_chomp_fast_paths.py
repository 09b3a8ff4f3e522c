"""The shortcuts of the faster inner loop give the same answers as the plain computations:
the obstacle cost's cluster prefilter, its gradient-free value, the verification's reuse of its
bounds, the IK's shared transforms."""
import numpy as np
import pytest

from chomp_lite.collision_world import RobotCollision, Scene
from chomp_lite.geometry import BoxObstacle, ObstacleSet, SphereObstacle
from chomp_lite.kinematics import Kinematics
from chomp_lite.body_spheres import CLUSTER_SIZE, sphere_clusters
from chomp_lite.obstacle_cost import ObstacleCost


@pytest.fixture(scope="module")
def robot():
    return RobotCollision(Kinematics())


def crowded_scene(robot, rng):
    """Many overlapping person spheres across the arm's reach (like an ellipsoid's cover), a
    table and a box: obstacles of both kinds, some triples inside the hinge, some deep."""
    centres = np.array([0.45, 0.0, 0.35]) + rng.normal(scale=0.12, size=(30, 3))
    spheres = [SphereObstacle(c, rng.uniform(0.04, 0.1), f"p{i}") for i, c in enumerate(centres)]
    boxes = [BoxObstacle(np.array([0.55, 0, -0.025]), np.array([1.6, 1.4, 0.05]), name="table", group="static"),
             BoxObstacle(np.array([0.5, 0.3, 0.1]), np.array([0.1, 0.1, 0.2]), name="box", group="static")]
    return Scene(robot, ObstacleSet(spheres, boxes))


def trajectories(rng, count, n=12):
    for _ in range(count):
        a = np.array([rng.uniform(-1.5, 1.5), -1.6, 1.6, -1.6, -1.57, 0.0]) + rng.normal(scale=0.3, size=6)
        b = np.array([rng.uniform(-1.5, 1.5), -1.6, 1.6, -1.6, -1.57, 0.0]) + rng.normal(scale=0.3, size=6)
        yield a + np.linspace(0, 1, n + 2)[:, None] * (b - a) + np.r_[0, rng.normal(scale=0.1, size=n), 0][:, None]


def brute_force_terms(cost, T, X):
    """Every (waypoint, sphere, obstacle) triple inside the hinge, from all the distances."""
    d, g = cost.obstacles.point_distance(X, grad=True)                       # (N, S, O)
    d = d - cost.radius[None, :, None] - cost.offsets
    mask = cost.scene.pair_mask[cost.robot.spheres.prim]                     # (S, O)
    n, s, o = np.nonzero((d < cost.eps) & mask[None])
    return {(a, b, c): (d[a, b, c], g[a, b, c]) for a, b, c in zip(n, s, o)}


def test_sphere_clusters_partition_the_spheres_by_primitive(robot):
    sp = robot.spheres
    groups = sphere_clusters(sp)
    flat = np.concatenate(groups)
    assert sorted(flat) == list(range(len(sp)))                      # each sphere exactly once
    for g in groups:
        assert 1 <= len(g) <= CLUSTER_SIZE
        assert len(set(sp.prim[g])) == 1                              # one primitive per cluster
    assert len(groups) > len(set(sp.prim))                            # long links were split


def test_prefiltered_terms_are_the_brute_force_ones(robot):
    rng = np.random.default_rng(3)
    scene = crowded_scene(robot, rng)
    person = np.array([o.group != "static" for o in scene.obstacles.items])
    cost = ObstacleCost(scene, np.where(person, 0.035, 0.025), 0.002, 0.07)
    seen = 0
    for traj in trajectories(rng, 6):
        T = robot.kin.body_transforms(traj)
        X = robot.sphere_centers(T)
        want = brute_force_terms(cost, T, X)
        n, o, s, dd, g = cost._env_terms(T, X)
        got = {(a, b, c): (x, y) for a, b, c, x, y in zip(n, s[:, 0], o, dd[:, 0], g[:, 0])}
        assert got.keys() == want.keys()
        for k, (x, y) in got.items():
            assert x == pytest.approx(want[k][0], abs=1e-12)
            assert np.allclose(y, want[k][1], atol=1e-12)
        seen += len(got)
        # per (waypoint, sphere) the obstacles come in increasing order (the sums' order)
        key = n * 10 ** 6 + s[:, 0] * 10 ** 3
        for k in np.unique(key):
            assert np.all(np.diff(o[key == k]) > 0)
    assert seen > 100                                                 # the scene is crowded


def test_value_is_the_cost_and_slack_of_the_full_call(robot):
    rng = np.random.default_rng(4)
    scene = crowded_scene(robot, rng)
    cost = ObstacleCost(scene, np.full(len(scene.obstacles), 0.035), 0.002, 0.07)
    nonzero = 0
    for traj in trajectories(rng, 6):
        c, grad, slack = cost(traj)
        assert cost.value(traj) == (c, slack)
        assert grad.shape == (len(traj) - 2, 6)
        nonzero += c > 0
    assert nonzero


def test_adaptive_verification_reuses_bounds_without_changing_the_verdict(robot):
    # verify_path(adaptive) hands _certify's transforms and bounds to the final check: the
    # result equals a fresh check of the same samples
    rng = np.random.default_rng(5)
    crowded = crowded_scene(robot, rng)
    table = Scene(robot, ObstacleSet([SphereObstacle(np.array([0.3, 0.6, 0.9]), 0.1)], crowded.obstacles.boxes[:1]))
    th = (0.03, 0.02, 0.002)
    outcomes = set()
    for scene in (crowded, table):
        for traj in trajectories(rng, 6, n=6):
            v = scene.verify_path(traj, 0.01, th, adaptive=True)
            Q, env, slf, _ = scene._certify(traj, 0.01, th)
            assert v == scene.check(Q[env], th, Q_self=Q[slf])
            outcomes.add(v.person_distance > th[0] and v.static_distance > th[1])
    # and with no obstacles at all (empty bounds)
    empty = Scene(robot, ObstacleSet([], []))
    traj = next(trajectories(rng, 1, n=6))
    v = empty.verify_path(traj, 0.01, th, adaptive=True)
    assert np.isinf(v.person_distance) and np.isinf(v.static_distance)
    full = empty.verify_path(traj, 0.01, th)
    assert v.self_distance == pytest.approx(full.self_distance, abs=0.01)   # SELF_REPORT_TOLERANCE
    assert (v.self_distance > th[2]) == (full.self_distance > th[2])
    assert outcomes == {True, False}                                  # both verdicts exercised


def test_ik_many_matches_the_jacobian_and_pose_of_its_own_transforms(robot):
    kin = robot.kin
    rng = np.random.default_rng(6)
    q = rng.uniform(-1.0, 1.0, (4, 6))
    T = kin.body_transforms(q)
    assert np.array_equal(kin._jacobian_at(T, "tcp"), kin.jacobian(q, "tcp"))
    # IK of reachable poses converges back onto them
    target = kin.link_pose(q, "tcp")
    sol, ok = kin.ik_many(target, q + rng.normal(scale=0.05, size=q.shape))
    assert ok.all()
    assert np.allclose(kin.link_pose(sol, "tcp"), target, atol=1e-5)
