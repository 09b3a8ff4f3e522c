"""Shipped scenarios, the chomp-bench command, and the replanning logic."""
import json
import os

import numpy as np
import pytest
import yaml

import bi_tabletop as tt
from chomp_lite import bench
from chomp_lite.planner import Planner
from chomp_lite.replanning import Replanner
from chomp_lite.scenarios import ScenarioError, load_scenarios

SCENARIOS = os.path.join(os.path.dirname(__file__), "..", "config", "scenarios.yaml")


@pytest.fixture(scope="module")
def planner():
    return Planner()


def test_shipped_scenarios_cut_the_straight_path(planner):
    scs = load_scenarios(SCENARIOS)
    still = [s for s in scs if not s.replans]
    moving = [s for s in scs if s.replans]
    assert len(still) >= 6 and len(moving) >= 6
    for s in scs:
        assert any("ellipsoid" in o for o in s.obstacles), s.name
        spheres, boxes = s.spheres_and_boxes(0)
        scene = planner.build_scene(spheres, boxes)
        straight = scene.verify_path(np.vstack([s.start, s.goal]), 0.01, (-np.inf,) * 3)
        assert straight.person_distance < 0, f"{s.name}: the ellipsoid does not cut the straight path"
        assert scene.check(np.vstack([s.start, s.goal])).person_distance > 0.03
    for s in moving:
        assert 0.01 <= np.linalg.norm(s.wrist_step) <= 0.05          # a few centimetres per replan


def test_tabletop_layout():
    xs = [tt.OBJECT_POSITIONS[n][:2] for n in tt.OBJECT_NAMES]     # horizontal separation
    assert np.linalg.norm(np.subtract(xs[1], xs[0])) == pytest.approx(0.3048)
    assert np.linalg.norm(np.subtract(xs[2], xs[1])) == pytest.approx(0.3048)
    names = [n for n, _, _ in tt.static_boxes()]
    assert names == ["table", "cereal", "banana", "milk", "bowl"]
    assert "milk" not in [n for n, _, _ in tt.static_boxes(exclude=["milk"])]
    with pytest.raises(ValueError, match="toaster"):
        tt.static_boxes(exclude=["toaster"])


def test_bench_runs_and_writes_the_contract(tmp_path, capsys):
    scs = yaml.safe_load(open(SCENARIOS))["scenarios"]
    pick = [s for s in scs if s["name"] in ("milk_to_cereal_person_banana", "milk_to_cereal_person_banana_moving")]
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump({"scenarios": pick}))
    out = tmp_path / "out.json"
    rc = bench.main([str(f), "--json", str(out), "--repeats", "1", "--no-peer"])
    printed = capsys.readouterr().out
    assert rc == 0 and "CHOMP: success 100.0% of 2" in printed
    doc = json.loads(out.read_text())
    for r in doc["scenarios"]:
        for key in ("success", "time_ms_median", "time_ms_p90", "iterations", "path_length_rad",
                    "min_clearance_m", "collision_free"):
            assert key in r
        assert r["success"] and r["collision_free"] and r["min_clearance_m"] > 0
    moving = [r for r in doc["scenarios"] if "replans" in r][0]
    assert moving["replans"]["count"] == 5 and moving["replans"]["success_rate"] == 1.0


def test_bench_rejects_bad_files(tmp_path, capsys):
    f = tmp_path / "bad.yaml"
    f.write_text("scenarios:\n  - name: x\n    start: [0, 0, 0]\n    goal: [0, 0, 0, 0, 0, 0]\n")
    assert bench.main([str(f), "--no-peer"]) == 2
    assert "scenario 'x' start" in capsys.readouterr().err
    with pytest.raises(ScenarioError, match="sphere.radius"):
        f.write_text("scenarios:\n  - {name: y, start: [0,0,0,0,0,0], goal: [0,0,0,0,0,0], "
                     "obstacles: [{sphere: {center: [0, 0, 0], radius: -1}}]}\n")
        load_scenarios(f)


def test_replanner_repairs_only_when_invalidated(planner):
    sc = [s for s in load_scenarios(SCENARIOS) if s.name == "milk_to_cereal_person_banana"][0]
    spheres, _ = sc.spheres_and_boxes(0)
    rp = Replanner(planner, lookahead=0.1)
    free = planner.plan(sc.start, sc.goal, spheres)
    assert free.success
    rp.set_trajectory(free.trajectory, free.times, stamp=100.0)
    rp.set_obstacles(spheres)
    assert rp.update(100.2) is None                         # the planned path stays valid
    # a straight 10 s trajectory through the person's space
    s = np.linspace(0, 1, 11)[:, None]
    rp.set_trajectory(sc.start + s * (sc.goal - sc.start), 10.0 * s[:, 0], stamp=200.0)
    rep = rp.update(200.5)
    assert rep is not None and rep.kind == "repaired"
    assert rep.stamp == pytest.approx(200.6)
    traj = rep.result.trajectory
    np.testing.assert_allclose(traj[0], sc.start + 0.06 * (sc.goal - sc.start), atol=1e-9)
    np.testing.assert_allclose(traj[-1], sc.goal)
    v = planner.build_scene(spheres).verify_path(traj, 0.01, (-np.inf,) * 3)
    assert v.person_distance >= planner.params.min_clearance
    assert rp.update(200.7) is None                         # the repair is now current and valid


def test_bench_refuses_to_overwrite_without_force_and_names_unknown_scenarios(tmp_path, capsys):
    out = tmp_path / "keep.json"
    out.write_text("keep me")
    with pytest.raises(SystemExit) as e:
        bench.main([str(SCENARIOS), "--json", str(out), "--no-peer"])
    assert e.value.code == 2 and out.read_text() == "keep me"
    assert "--force" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        bench.main([str(SCENARIOS), "--only", "nosuch", "--no-peer"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and len(err.strip().splitlines()) == 1
    assert "nosuch" in err and "milk_to_cereal_person_banana" in err
