"""The timeline of a dataset replay, without ROS: which trajectories, in which order, and the
time of every frame.

Trajectories follow one another on one time axis: inside a trajectory frames keep the dataset's
own spacing (t_k - t_0), and the next trajectory starts one frame period (1/fps) after the last
frame of the previous one. `time` is the replay clock (seconds from `start`): what the frame is
stamped with. `wall` is when it is due in wall-clock seconds from the start of the replay,
`time / rate_scale`. Under /use_sim_time the replay publishes `time` on /clock, so stamps differ
exactly as the dataset's t do and the filter's velocity (m/s, against `min_speed`) is the same
as `bi-intent evaluate`'s, whatever the rate_scale.
"""
from dataclasses import dataclass
from typing import Dict

import numpy as np


@dataclass
class ReplayFrame:
    time: float                   # replay clock, s (start + offset)
    wall: float                   # s after the replay started, in wall-clock time
    trajectory: str
    index: int                    # frame index in the trajectory
    first: bool                   # first frame of its trajectory
    target: str
    points: Dict[str, np.ndarray]  # camera frame, NaN = unobserved


def select_trajectories(dataset, split="test", trajectory=""):
    """Ids to replay: one trajectory, a split's ids in the split's order, or all (sorted)."""
    if trajectory:
        if trajectory not in dataset.trajectories:
            raise KeyError(f"{dataset.root}: no trajectory {trajectory!r} "
                           f"(have {', '.join(sorted(dataset.trajectories)[:10])}...)")
        return [trajectory]
    if split == "all":
        return sorted(dataset.trajectories)
    if split not in dataset.splits:
        raise KeyError(f"{dataset.root}: no split {split!r} (have {', '.join(dataset.splits)})")
    return list(dataset.splits[split])


def schedule(dataset, ids, rate_scale=1.0, start=0.0):
    """Yield ReplayFrame for every frame of the trajectories `ids`, in order."""
    if not rate_scale > 0:
        raise ValueError(f"rate_scale must be > 0, got {rate_scale}")
    period = 1.0 / dataset.scene.fps
    offset = 0.0
    for tid in ids:
        traj = dataset.trajectories[tid]
        t0 = float(traj.t[0])
        for k in range(len(traj)):
            rel = offset + float(traj.t[k]) - t0
            yield ReplayFrame(time=start + rel, wall=rel / rate_scale, trajectory=tid, index=k,
                              first=(k == 0), target=traj.target[k],
                              points={n: traj.points[n][k] for n in traj.points})
        offset += float(traj.t[-1]) - t0 + period
