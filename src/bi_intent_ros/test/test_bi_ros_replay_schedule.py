"""bi_intent.ros.replay_schedule: the replay's timeline keeps the dataset's spacing."""
import numpy as np
import pytest

from pathlib import Path

from bi_intent.dataset import load_dataset
from bi_intent.ros.replay_schedule import schedule, select_trajectories

DATA = Path(__file__).resolve().parents[1] / "data" / "mrl1_default"


@pytest.fixture(scope="module")
def ds():
    return load_dataset(DATA)


def test_selection(ds):
    assert select_trajectories(ds, "test") == ds.splits["test"]
    assert select_trajectories(ds, "all") == sorted(ds.trajectories)
    tid = ds.splits["train"][0]
    assert select_trajectories(ds, "test", tid) == [tid]
    with pytest.raises(KeyError, match="nope"):
        select_trajectories(ds, "test", "nope")
    with pytest.raises(KeyError, match="val"):
        select_trajectories(ds, "val")


def test_timeline_keeps_spacing_and_separates_trajectories(ds):
    ids = ds.splits["test"][:3]
    frames = list(schedule(ds, ids, rate_scale=4.0, start=1000.0))
    assert len(frames) == sum(len(ds.trajectories[i]) for i in ids)
    assert [f.trajectory for f in frames if f.first] == ids
    times = np.array([f.time for f in frames])
    assert np.all(np.diff(times) > 0)
    np.testing.assert_allclose([f.wall for f in frames], (times - 1000.0) / 4.0)
    k = 0
    for tid in ids:
        tr = ds.trajectories[tid]
        seg = times[k:k + len(tr)]
        np.testing.assert_allclose(np.diff(seg), np.diff(tr.t), atol=1e-9)
        if k:
            assert seg[0] - times[k - 1] == pytest.approx(1.0 / ds.scene.fps)
        assert [f.target for f in frames[k:k + len(tr)]] == tr.target
        np.testing.assert_array_equal(frames[k].points["wrist"], tr.points["wrist"][0])
        k += len(tr)


def test_rate_scale_must_be_positive(ds):
    with pytest.raises(ValueError):
        list(schedule(ds, ds.splits["test"], rate_scale=0))
