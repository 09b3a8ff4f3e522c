"""The obstacle budget: whatever the number of spheres or boxes given, the planner works with at
most `max_obstacle_spheres` / `max_extra_boxes` that enclose them all, so a path clear of those
is clear of the originals and the planning time limit no longer grows with the input."""
import os

import numpy as np
import pytest

from chomp_lite.geometry import BoxObstacle, SphereObstacle
from chomp_lite.parameters import ChompParameters
from chomp_lite.planner import Planner
from chomp_lite.scenarios import load_scenarios
from chomp_lite.obstacle_budget import boxes_within_budget, merge_spheres, within_budget

SCENARIOS = os.path.join(os.path.dirname(__file__), "..", "config", "scenarios.yaml")


def cloud(n, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.3, 0.3, (n, 3)) + (0.6, 0.0, 0.4), rng.uniform(0.005, 0.03, n)


def test_merged_spheres_enclose_every_original():
    c, r = cloud(3000)
    mc, mr, members = merge_spheres(c, r, 100)
    assert len(mr) <= 100
    assert sorted(i for m in members for i in m) == list(range(3000))
    for k, mem in enumerate(members):
        reach = np.linalg.norm(c[mem] - mc[k], axis=1) + r[mem]
        assert np.all(reach <= mr[k] + 1e-12)


def test_within_budget_is_the_identity_below_it_and_keeps_groups_apart():
    c, r = cloud(30)
    items = [SphereObstacle(c[i], r[i], f"s{i}", "person" if i % 2 else "static") for i in range(30)]
    same = within_budget(items, 30)
    assert [s.name for s in same] == [s.name for s in items]
    np.testing.assert_allclose([s.radius for s in same], r)
    merged = within_budget(items, 6)
    assert len(merged) <= 6
    assert {s.group for s in merged} == {"person", "static"}
    for s in merged:     # a merged sphere only holds members of its own group
        first = int(s.name.split("+")[0][1:])
        assert items[first].group == s.group


def test_a_bad_sphere_among_thousands_is_named():
    c, r = cloud(5000)
    items = [(c[i], r[i]) for i in range(5000)]
    items[4321] = ((0.1, np.nan, 0.2), 0.01)
    with pytest.raises(ValueError, match=r"spheres\[4321\]: center"):
        within_budget(items, 200)
    items[4321] = ((0.1, 0.0, 0.2), -1.0)
    with pytest.raises(ValueError, match=r"spheres\[4321\]: radius"):
        within_budget(items, 200)


def test_ten_thousand_person_spheres_plan_within_the_budget_and_clear_the_originals():
    sc = {s.name: s for s in load_scenarios(SCENARIOS)}["milk_to_cereal_person_banana"]
    person, boxes = sc.spheres_and_boxes(0)
    rng = np.random.default_rng(1)
    # the person's obstacle again as 10000 small spheres scattered inside its spheres
    spheres = []
    for i in range(10000):
        s = person[i % len(person)]
        spheres.append((s.center + rng.normal(0, 0.3 * s.radius, 3), 0.5 * s.radius))
    planner = Planner(ChompParameters(max_obstacle_spheres=200, planning_time_limit=3.0))
    scene = planner.build_scene(spheres, boxes)
    assert sum(o.group == "person" for o in scene.obstacles.items) <= 200
    r = planner.plan(sc.start, sc.goal, spheres, boxes)
    assert r.success, r.reason
    # checked again against the 10000 unmerged spheres, not the merged ones
    unmerged = Planner(ChompParameters(max_obstacle_spheres=20000)).build_scene(spheres, boxes)
    assert len(unmerged.obstacles.items) > 10000
    v = unmerged.verify_path(r.trajectory, 0.005, (-np.inf,) * 3)
    assert v.person_distance >= planner.params.min_clearance


def box_corners(b):
    signs = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    return b.center + (signs * b.size) @ np.asarray(b.rotation).T


def test_merged_boxes_enclose_every_corner_of_their_members():
    rng = np.random.default_rng(2)
    boxes = []
    for i in range(500):
        a = rng.uniform(0, np.pi)
        R = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        boxes.append(BoxObstacle(rng.uniform(-1, 1, 3), rng.uniform(0.01, 0.05, 3), R, f"boxes[{i}]"))
    merged = boxes_within_budget(boxes, 20)
    assert len(merged) <= 20
    for b in boxes:      # every box inside one of the merged, axis-aligned ones
        pts = box_corners(b)
        assert any(np.all(np.abs(pts - m.center) <= m.size / 2 + 1e-12) for m in merged), b.name
    assert boxes_within_budget(boxes[:20], 20) == boxes[:20]


def test_two_thousand_request_boxes_are_merged_and_the_static_world_is_kept():
    planner = Planner(ChompParameters(max_extra_boxes=50))
    rng = np.random.default_rng(3)
    boxes = [((rng.uniform(-1.5, -1.0), rng.uniform(-1, 1), rng.uniform(0, 1)), (0.02, 0.02, 0.02))
             for _ in range(2000)]
    scene = planner.build_scene((), boxes)
    names = [o.name for o in scene.obstacles.items]
    static = [b.name for b in planner.static_boxes]
    assert all(n in names for n in static)
    assert len(names) - len(static) <= 50


def test_a_bad_box_among_thousands_is_named_like_check_box():
    from chomp_lite.obstacle_budget import box_obstacles
    good = [((0.1 * i, 0.0, 0.5), (0.02, 0.02, 0.02)) for i in range(3000)]
    assert len(box_obstacles(good)) == 3000
    for bad, match in (((0.0, np.nan, 0.5), (0.02, 0.02, 0.02)), r"boxes\[1234\]: center"), \
                      (((0.0, 0.0, 0.5), (0.02, -1.0, 0.02)), r"boxes\[1234\]: size"), \
                      (((0.0, 0.0, 0.5), (0.02, 0.02, 0.02), 2 * np.eye(3)), r"boxes\[1234\]: orientation"):
        items = list(good)
        items[1234] = bad
        with pytest.raises(ValueError, match=match):
            box_obstacles(items)
