"""Random scenes (the generator behind chomp-bench --random), the portfolio of initialisations,
and a random scene whose start is in collision."""
import json

import numpy as np
import pytest

from chomp_lite import bench
import bi_tabletop as tt
from chomp_lite.failures import PlanFailure
from chomp_lite.initializations import sampled_via_inits, via_inits
from chomp_lite.make_scenarios import pregrasp_configs
from chomp_lite.obstacle_cost import ObstacleCost
from chomp_lite.parameters import ChompParameters
from chomp_lite.planner import RESUME, Planner
from chomp_lite.random_scenes import END_CLEARANCE_HAND_CLOSE, random_scenes, scene_planner
from chomp_lite.scenarios import ellipsoid_spheres


@pytest.fixture(scope="module")
def table_planner():
    return scene_planner(tabletop=False, params=ChompParameters(planning_time_limit=3.0))


@pytest.fixture(scope="module")
def scenes(table_planner):
    return random_scenes(table_planner, 2, seed=5, tabletop=False)


def test_generator_draws_cut_tabletop_scenes(table_planner, scenes):
    pl = table_planner
    assert [s.name for s in scenes] == [s.name for s in random_scenes(pl, 2, seed=5, tabletop=False)]
    assert [s.name for s in scenes] != [s.name for s in random_scenes(pl, 2, seed=6, tabletop=False)]
    for sc in scenes:
        assert sc.category["tabletop"] is False and sc.category["obstacles"] in (1, 2)
        spheres, boxes = sc.spheres_and_boxes(0)
        scene = pl.build_scene(spheres, boxes)
        ends = scene.check(np.vstack([sc.start, sc.goal]))
        assert ends.person_distance >= END_CLEARANCE_HAND_CLOSE - 0.005 and ends.static_distance > 0.01
        straight = scene.verify_path(np.vstack([sc.start, sc.goal]), 0.01, (-np.inf,) * 3)
        assert straight.person_distance < 0, sc.name                 # the person cuts the line
        for q in (sc.start, sc.goal):
            tcp = pl.kin.link_pose(q, "tcp")
            assert tcp[2, 3] > tt.TABLE_TOP_Z + 0.05 and tcp[2, 2] < -0.99     # over the table, down
            assert pl.kin.link_pose(q, "forearm_link")[2, 3] > pl.kin.link_pose(q, "upper_arm_link")[2, 3]
        # the moving variant: each wrist 2 cm toward its target per replan
        e = sc.obstacles[0]["ellipsoid"]
        moved = sc.wrist_steps[0]
        assert np.linalg.norm(moved) == pytest.approx(0.02)
        assert np.dot(moved, np.subtract(e["target"], e["wrist"])) > 0
        assert len(sc.spheres_and_boxes(2)[0]) == len(spheres)


def test_portfolio_paths_end_where_asked(table_planner, scenes):
    sc = scenes[0]
    spheres, _ = sc.spheres_and_boxes(0)
    n = table_planner.params.num_waypoints
    vias = via_inits(table_planner.kin, sc.start, sc.goal, table_planner.build_scene(spheres).obstacles.spheres, n)
    assert [label for label, _ in vias] == ["over", "left", "right", "retract"]
    for _, xi in vias:
        assert xi.shape == (n, 6)
        assert np.linalg.norm(xi[0] - sc.start) < np.linalg.norm(xi[-1] - sc.start)
    assert via_inits(table_planner.kin, sc.start, sc.goal, [], n) == []   # no person: nothing to go round
    scene = table_planner.build_scene(spheres)
    cost = ObstacleCost(scene, np.full(len(scene.obstacles), 0.035), 0.002, 0.07)
    got = sampled_via_inits(sc.start, sc.goal, n, cost, np.random.default_rng(0),
                            table_planner.kin.lower, table_planner.kin.upper, count=2)
    assert len(got) == 2 and all(label == "sampled" and xi.shape == (n, 6) for label, xi in got)


def test_random_scenes_plan_verified(table_planner, scenes):
    for sc in scenes:
        spheres, boxes = sc.spheres_and_boxes(0)
        r = table_planner.plan(sc.start, sc.goal, spheres, boxes)
        assert r.success, (sc.name, r.reason)
        assert r.code is PlanFailure.NONE and r.initialization
        v = table_planner.build_scene(spheres, boxes).verify_path(r.trajectory, 0.005, (-np.inf,) * 3)
        assert v.person_distance >= table_planner.params.min_clearance and v.self_distance > 0


def test_homotopy_inits_escape_where_the_straight_start_stalls():
    # the sphere across the bowl-to-milk leg where CHOMP from the straight line stalls
    pl = Planner(ChompParameters(enable_failure_recovery=False, homotopy_inits=False, sampled_fallback=0))
    q = pregrasp_configs(pl.kin)
    spheres = [((0.528, -0.163, 0.439), 0.122)]
    r0 = pl.plan(q["bowl"], q["milk"], spheres)
    assert not r0.success and r0.attempts == 1
    assert r0.iterations < pl.params.max_iterations              # stopped on the stall, not the cap
    with_vias = Planner(ChompParameters(enable_failure_recovery=False, sampled_fallback=0,
                                        planning_time_limit=30.0), kinematics=pl.kin)
    r = with_vias.plan(q["bowl"], q["milk"], spheres)
    assert r.success, r.reason
    assert r.initialization in ("over", "left", "right", "retract")


def test_random_scene_with_the_start_in_collision(table_planner, scenes):
    # the person's hand reaches into the arm at the start of a drawn scene: refused, no path
    sc = scenes[1]
    tcp = table_planner.kin.link_pose(sc.start, "tcp")[:3, 3]
    spheres = ellipsoid_spheres(tcp + np.array([0.05, 0.0, 0.02]), tcp - np.array([0.25, 0.0, 0.05]))
    r = table_planner.plan(sc.start, sc.goal, spheres)
    assert not r.success and len(r.trajectory) == 0
    assert r.code is PlanFailure.START_IN_COLLISION_PERSON and "start in collision" in r.reason


def test_bench_random_mode_writes_the_contract(tmp_path, capsys):
    out = tmp_path / "r.json"
    rc = bench.main(["--random", "1", "--seed", "5", "--no-tabletop", "--no-peer", "--json", str(out)])
    doc = json.loads(out.read_text())
    (rec,) = doc["scenarios"]
    for key in ("success", "time_ms_median", "time_ms_p90", "iterations", "path_length_rad",
                "min_clearance_m", "person_clearance_m", "static_clearance_m",
                "straight_path_person_clearance_m", "collision_free", "reason", "dropped",
                "category", "code", "initialization"):
        assert key in rec, key
    assert rec["straight_path_person_clearance_m"] < 0
    assert rec["category"]["tabletop"] is False and "failures_by_category" in doc["summary"]
    assert rc == (0 if rec["success"] else 1) and "dropped" in doc["summary"]


def test_bench_argument_errors(capsys):
    with pytest.raises(SystemExit):
        bench.main(["--no-peer"])                                  # neither a file nor --random
    with pytest.raises(SystemExit):
        bench.main(["--random", "0", "--no-peer"])


def test_best_of_the_portfolio_is_never_longer_than_the_first(scenes):
    sc = scenes[0]
    spheres, boxes = sc.spheres_and_boxes(0)
    first = scene_planner(False, ChompParameters(planning_time_limit=30.0))
    r1 = first.plan(sc.start, sc.goal, spheres, boxes)
    best = scene_planner(False, ChompParameters(planning_time_limit=30.0, portfolio_best_of=3),
                         kinematics=first.kin)
    r3 = best.plan(sc.start, sc.goal, spheres, boxes)
    assert r1.success and r3.success
    assert r3.attempts >= r1.attempts and r3.path_length <= r1.path_length + 1e-9
    v = best.build_scene(spheres, boxes).verify_path(r3.trajectory, 0.005, (-np.inf,) * 3)
    assert v.person_distance >= best.params.min_clearance


def test_straight_line_is_handed_over_to_the_vias_and_back():
    # the sphere across the bowl-to-milk leg where CHOMP from the straight line stalls
    q = pregrasp_configs(Planner().kin)
    spheres = [((0.528, -0.163, 0.439), 0.122)]
    runs = {}
    for budget, horizon in ((0, 0.0), (4, 0.0), (0, 6.0)):
        pl = Planner(ChompParameters(enable_failure_recovery=False, sampled_fallback=0,
                                     planning_time_limit=30.0, straight_budget=budget,
                                     straight_horizon=horizon))
        r = runs[budget, horizon] = pl.plan(q["bowl"], q["milk"], spheres)
        assert r.success, r.reason
        assert r.initialization in ("over", "left", "right", "retract")
    # the same via path, reached after fewer iterations on the line (its budget, or its pace)
    assert runs[4, 0.0].initialization == runs[0, 0.0].initialization == runs[0, 6.0].initialization
    assert runs[4, 0.0].iterations < runs[0, 0.0].iterations
    assert runs[0, 6.0].iterations < runs[0, 0.0].iterations
    # the portfolio's order: the line on its budget, the vias, the line resumed
    pl = Planner(ChompParameters(straight_budget=4, straight_horizon=6.0), kinematics=pl.kin)
    scene = pl.build_scene(spheres)
    cost = ObstacleCost(scene, np.full(len(scene.obstacles), 0.035), 0.002, 0.07)
    base = np.linspace(q["bowl"], q["milk"], pl.params.num_waypoints + 2)[1:-1]
    entries = list(pl._portfolio(q["bowl"], q["milk"], base, None, scene, cost, pl.metric(len(base))))
    assert entries[0][0] == "straight" and entries[0][2] == {"iterations": 4, "horizon": 6.0}
    assert sorted(e[0] for e in entries[1:5]) == ["left", "over", "retract", "right"]
    assert entries[5][0] == "straight" and entries[5][1] is RESUME
    # no person: nothing to hand over to, the line gets every iteration
    empty = pl.build_scene([])
    first = next(pl._portfolio(q["bowl"], q["milk"], base, None, empty, cost, pl.metric(len(base))))
    assert first[0] == "straight" and first[2] == {}
