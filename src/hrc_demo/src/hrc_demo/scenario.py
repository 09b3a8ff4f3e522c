"""The demo's scenarios: which person trajectory is replayed, and when, in each case.

The paper's demonstration (section V-B, Fig. 5) has two cases, run in turn with a reset between:
1. the person reaches for the banana while the robot fetches the milk (the person starts once the
   robot holds the milk): banana leaves the robot's sequence, the robot does milk then cereal;
2. the person reaches for the milk while the robot is on its way to it (the person starts as the
   robot starts the milk subtask): the robot abandons milk and does banana then cereal.

A trigger is "started:X" (the executive started subtask X), "grasped:X" (the robot holds X) or
"time:S" (S seconds after the case started), followed by `delay` seconds.
"""
from dataclasses import dataclass

import numpy as np


def reach_start(dataset, trajectory, margin=0.08):
    """First frame of the reach proper: some test trajectories begin with the hand still at the
    object the person held before (the paper's "from the milk straight on to the cereal"); a
    replay that began there would be read as the person grasping that object (task_node's
    "grasped": wrist within 0.08 m of its box). The replay starts at the first frame after which
    the wrist stays farther than `margin` from every other object's box."""
    from bi_geometry import apply_transform as apply
    from ur5_virtual_obstacle.tasks import distance_to_box
    traj = dataset.trajectories[trajectory]
    target = traj.main_target
    w = apply(dataset.scene.base_T_camera, traj.points["wrist"])
    others = [o for o in dataset.scene.objects if o.name != target]
    near = [bool(np.all(np.isfinite(p)) and min(distance_to_box(p, o.position, o.size)
                                                 for o in others) <= margin) for p in w]
    last = max([k for k, n in enumerate(near) if n], default=-1)
    return last + 1


@dataclass
class Case:
    name: str
    target: str
    trajectory: str
    trigger: str
    delay: float = 0.0
    linger: float = 1.0     # s the person stays at the end pose (holding the object) before leaving
    leave_after: float = None   # s into the reach the person walks away (None: completes it)
    snapshots: bool = True  # images at the key moments (the repeats of a case take none)


# default trajectories: test-split ones the shipped model predicts (see README: the shipped
# model mispredicts some test trajectories, e.g. milk_06 stays "banana" throughout)
SCENARIOS = {
    "paper": [Case("1_banana", "banana", "banana_07", "grasped:milk", 0.2),
              Case("2_milk", "milk", "milk_07", "started:milk", 0.3)],
    "banana": [Case("1_banana", "banana", "banana_07", "grasped:milk", 0.2)],
    "milk": [Case("2_milk", "milk", "milk_07", "started:milk", 0.3)],
    # robustness: the person starts for the banana and leaves the scene 0.6 s into the reach
    "leave": [Case("leave_banana", "banana", "banana_07", "grasped:milk", 0.2, linger=0.0,
                   leave_after=0.6)],
}


def scenario_cases(name, dataset=None, seed=0, repeats=1):
    """The cases of scenario `name`; seed > 0 draws each case's trajectory from the dataset's
    test split for the same target instead of the default one. repeats > 1 runs the scenario's
    cases that many times in turn (named NAME, NAME_r2, ...; with seed > 0 each repetition draws
    again): many reactions from one launch, for the reaction time's distribution. Only the first
    repetition takes the snapshots (the same moments again; the simulator's render holds it
    ~30 ms, which on a reaction would be counted in its time)."""
    if name not in SCENARIOS:
        raise ValueError(f"scenario: unknown {name!r} (known: {', '.join(SCENARIOS)})")
    if int(repeats) < 1:
        raise ValueError(f"scenario: repeats must be >= 1, got {repeats!r}")
    cases = [Case(**dict(vars(c), name=c.name if k == 0 else f"{c.name}_r{k + 1}",
                         snapshots=c.snapshots and k == 0))
             for k in range(int(repeats)) for c in SCENARIOS[name]]
    if seed and dataset is not None:
        rng = np.random.default_rng(seed)
        for c in cases:
            ids = [i for i in dataset.splits["test"]
                   if dataset.trajectories[i].main_target == c.target]
            if ids:
                c.trajectory = str(rng.choice(ids))
    return cases


def trigger_fired(trigger, elapsed, started, holding):
    """Has the case's trigger fired? started: subtasks the executive started; holding: the
    object in the gripper now."""
    kind, _, arg = trigger.partition(":")
    if kind == "started":
        return arg in started
    if kind == "grasped":
        return holding == arg
    if kind == "time":
        return elapsed >= float(arg)
    raise ValueError(f"trigger: unknown kind in {trigger!r} (started:X, grasped:X, time:S)")
