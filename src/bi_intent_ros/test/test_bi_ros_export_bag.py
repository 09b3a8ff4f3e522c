"""bi-intent export-bag: real rosbag files written with rosbag's Python API from generated
datasets (through the replay's message conversions), exported, and read back with
bi_intent.dataset.load_dataset; and every bad input, each a one-line error naming what is wrong."""
import math

import numpy as np
import pytest
import rosbag
import rospy
import yaml
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from bi_intent import cli
from bi_intent.dataset import KEYPOINT_NAMES, Dataset, SceneObject, load_dataset, write_dataset
from bi_intent.export_bag import (ExportBagError, Recording, SegmentConfig, export_bag,
                                  find_reaches, lookup, rests, wrist_speed)
from bi_intent.generator import GeneratorConfig, generate
from bi_intent.ros import conversions as C
from bi_intent.ros.session_bag import START as T0, replay_frames, session_frames, write_session_bag

CLEAN = GeneratorConfig(per_object=4, p_drop=0.0, p_from_object=0.0)


def dataset(seed=0, cfg=CLEAN, switches=False):
    scene, trajs, splits = generate(seed, cfg, switches)
    return Dataset(root=None, scene=scene, trajectories={t.id: t for t in trajs}, splits=splits)


def write_bag(path, ds, frames, **kw):
    return write_session_bag(path, ds.scene, frames, **kw)


def expected_ids(frames):
    return list(dict.fromkeys(tid for _t, tid, _p in frames if tid))


# ----------------------------------------------------------------------------- round trip

def test_clean_replay_round_trips_trajectories_labels_fps_and_objects(tmp_path):
    ds = dataset()
    frames = replay_frames(ds)
    bag = write_bag(tmp_path / "s.bag", ds, frames)
    out = tmp_path / "out"
    assert cli.main(["export-bag", str(bag), str(out)]) == 0
    got = load_dataset(out)
    # one reach per replayed trajectory, in replay order, the same frames and label
    ids = expected_ids(frames)
    assert len(got.trajectories) == len(ids)
    for rid, tid in zip(sorted(got.trajectories), ids):
        g, truth = got.trajectories[rid], ds.trajectories[tid]
        assert len(g) == len(truth)
        assert set(g.target) == {truth.main_target}
        assert np.allclose(np.diff(g.t), np.diff(truth.t), atol=2e-6)
        for n in KEYPOINT_NAMES:
            assert np.allclose(g.points[n], truth.points[n], atol=6e-5, equal_nan=True)
    assert got.scene.fps == ds.scene.fps
    assert got.scene.frame == ds.scene.frame and got.scene.base_frame == ds.scene.base_frame
    assert np.allclose(got.scene.base_T_camera, ds.scene.base_T_camera, atol=1e-5)
    assert [o.name for o in got.scene.objects] == [o.name for o in ds.scene.objects]
    for a, b in zip(got.scene.objects, ds.scene.objects):
        assert a.affordance == b.affordance
        assert np.allclose(a.position, b.position, atol=1e-6) and np.allclose(a.size, b.size)
    # splits: per target the first 2/3 (time order) train; people = the replay's person ids
    doc = yaml.safe_load((out / "splits.yaml").read_text())
    by_target = {}
    for rid in sorted(got.trajectories):
        by_target.setdefault(got.trajectories[rid].main_target, []).append(rid)
    for target, rids in by_target.items():
        k = int(round(2 * len(rids) / 3))
        assert set(rids[:k]) <= set(doc["train"]) and set(rids[k:]) <= set(doc["test"])
    assert doc["people"] == dict(zip(sorted(got.trajectories), ids))
    # the exported dataset trains a model
    assert cli.main(["train", str(out), "--out", str(tmp_path / "m.yaml")]) == 0


def test_noisy_replay_labels_are_right_or_left_out(tmp_path):
    """Default sensor noise and dropped detections: a reach whose hand vanishes on arrival
    cannot be labelled (reported, not written), every written label is the true one."""
    ds = dataset(seed=7, cfg=GeneratorConfig(per_object=10))
    frames = replay_frames(ds)
    scene, trajs, splits, reaches, _ = export_bag(write_bag(tmp_path / "s.bag", ds, frames),
                                                  tmp_path / "out")
    ids = expected_ids(frames)
    assert len(reaches) == len(ids)
    for r, tid in zip(reaches, ids):
        assert r.target in ("", ds.trajectories[tid].main_target), (r, tid)
    assert len(trajs) >= 0.9 * len(ids)
    rows = (tmp_path / "out" / "reaches.csv").read_text().splitlines()
    assert len(rows) == len(ids) + 1 and rows[0].startswith("id,person,start,end")


def test_continuous_session_splits_at_rests_and_drops_the_returns(tmp_path):
    ds = dataset(seed=3)
    ids = sorted(ds.trajectories)
    frames = session_frames(ds, ids)
    # two people: a person change always ends a reach
    half = {tid: ("alice" if i < len(ids) // 2 else "bob") for i, tid in enumerate(ids)}
    last = ["alice"]

    def person(tid):
        last[0] = half.get(tid, last[0]) if tid else last[0]
        return last[0]
    bag = write_bag(tmp_path / "s.bag", ds, frames, person=person)
    scene, trajs, splits, reaches, _ = export_bag(bag, tmp_path / "out")
    kept = [r for r in reaches if r.target]
    assert [r.target for r in kept] == [ds.trajectories[i].main_target for i in ids]
    # the returns to the resting hand position are reaches without a label (the last of
    # alice's ends her run still moving)
    dropped = [r for r in reaches if not r.target]
    assert len(dropped) == len(ids) - 1 and not any(r.auto_target for r in dropped)
    assert sum(bool("rests" in r.note and r.nearest) for r in dropped) == len(ids) - 2
    times = np.array([f[0] for f in frames])
    for r, tid in zip(kept, ids):
        span = times[[i for i, f in enumerate(frames) if f[1] == tid]]
        mid = (times[r.start] + times[r.end - 1]) / 2
        assert span[0] <= mid <= span[-1]
        inside = np.sum((times[r.start:r.end] >= span[0]) & (times[r.start:r.end] <= span[-1]))
        assert inside >= 0.7 * len(span)
    got = load_dataset(tmp_path / "out")
    doc = yaml.safe_load((tmp_path / "out" / "splits.yaml").read_text())
    assert set(doc["people"].values()) == {"alice", "bob"}
    assert {doc["people"][r.id] for r in kept[:len(ids) // 2]} == {"alice"}
    assert sorted(got.trajectories) == sorted(r.id for r in kept)


def test_two_grasps_in_a_row_are_two_reaches(tmp_path):
    ds = dataset(seed=5, switches=True)
    frames = replay_frames(ds)
    _s, _t, _sp, reaches, _ = export_bag(write_bag(tmp_path / "s.bag", ds, frames), tmp_path / "o")
    for tid in expected_ids(frames):
        truth = [x for x in dict.fromkeys(ds.trajectories[tid].target) if x]
        got = [r.target for r in reaches if r.person == tid and r.target]
        assert got[-1] == truth[-1]            # the object the hand rests at last
        assert set(got) <= set(truth)


def test_objects_in_another_frame_go_through_tf(tmp_path):
    ds = dataset()
    frames = replay_frames(ds, sorted(ds.trajectories)[:3])
    bag = write_bag(tmp_path / "s.bag", ds, frames, objects_frame=ds.scene.frame)
    scene, *_ = export_bag(bag, tmp_path / "out")
    for a, b in zip(scene.objects, ds.scene.objects):
        assert np.allclose(a.position, b.position, atol=1e-9)


def test_scene_yaml_gives_objects_and_camera_for_a_bag_without_them(tmp_path):
    """intent.launch's own bag has neither /tf_static nor /scene/objects: --scene fills in."""
    ds = dataset()
    write_dataset(tmp_path / "src", ds.scene, list(ds.trajectories.values())[:1])
    frames = replay_frames(ds)
    bag = write_bag(tmp_path / "s.bag", ds, frames, tf=False, objects=False)
    out = tmp_path / "out"
    assert cli.main(["export-bag", str(bag), str(out), "--scene", str(tmp_path / "src" / "scene.yaml")]) == 0
    got = load_dataset(out)
    assert len(got.trajectories) == len(expected_ids(frames))
    assert np.allclose(got.scene.base_T_camera, ds.scene.base_T_camera, atol=1e-5)
    assert got.scene.camera == load_dataset(tmp_path / "src").scene.camera


# ----------------------------------------------------------------------------- labels CSV

def test_labels_csv_overrides_by_id_and_by_time(tmp_path, capsys):
    ds = dataset()
    frames = replay_frames(ds, sorted(ds.trajectories)[:4])
    bag = write_bag(tmp_path / "s.bag", ds, frames)
    assert cli.main(["export-bag", str(bag), str(tmp_path / "a")]) == 0
    auto = load_dataset(tmp_path / "a")
    rows = (tmp_path / "a" / "reaches.csv").read_text().splitlines()[1:]
    first, second = rows[0].split(","), rows[1].split(",")
    other = next(o.name for o in ds.scene.objects if o.name != first[5])
    mid = (float(second[2]) + float(second[3])) / 2
    csv_path = tmp_path / "labels.csv"
    csv_path.write_text(f"id,target,start,end\n{first[0]},{other},,\n,-,{mid - 0.05},{mid + 0.05}\n")
    assert cli.main(["export-bag", str(bag), str(tmp_path / "b"), "--labels", str(csv_path)]) == 0
    got = load_dataset(tmp_path / "b")
    assert set(got.trajectories[first[0]].target) == {other}
    assert second[0] not in got.trajectories
    assert len(got.trajectories) == len(auto.trajectories) - 1
    for rid in got.trajectories:
        if rid != first[0]:
            assert got.trajectories[rid].target == auto.trajectories[rid].target


@pytest.mark.parametrize("text, expect", [
    ("id,target\nreach_000,sofa\n", "line 2: target 'sofa' is not a scene object"),
    ("id,target\nreach_999,milk\n", "line 2: no reach 'reach_999'"),
    ("start,end,target\n500,600,milk\n", "line 2: no reach has its middle in [500.0, 600.0]"),
    ("reach,label\nreach_000,milk\n", "line 1: need the columns 'target' and 'id'"),
    ("id,target\nreach_000,milk\nreach_000,banana\n", "line 3: reach reach_000 is labelled already on line 2"),
])
def test_bad_labels_csv_is_a_clear_error(tmp_path, capsys, text, expect):
    ds = dataset()
    bag = write_bag(tmp_path / "s.bag", ds, replay_frames(ds, sorted(ds.trajectories)[:2]))
    (tmp_path / "l.csv").write_text(text)
    assert cli.main(["export-bag", str(bag), str(tmp_path / "o"), "--labels", str(tmp_path / "l.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert expect in err and "l.csv" in err and len(err.splitlines()) == 1


# ----------------------------------------------------------------------------- bad input

def _small_bag(tmp_path, **kw):
    ds = dataset()
    return ds, write_bag(tmp_path / "s.bag", ds, replay_frames(ds, sorted(ds.trajectories)[:2]), **kw)


def _error(args, capsys):
    assert cli.main(["export-bag", *map(str, args)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    return err


def test_bag_without_the_keypoints_topic(tmp_path, capsys):
    _ds, bag = _small_bag(tmp_path, keypoints_topic="/camera/keypoints")
    err = _error([bag, tmp_path / "o"], capsys)
    assert str(bag) in err and "topic /person/keypoints is not in the bag" in err
    assert "/camera/keypoints" in err
    assert cli.main(["export-bag", str(bag), str(tmp_path / "o2"), "--keypoints-topic",
                     "/camera/keypoints"]) == 0


def test_keypoints_topic_of_the_wrong_type(tmp_path, capsys):
    bag = tmp_path / "s.bag"
    with rosbag.Bag(str(bag), "w") as b:
        b.write("/person/keypoints", String(data="x"), rospy.Time.from_sec(T0))
    err = _error([bag, tmp_path / "o"], capsys)
    assert str(bag) in err and "/person/keypoints is std_msgs/String, expected bi_msgs/PersonKeypoints" in err


def test_no_transform_to_the_camera_frame(tmp_path, capsys):
    ds, bag = _small_bag(tmp_path, tf=False)
    err = _error([bag, tmp_path / "o"], capsys)
    assert str(bag) in err and f"no transform from base_link to {ds.scene.frame}" in err
    err = _error([bag, tmp_path / "o", "--base-frame", "world"], capsys)
    assert f"no transform from world to {ds.scene.frame}" in err


def test_no_objects(tmp_path, capsys):
    _ds, bag = _small_bag(tmp_path, objects=False)
    err = _error([bag, tmp_path / "o"], capsys)
    assert str(bag) in err and "topic /scene/objects is not in the bag" in err and "--scene" in err


def test_no_reach_found(tmp_path, capsys):
    ds = dataset()
    tr = ds.trajectories[sorted(ds.trajectories)[0]]
    still = {n: tr.points[n][0] for n in KEYPOINT_NAMES}
    frames = [(T0 + k / 30.0, "p", still) for k in range(60)]
    bag = write_bag(tmp_path / "s.bag", ds, frames)
    err = _error([bag, tmp_path / "o"], capsys)
    assert str(bag) in err and "no reach found in 60 frames of /person/keypoints" in err


def test_no_bag_file(tmp_path, capsys):
    err = _error([tmp_path / "none.bag", tmp_path / "o"], capsys)
    assert "none.bag: no such bag file" in err


def test_refuses_a_non_empty_out_without_force(tmp_path):
    _ds, bag = _small_bag(tmp_path)
    out = tmp_path / "o"
    out.mkdir()
    (out / "keep.txt").write_text("x")
    with pytest.raises(SystemExit, match="already exists; pass --force"):
        cli.main(["export-bag", str(bag), str(out)])
    (out / "trajectories").mkdir()
    (out / "trajectories" / "stale_01.csv").write_text("t,target\n0,\n")
    assert cli.main(["export-bag", str(bag), str(out), "--force"]) == 0
    assert "stale_01" not in load_dataset(out).trajectories      # old trajectories cleared


def test_moving_camera_is_refused(tmp_path):
    ds = dataset()
    frames = replay_frames(ds, sorted(ds.trajectories)[:2])
    bag = tmp_path / "s.bag"
    write_bag(bag, ds, frames, tf=False)
    moved = ds.scene.base_T_camera.copy()
    moved[0, 3] += 0.1
    with rosbag.Bag(str(bag), "a") as b:
        for t, T in ((frames[0][0], ds.scene.base_T_camera), (frames[-1][0], moved)):
            st = rospy.Time.from_sec(t)
            b.write("/tf", TFMessage(transforms=[C.transform_stamped(T, "base_link", ds.scene.frame, st)]), st)
    with pytest.raises(ExportBagError, match="moves in base_link during the recording"):
        export_bag(bag, tmp_path / "o")


# ----------------------------------------------------------------------------- pieces

def test_lookup_chains_transforms_both_ways():
    rng = np.random.default_rng(1)

    def rand():
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        from bi_geometry import make_transform
        return make_transform(rng.normal(size=3), q)
    A, B = rand(), rand()          # world_T_base, world_T_cam... as parent->child edges
    tfs = [("world", "base", 0.0, A), ("world", "cam", 0.0, B)]
    assert np.allclose(lookup(tfs, "base", "cam", 1.0), np.linalg.inv(A) @ B)
    assert np.allclose(lookup(tfs, "cam", "base", 1.0), np.linalg.inv(B) @ A)
    assert lookup(tfs, "base", "elsewhere", 1.0) is None


def test_rests_bridge_noise_and_dropouts_but_not_motion():
    cfg = SegmentConfig()
    t = np.arange(90) / 30.0
    x = np.zeros((90, 3))
    x[30:60, 0] = np.linspace(0, 0.4, 30)        # 1 s move at 0.4 m/s between two rests
    x[60:, 0] = 0.4
    x[70:76] = np.nan                            # a dropped detection while at rest
    sp = wrist_speed(t, x, cfg.speed_window_s)
    got = rests(t, sp, cfg, x)
    assert len(got) == 2 and got[0][0] == 0 and got[1][1] == 89
    assert 25 <= got[0][1] < 32 and 58 < got[1][0] <= 65
    rec = Recording("b", "cam", t + T0, ["p"] * 90, {"wrist": x})
    obj = SceneObject("cup", np.array([0.45, 0.0, 0.0]), "both", np.array([0.06, 0.06, 0.1]))
    (r,) = find_reaches(rec, x, [obj], cfg)       # the rests at the run's edges are the reach's
    assert (r.start, r.end, r.rest, r.target) == (0, 90, got[1], "cup")
    assert math.isclose(r.distance_m, 0.02, abs_tol=1e-9)


def test_a_dropout_over_a_move_is_not_a_rest():
    cfg = SegmentConfig()
    t = np.arange(90) / 30.0
    x = np.zeros((90, 3))
    x[30:60, 0] = np.linspace(0, 0.4, 30)
    x[60:, 0] = 0.4
    x[28:66] = np.nan                            # the hand unseen through the whole move
    sp = wrist_speed(t, x, cfg.speed_window_s)
    got = rests(t, sp, cfg, x)
    assert len(got) == 2 and got[0][1] < 40 and got[1][0] > 50
