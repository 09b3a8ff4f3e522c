"""Shortening a clear CHOMP result toward the straight line (shortening.py) and the planner's
use of it: never longer, the ends kept, the sphere screen exact, and never a path that fails
the dense check."""
import numpy as np
import pytest

from chomp_lite import planner as planner_mod
from chomp_lite.chomp import initial_trajectory
from chomp_lite.obstacle_cost import ObstacleCost
from chomp_lite.parameters import ChompParameters
from chomp_lite.random_scenes import random_scenes, scene_planner
from chomp_lite.shortening import SHRINK_LOW, path_length, shrink

RNG = np.random.default_rng(3)


def _ball_slack(center, radius):
    """A config_slack stand-in: configurations inside a joint-space ball are 'in collision'."""
    return lambda Q: np.minimum(np.linalg.norm(np.asarray(Q) - center, axis=-1) - radius, 0.0)


def test_shrink_is_never_longer_keeps_its_shape_and_screens_every_waypoint():
    q0, q1 = np.zeros(6), np.r_[2.0, -1.0, 0.5, 0.3, 0.0, 1.0]
    n = 24
    line = initial_trajectory(q0, q1, n)
    for _ in range(20):
        bump = np.sin(np.pi * np.arange(1, n + 1) / (n + 1))[:, None] * RNG.normal(0, 0.5, 6)
        xi = line + bump
        center = line[n // 2] + RNG.normal(0, 0.05, 6)       # an obstacle on the line
        radius = RNG.uniform(0.05, 0.4)
        slack = _ball_slack(center, radius)
        xs, a = shrink(xi, line, slack)
        assert xs.shape == xi.shape
        full = np.vstack([q0, xs, q1])
        assert path_length(full) <= path_length(np.vstack([q0, xi, q1])) + 1e-12
        if a < 1.0:
            assert SHRINK_LOW <= a < 1.0
            np.testing.assert_allclose(xs, line + a * (xi - line))        # the same shape, scaled
            assert np.all(slack(xs) >= 0)
        else:
            assert xs is xi or np.array_equal(xs, xi)


def test_shrink_finds_the_bisection_bound_and_gives_up_when_nothing_is_clear():
    q0, q1 = np.zeros(6), np.r_[1.0, 0, 0, 0, 0, 0]
    n = 9
    line = initial_trajectory(q0, q1, n)
    up = np.zeros((n, 6))
    up[:, 1] = np.sin(np.pi * np.arange(1, n + 1) / (n + 1))      # 1 rad over the middle
    xi = line + up
    # joint 1 must stay above 0.7 at the middle waypoint: a >= 0.7, the bisection over
    # [0.5, 1] in 3 steps lands on 0.75
    mid = line[n // 2]

    def slack(Q):
        Q = np.atleast_2d(Q)
        near = np.linalg.norm(Q[:, [0]] - mid[0], axis=1) < 1e-9
        return np.where(near, np.minimum(Q[:, 1] - 0.7, 0.0), 0.0)

    xs, a = shrink(xi, line, slack)
    assert a == pytest.approx(0.75)
    assert xs[n // 2, 1] == pytest.approx(0.75)
    xs2, a2 = shrink(xi, line, slack, trials=6)
    assert 0.7 <= a2 < 0.72                                          # finer with more steps
    blocked, b = shrink(xi, line, lambda Q: -np.ones(len(np.atleast_2d(Q))))
    assert b == 1.0 and np.array_equal(blocked, xi)
    same, c = shrink(xi, line, slack, trials=0)
    assert c == 1.0 and np.array_equal(same, xi)


@pytest.fixture(scope="module")
def table_scenes():
    pl = scene_planner(tabletop=False, params=ChompParameters(planning_time_limit=30.0, shorten_steps=3))
    return pl, random_scenes(pl, 3, seed=11, tabletop=False)


def test_config_slack_is_the_trajectory_slack_per_configuration(table_scenes):
    pl, scenes = table_scenes
    sc = scenes[0]
    spheres, boxes = sc.spheres_and_boxes(0)
    scene = pl.build_scene(spheres, boxes)
    person = np.array([o.group != "static" for o in scene.obstacles.items], bool)
    cost = ObstacleCost(scene, np.where(person, 0.035, 0.025), 0.002, 0.07)
    cost.set_endpoint_floor(sc.start, sc.goal)
    straight = np.linspace(sc.start, sc.goal, 26)             # cut by the person (the generator's rule)
    per = cost.config_slack(straight[1:-1])
    _, slack = cost.value(straight)
    assert slack < 0 and per.min() == pytest.approx(slack, abs=1e-9)
    assert np.all(per <= 0)
    r = pl.plan(sc.start, sc.goal, spheres, boxes)
    assert r.success, r.reason
    assert cost.value(r.trajectory)[1] >= 0 and np.all(cost.config_slack(r.trajectory[1:-1]) == 0)


def test_planner_shortens_without_lengthening_and_every_result_passes_the_dense_check(table_scenes):
    pl, scenes = table_scenes
    off = scene_planner(False, ChompParameters(planning_time_limit=30.0, shorten_steps=0), kinematics=pl.kin)
    shorter = 0
    for sc in scenes:
        spheres, boxes = sc.spheres_and_boxes(0)
        r, r0 = pl.plan(sc.start, sc.goal, spheres, boxes), off.plan(sc.start, sc.goal, spheres, boxes)
        assert r.success and r0.success, (sc.name, r.reason, r0.reason)
        # the same CHOMP result before shortening (no time limit reached), then never longer
        assert r.initialization == r0.initialization and r.iterations == r0.iterations
        assert r.path_length <= r0.path_length + 1e-9
        shorter += r.path_length < r0.path_length - 1e-3
        np.testing.assert_array_equal(r.trajectory[0], sc.start)
        np.testing.assert_array_equal(r.trajectory[-1], sc.goal)
        assert r.trajectory.shape == r0.trajectory.shape
        scene = pl.build_scene(spheres, boxes)
        thr = pl.requirements(scene.check(np.vstack([sc.start, sc.goal]), (0.0, 0.0, 0.0)))
        v = scene.verify_path(r.trajectory, 0.005, (-np.inf,) * 3)          # finer than the planner's
        assert v.person_distance > thr[0] and v.static_distance > thr[1] and v.self_distance > thr[2]
        assert r.person_clearance == pytest.approx(v.person_distance, abs=0.006)
    assert shorter >= 1                         # it does shorten (the three scenes' results have slack)


def test_a_shrunk_path_failing_the_dense_check_is_never_returned(table_scenes, monkeypatch):
    pl, scenes = table_scenes
    sc = scenes[0]
    spheres, boxes = sc.spheres_and_boxes(0)
    off = scene_planner(False, ChompParameters(planning_time_limit=30.0, shorten_steps=0), kinematics=pl.kin)
    r0 = off.plan(sc.start, sc.goal, spheres, boxes)
    proposed = []

    def straight_through_the_person(xi, line, config_slack, trials):
        proposed.append(line)
        return line, 0.0          # a lying screen: the straight line, which the person cuts

    monkeypatch.setattr(planner_mod, "shrink", straight_through_the_person)
    r = pl.plan(sc.start, sc.goal, spheres, boxes)
    assert proposed and r.success
    # the dense check refused the proposal: the unshortened result is returned
    np.testing.assert_allclose(r.trajectory, r0.trajectory)
    straight = pl.build_scene(spheres, boxes).verify_path(np.vstack([sc.start, sc.goal]), 0.01, (-np.inf,) * 3)
    assert straight.person_distance < 0                          # the proposal was in collision


def test_shorten_steps_parameter_is_validated():
    assert ChompParameters().shorten_steps == 0      # off by default: it takes clearance from hrc-bench
    with pytest.raises(ValueError, match="shorten_steps"):
        ChompParameters(shorten_steps=-1).validate()


def test_bench_shortening_script_writes_both_settings_and_refuses_to_overwrite(tmp_path):
    import importlib.util
    import json
    import os
    path = os.path.join(os.path.dirname(__file__), "..", "scripts", "bench_shortening.py")
    spec = importlib.util.spec_from_file_location("bench_shortening", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path / "s.json"
    assert mod.main(["--seed", "5", "--scenes", "1", "--no-tabletop", "--peer-every", "0", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    (row,) = doc["rows"]
    for k in ("off", "on"):
        s = doc["summary"][k]
        assert s["success"] == 1 and s["length_over_straight_median"] >= 1.0
        assert row[k]["ok"] and len(row[k]["warm"]) == 3
    assert doc["summary"]["off"]["cpu_over_off_median"] == 1.0
    with pytest.raises(SystemExit):
        mod.main(["--seed", "5", "--scenes", "1", "--peer-every", "0", "--json", str(out)])
