"""Body spheres cover the FCL geometry; analytic distances and bounds agree with FCL."""
import fcl
import numpy as np
import pytest

from chomp_lite.body_spheres import cover_primitive, robot_primitives
from chomp_lite.collision_world import RobotCollision, Scene, get_collision_fn, get_distance_fn
from chomp_lite.geometry import BoxObstacle, ObstacleSet, SphereObstacle, segment_distance
from chomp_lite.kinematics import Kinematics
from chomp_lite.urdf_model import rpy_matrix


@pytest.fixture(scope="module")
def robot():
    return RobotCollision(Kinematics())


def sample_in_primitive(kind, params, n, rng):
    if kind == "box":
        return (rng.random((n, 3)) - 0.5) * np.asarray(params)
    if kind == "cylinder":
        r, L = params
        ang, rad = rng.uniform(0, 2 * np.pi, n), r * np.sqrt(rng.random(n))
        pts = np.stack([rad * np.cos(ang), rad * np.sin(ang), (rng.random(n) - 0.5) * L], 1)
    else:
        v = rng.normal(size=(n, 3))
        pts = v / np.linalg.norm(v, axis=1)[:, None] * params[0] * rng.random((n, 1)) ** (1 / 3)
    # include the surface, where covering is tightest
    if kind == "cylinder":
        pts[: n // 4, :2] *= r / np.maximum(np.linalg.norm(pts[: n // 4, :2], axis=1), 1e-12)[:, None]
        pts[n // 4: n // 2, 2] = np.sign(pts[n // 4: n // 2, 2]) * L / 2
    return pts


def test_every_link_point_is_inside_its_spheres(robot):
    rng = np.random.default_rng(0)
    sp = robot.spheres
    for i, (link, body, kind, params, T) in enumerate(robot_primitives(robot.kin)):
        pts = sample_in_primitive(kind, params, 4000, rng) @ T[:3, :3].T + T[:3, 3]   # body frame
        mine = sp.prim == i
        d = np.linalg.norm(pts[:, None, :] - sp.local[mine][None], axis=-1) - sp.radius[mine]
        assert np.all(d.min(axis=1) <= 1e-12), f"{link} primitive {i} not covered"


def test_cover_primitive_corners():
    c, r = cover_primitive("box", (0.05, 0.15, 0.06))
    corners = np.array(np.meshgrid(*[[-h, h] for h in (0.025, 0.075, 0.03)])).reshape(3, -1).T
    assert np.all((np.linalg.norm(corners[:, None] - c[None], axis=-1) - r).min(axis=1) <= 1e-12)


def test_point_distances_match_fcl():
    rng = np.random.default_rng(1)
    obs = ObstacleSet([SphereObstacle(rng.normal(size=3) * 0.3, 0.1)],
                      [BoxObstacle(rng.normal(size=3) * 0.3, np.array([0.3, 0.2, 0.1]), rpy_matrix(rng.normal(size=3)))])
    req = fcl.DistanceRequest(enable_signed_distance=True)
    objs = [fcl.CollisionObject(fcl.Sphere(0.1), fcl.Transform(obs.spheres[0].center)),
            fcl.CollisionObject(fcl.Box(0.3, 0.2, 0.1), fcl.Transform(obs.boxes[0].rotation, obs.boxes[0].center))]
    for x in rng.normal(size=(40, 3)) * 0.5:
        d, _ = obs.point_distance(x[None])
        probe = fcl.CollisionObject(fcl.Sphere(1e-4), fcl.Transform(x))
        exact = [fcl.distance(probe, o, req, fcl.DistanceResult()) + 1e-4 for o in objs]
        outside = np.array(exact) > 1e-3            # FCL's penetration depth differs inside
        np.testing.assert_allclose(d[0][outside], np.array(exact)[outside], atol=1e-5)


def test_segment_distance_against_sampling():
    rng = np.random.default_rng(2)
    P = rng.normal(size=(300, 4, 3))
    d = segment_distance(P[:, 0], P[:, 1], P[:, 2], P[:, 3])
    s = np.linspace(0, 1, 301)
    A = P[:, 0, None] + s[:, None] * (P[:, 1] - P[:, 0])[:, None]
    B = P[:, 2, None] + s[:, None] * (P[:, 3] - P[:, 2])[:, None]
    brute = np.linalg.norm(A[:, :, None] - B[:, None], axis=-1).min(axis=(1, 2))
    assert np.all(d <= brute + 1e-12) and np.all(brute - d < 5e-3)


def test_bounds_never_exceed_fcl_and_check_is_exact(robot):
    rng = np.random.default_rng(3)
    scene = Scene(robot, ObstacleSet([SphereObstacle(np.array([0.5, 0.0, 0.3]), 0.12, "s")],
                                     [BoxObstacle(np.array([0.55, 0, -0.025]), np.array([1.6, 1.4, 0.05]), name="table")]))
    Q = rng.uniform(-np.pi, np.pi, (20, 6))
    T = robot.kin.body_transforms(Q)
    lb, refined = scene.env_bounds(T, np.inf)
    slb = scene.self_bounds(T)
    for n in range(len(Q)):
        for p in range(len(robot.prim_obj)):
            robot.place(T[n], p)
            for o in range(2):
                if np.isfinite(lb[n, p, o]):
                    d = robot.fcl_distance(robot.prim_obj[p], scene.env_obj[o])
                    # a valid lower bound where apart; <= 0 (so never pruned) where penetrating
                    assert lb[n, p, o] <= max(d, 0.0) + 1e-7
        for k, (i, j) in enumerate(robot.self_prim_pairs):
            if np.isfinite(slb[n, k]):
                assert slb[n, k] <= max(robot._pair_at(T[n], i, j), 0.0) + 1e-7
    # exact minimum over samples/pairs, by brute force (configurations apart from the sphere)
    Q = Q[[n for n in range(len(Q)) if scene.check(Q[n]).person_distance > 0]]
    T = robot.kin.body_transforms(Q)
    v = scene.check(Q, tolerance=0.0)
    brute = np.inf
    for n in range(len(Q)):
        for p in range(len(robot.prim_obj)):
            if scene.pair_mask[p, 0]:
                robot.place(T[n], p)
                brute = min(brute, robot.fcl_distance(robot.prim_obj[p], scene.env_obj[0]))
    assert v.person_distance == pytest.approx(brute, abs=1e-9)


def test_plain_function_interface(robot):
    scene = Scene(robot, ObstacleSet([SphereObstacle(np.array([0.6, 0.2, 0.0]), 0.1, "s")], []))
    collision_fn, distance_fn = get_collision_fn(scene, 0.03), get_distance_fn(scene)
    q_far = np.array([np.pi, -1.9, 1.9, -1.57, -1.57, 0.0])         # arm turned away
    q_in = robot.kin.ik(np.array([[1, 0, 0, 0.6], [0, -1, 0, 0.2], [0, 0, -1, 0.0], [0, 0, 0, 1.0]]),
                        np.array([0.3, -1.2, 1.4, -1.8, -1.57, 0.4]))[0]
    assert distance_fn(q_far) > 0.3 and not collision_fn(q_far)
    assert distance_fn(q_in) < 0 and collision_fn(q_in)


def test_invariant_pairs_are_really_constant(robot):
    rng = np.random.default_rng(4)
    T = robot.kin.body_transforms(rng.uniform(-3, 3, (10, 6)))
    for k, (i, j) in enumerate(robot.self_prim_pairs):
        if np.isfinite(robot.self_invariant[k]):
            d = [robot._pair_at(t, i, j) for t in T]
            assert np.ptp(d) < 1e-4


def three_spheres_on_a_table(robot):
    spheres = [SphereObstacle(np.array([0.5, y, 0.3]), 0.1, f"s{i}") for i, y in enumerate((-0.3, 0.0, 0.3))]
    table = BoxObstacle(np.array([0.55, 0, -0.025]), np.array([1.6, 1.4, 0.05]), name="table")
    return Scene(robot, ObstacleSet(spheres, [table]))


def random_paths(rng, count, waypoints=8):
    for _ in range(count):
        a = np.array([rng.uniform(-1.5, 1.5), -1.6, 1.6, -1.6, -1.57, 0.0]) + rng.normal(scale=0.3, size=6)
        b = np.array([rng.uniform(-1.5, 1.5), -1.6, 1.6, -1.6, -1.57, 0.0]) + rng.normal(scale=0.3, size=6)
        yield a + np.linspace(0, 1, waypoints)[:, None] * (b - a)


def test_motion_bounds_cover_the_real_motion(robot):
    # along joint-space segments: every body sphere's centre moves less than its bound, and
    # every FCL distance (primitive - obstacle, self pair) changes less than the bound used to
    # prove stretches clear (the per-primitive motion, the pairs' relative motion)
    rng = np.random.default_rng(11)
    scene = three_spheres_on_a_table(robot)
    kin = robot.kin
    s = np.linspace(0.0, 1.0, 41)[:, None]
    for _ in range(8):
        qa = rng.uniform(-2.5, 2.5, 6)
        qb = qa + rng.normal(scale=0.4, size=6)
        Q = qa + s * (qb - qa)
        T = kin.body_transforms(Q)
        R = robot.reach(T[[0, -1]])
        terms = robot.sphere_motion(qa[None], qb[None], R[:1], R[1:], per_joint=True)
        X = robot.sphere_centers(T)
        assert np.all(np.linalg.norm(X - X[0], axis=-1).max(axis=0) <= terms.sum(-1)[0] + 1e-9)
        Dp = robot.primitive_motion(terms.sum(-1))[0]
        for p in range(len(robot.prim_obj)):
            for o in (0, 3):                                        # a sphere, the table
                d = []
                for t in T:
                    robot.place(t, p)
                    d.append(robot.fcl_distance(robot.prim_obj[p], scene.env_obj[o]))
                assert np.ptp(d) <= Dp[p] + 1e-6, (robot.prim_link[p], o)
        Dr = robot.self_pair_motion(terms)[0]
        for k, (i, j) in enumerate(robot.self_prim_pairs):
            d = [robot._pair_at(t, i, j) for t in T]
            assert np.ptp(d) <= Dr[k] + 1e-6, (robot.prim_link[i], robot.prim_link[j])
    # the base's housing turns about the first joint's axis: that joint is left out of its pairs
    assert robot.self_pair_symmetric.any()


def test_adaptive_check_leaves_out_only_samples_proven_clear(robot):
    # every dense sample that the adaptive check does not give to FCL really keeps the
    # clearances (decided exactly by FCL here)
    rng = np.random.default_rng(7)
    scene = three_spheres_on_a_table(robot)
    th = (0.03, 0.01, 0.002)
    left_out = checked_beyond_waypoints = 0
    for W in random_paths(rng, 10):
        Q, env, slf, _ = scene._certify(W, 0.01, th)
        assert len(Q) == len(robot.dense_path(W, 0.01))
        if np.any(~env):
            v = scene.check(Q[~env], th)
            assert v.person_distance > th[0] and v.static_distance > th[1]
        if np.any(~slf):
            assert scene.check(Q[~slf], th).self_distance > th[2]
        left_out += int((~env).sum())
        checked_beyond_waypoints += int(env.sum()) - len(W)
    assert left_out and checked_beyond_waypoints         # both kinds of sample were exercised


def test_adaptive_verification_decides_like_the_full_one(robot):
    # stretches proven clear from their ends are skipped; a violation found by the full dense
    # check must still be found, and a pass must still pass
    rng = np.random.default_rng(6)
    scene = three_spheres_on_a_table(robot)
    th = (0.03, 0.01, 0.002)
    agree = {True: 0, False: 0}
    for W in random_paths(rng, 12):
        full = scene.verify_path(W, 0.01, th)
        fast = scene.verify_path(W, 0.01, th, adaptive=True)
        ok_full = full.person_distance > th[0] and full.static_distance > th[1] and full.self_distance > th[2]
        ok_fast = fast.person_distance > th[0] and fast.static_distance > th[1] and fast.self_distance > th[2]
        assert ok_full == ok_fast
        assert fast.samples <= full.samples
        agree[ok_full] += 1
    assert agree[True] and agree[False]         # both outcomes were exercised


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_spheres_within_match_a_scene_per_sphere(robot, seed):
    """Scene.spheres_within (one pass) finds the spheres a scene per sphere finds within the
    threshold; they may differ only where a distance is within the report tolerance of it."""
    from chomp_lite.collision_world import REPORT_TOLERANCE
    rng = np.random.default_rng(seed)
    kin = robot.kin
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, kin.dof)
        T = kin.body_transforms(q[None])
        # spheres around the arm's links: some touching, some near, some far
        links = kin.points(T, np.arange(kin.dof + 1) % (kin.dof + 1), np.zeros((kin.dof + 1, 3)))[0]
        spheres = [SphereObstacle(links[rng.integers(len(links))] + rng.normal(0, 0.15, 3), rng.uniform(0.03, 0.1))
                   for _ in range(24)]
        thr = 0.03
        got = set(Scene(robot, (spheres, [])).spheres_within(q, thr))
        d = [Scene(robot, ([s], [])).check(q).person_distance for s in spheres]
        want = {i for i, x in enumerate(d) if x <= thr}
        assert all(abs(d[i] - thr) <= REPORT_TOLERANCE for i in got ^ want), (got, want)
        assert got or not want
