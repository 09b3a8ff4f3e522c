"""mrl-1 reading/writing, validation errors, and the generator's determinism."""
from pathlib import Path

import numpy as np
import pytest
import yaml

from bi_intent.dataset import DatasetError, KEYPOINT_NAMES, load_dataset, load_scene, write_dataset
from bi_intent.generator import GeneratorConfig, generate, generate_dataset

SMALL = GeneratorConfig(per_object=3)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    root = tmp_path_factory.mktemp("ds") / "small"
    generate_dataset(root, seed=7, cfg=SMALL)
    return root


def _copy(src, dst):
    import shutil
    shutil.copytree(src, dst)
    return dst


def test_round_trip_keeps_values(small, tmp_path):
    ds = load_dataset(small)
    assert len(ds.trajectories) == 9 and len(ds.scene.objects) == 3
    assert set(ds.splits["train"]) | set(ds.splits["test"]) == set(ds.trajectories)
    out = write_dataset(tmp_path / "copy", ds.scene, ds.trajectories, ds.splits)
    again = load_dataset(out)
    for tid, tr in ds.trajectories.items():
        tr2 = again.trajectories[tid]
        assert tr2.target == tr.target
        np.testing.assert_allclose(tr2.t, tr.t)
        for n in KEYPOINT_NAMES:
            np.testing.assert_array_equal(np.isnan(tr2.points[n]), np.isnan(tr.points[n]))
            np.testing.assert_allclose(tr2.points[n], tr.points[n], atol=1e-9, equal_nan=True)
    np.testing.assert_allclose(again.scene.base_T_camera, ds.scene.base_T_camera, atol=1e-6)


def test_seed_gives_identical_bytes(tmp_path):
    a = generate_dataset(tmp_path / "a", seed=3, cfg=SMALL)
    b = generate_dataset(tmp_path / "b", seed=3, cfg=SMALL)
    c = generate_dataset(tmp_path / "c", seed=4, cfg=SMALL)
    files = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    assert files
    for f in files:
        assert (a / f).read_bytes() == (b / f).read_bytes(), f
    assert any((a / f).read_bytes() != (c / f).read_bytes() for f in files if f.suffix == ".csv")


def test_shipped_default_dataset_matches_its_command(tmp_path):
    shipped = Path(__file__).resolve().parents[1] / "data" / "mrl1_default"
    doc = (shipped / "README.md").read_text()
    assert "bi-intent generate src/bi_intent_ros/data/mrl1_default --seed 1" in doc
    regen = generate_dataset(tmp_path / "regen", seed=1)
    files = sorted(p.relative_to(regen) for p in regen.rglob("*") if p.is_file())
    for f in files:
        assert (regen / f).read_bytes() == (shipped / f).read_bytes(), f


def test_switch_knob_changes_targets():
    _, trajs, _ = generate(5, SMALL, switches=True)
    assert all(len(set(x for x in tr.target if x)) == 2 for tr in trajs)
    _, trajs, _ = generate(5, SMALL)
    assert all(len(set(x for x in tr.target if x)) == 1 for tr in trajs)


def test_default_split_without_splits_yaml(small, tmp_path):
    root = _copy(small, tmp_path / "nosplit")
    (root / "splits.yaml").unlink()
    ds = load_dataset(root)
    assert len(ds.splits["train"]) == 6 and len(ds.splits["test"]) == 3   # round(2/3 * 3) per target
    assert not set(ds.splits["train"]) & set(ds.splits["test"])


def _edit_csv(root, fn):
    f = sorted((root / "trajectories").glob("*.csv"))[0]
    lines = f.read_text().splitlines()
    f.write_text("\n".join(fn(lines)) + "\n")
    return f


def _cell_replace(lines, lineno, col, value):
    header = lines[0].split(",")
    cells = lines[lineno - 1].split(",")
    cells[header.index(col)] = value
    lines[lineno - 1] = ",".join(cells)
    return lines


@pytest.mark.parametrize("edit, expect", [
    (lambda L: [",".join(c for c in l.split(",")[1:]) for l in L], "missing required column 't'"),
    (lambda L: _cell_replace(L, 4, "t", "0.1x"), "line 4: column 't': malformed number"),
    (lambda L: _cell_replace(L, 5, "wrist_y", "abc"), "line 5: column 'wrist_y': malformed number"),
    (lambda L: _cell_replace(L, 3, "target", "spoon"), "line 3: column 'target': unknown target 'spoon'"),
    (lambda L: _cell_replace(L, 6, "t", "0.0"), "line 6: column 't'"),
])
def test_bad_csv_names_file_line_and_column(small, tmp_path, edit, expect):
    root = _copy(small, tmp_path / "bad")
    f = _edit_csv(root, edit)
    with pytest.raises(DatasetError) as e:
        load_dataset(root)
    assert f.name in str(e.value) and expect in str(e.value)


def test_non_increasing_t_is_reported(small, tmp_path):
    root = _copy(small, tmp_path / "bad")
    _edit_csv(root, lambda L: _cell_replace(L, 6, "t", "0.0"))
    with pytest.raises(DatasetError, match="does not increase"):
        load_dataset(root)


def test_partial_keypoint_columns_are_an_error(small, tmp_path):
    root = _copy(small, tmp_path / "bad")

    def drop(L):
        i = L[0].split(",").index("nose_y")
        return [",".join(c for j, c in enumerate(l.split(",")) if j != i) for l in L]
    _edit_csv(root, drop)
    with pytest.raises(DatasetError, match="nose_y"):
        load_dataset(root)


def test_missing_keypoint_columns_and_empty_cells_are_unobserved(small, tmp_path):
    root = _copy(small, tmp_path / "ok")

    def drop(L):
        keep = [j for j, h in enumerate(L[0].split(",")) if not h.startswith("chin_")]
        return [",".join(l.split(",")[j] for j in keep) for l in L]
    f = _edit_csv(root, drop)
    _edit_csv(root, lambda L: _cell_replace(L, 2, "wrist_x", "nan"))
    tr = load_dataset(root).trajectories[f.stem]
    assert np.isnan(tr.points["chin"]).all()
    assert np.isnan(tr.points["wrist"][0]).all() and not np.isnan(tr.points["wrist"][1]).any()


@pytest.mark.parametrize("change, expect", [
    (lambda d: d.update(format="mrl-2"), "field 'format' is 'mrl-2'"),
    (lambda d: d.pop("fps"), "missing required field 'fps'"),
    (lambda d: d["objects"][0].update(affordance="pinch"), "objects[0]: field 'affordance'"),
    (lambda d: d["objects"][1].update(name=d["objects"][0]["name"]), "empty or repeated"),
    (lambda d: d["camera"].pop("fx"), "field 'camera' lacks fx"),
    (lambda d: d["base_T_camera"].update(rotation_xyzw=[0, 0, 0]), "rotation_xyzw"),
])
def test_bad_scene_names_field(small, tmp_path, change, expect):
    root = _copy(small, tmp_path / "bad")
    doc = yaml.safe_load((root / "scene.yaml").read_text())
    change(doc)
    (root / "scene.yaml").write_text(yaml.safe_dump(doc))
    with pytest.raises(DatasetError) as e:
        load_scene(root / "scene.yaml")
    assert "scene.yaml" in str(e.value) and expect in str(e.value)


def test_splits_with_unknown_id(small, tmp_path):
    root = _copy(small, tmp_path / "bad")
    (root / "splits.yaml").write_text("train: [nope]\ntest: []\n")
    with pytest.raises(DatasetError, match="splits.yaml: field 'train' names unknown trajectories nope"):
        load_dataset(root)


def test_clockwise_arc_turns_clockwise_seen_from_above():
    from dataclasses import replace
    from bi_intent.generator import default_scene, make_plan, render
    import numpy as np
    cfg = replace(GeneratorConfig(), p_arc=1.0, p_from_object=0.0, p_glance=0.0)
    scene = default_scene(cfg)
    turns = []
    for seed in range(5):
        rng = np.random.default_rng(seed)
        plan, p0, r0, aim0, t_end = make_plan(rng, cfg, scene, "milk", False)
        t, labels, pts = render(plan, p0, r0, aim0, t_end, rng, cfg, scene)
        v = np.diff(pts["wrist"][:, :2], axis=0)
        moving = np.linalg.norm(v, axis=1) > 1e-3
        v = v[moving]
        turns.append(np.sum(v[:-1, 0] * v[1:, 1] - v[:-1, 1] * v[1:, 0]))   # z of v_k x v_k+1
    assert all(x < 0 for x in turns)          # heading rotates clockwise about +z


def test_distractors_are_objects_but_never_targets():
    scene, trajs, _ = generate(2, GeneratorConfig(per_object=2, n_distractors=4))
    names = [o.name for o in scene.objects]
    assert len(names) == 7 and len(set(names)) == 7
    assert {x for tr in trajs for x in tr.target if x} <= {"milk", "banana", "cereal"}


def test_scene_objects_and_person_are_the_shared_layout():
    # the intent model's targets must be the objects the planner and the simulator use
    import bi_tabletop as layout
    from bi_intent.generator import REST_WRIST, SHOULDER, default_scene
    shipped = load_scene(Path(__file__).resolve().parents[1] / "data" / "mrl1_default" / "scene.yaml")
    for scene in (default_scene(), shipped):
        assert [o.name for o in scene.objects] == ["milk", "banana", "cereal"]
        for o in scene.objects:
            np.testing.assert_allclose(o.position, layout.OBJECT_POSITIONS[o.name], atol=1e-9)
            np.testing.assert_allclose(o.size, layout.OBJECT_SIZES[o.name], atol=1e-9)
            assert o.affordance == layout.OBJECT_AFFORDANCES[o.name]
    np.testing.assert_array_equal(SHOULDER, layout.PERSON_SHOULDER)
    np.testing.assert_array_equal(REST_WRIST, layout.PERSON_WRIST_REST)
    wide = default_scene(GeneratorConfig(spacing_m=0.5))
    assert [round(float(o.position[1]), 12) for o in wide.objects] == [0.5, 0.0, -0.5]
