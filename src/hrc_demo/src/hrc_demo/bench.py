"""hrc-bench: N randomised episodes, each run with the policies bi, reactive and oblivious (and
bi_hand, bi plus the reactive hand sphere, an extra row).

    ./bin/hrc-bench --episodes 30 --seed 0 --json out/bench/hrc_bench.json [--ssm on]
                    [--latency none|measured|MS]

In-process, not through ROS: the same libraries the demo's nodes use (bi_intent's filter,
ur5_virtual_obstacle's obstacle policy and task sequence, chomp_lite's planner, hrc_sim's
simulator, hrc_demo's executive), the simulator stepping faster than real time. With
--latency none (the default) planning is synchronous (simulated time waits for the planner);
measured charges each stage's wall time to simulated time, MS a stated latency in
milliseconds (hrc_demo.episode explains both). Per episode the draw is: the object the
person goes for, the trajectory of that object from the dataset's test split, and when the
person starts (uniform in [0, 8] s after the robot starts). All three policies see the same
draws.
"""
import argparse
import pathlib
import sys
import time

import numpy as np

from bi_cli import existing_output, write_json

from bi_safety.record import combine as combine_ssm
from hrc_demo.episode import POLICIES, parse_latency


def summarise(results):
    clear = [r.min_clearance for r in results if np.isfinite(r.min_clearance)]
    allc = [c for r in results for c in r.clearances if np.isfinite(c)]
    times = [r.task_time for r in results if np.isfinite(r.task_time)]
    return {
        "episodes": len(results),
        "episodes_person_started": int(sum(r.person_start is not None for r in results)),
        "collisions": int(sum(r.collisions for r in results)),
        "episodes_with_collision": int(sum(r.collisions > 0 for r in results)),
        "min_clearance_m": float(min(clear)) if clear else None,
        "median_clearance_m": float(np.median(allc)) if allc else None,
        "median_episode_min_clearance_m": float(np.median(clear)) if clear else None,
        "redundant_actions": int(sum(r.redundant_actions for r in results)),
        "interrupted_reaches": int(sum(r.interrupted_reaches for r in results)),
        "task_completed": int(sum(r.task_completed for r in results)),
        "task_time_median_s": float(np.median(times)) if times else None,
        "task_time_max_s": float(max(times)) if times else None,
        "replans": int(sum(r.replans for r in results)),
        "plan_failures": int(sum(r.plan_failures for r in results)),
        "planning_time_median_ms": (1000 * float(np.median([p for r in results for p in r.planning_times]))
                                    if any(r.planning_times for r in results) else None),
        "collisions_arm_moving": int(sum(r.collisions_arm_moving for r in results)),
        "latency_median_ms": (1000 * float(np.median([x for r in results for x in r.latencies]))
                              if any(r.latencies for r in results) else None),
        "latency_max_ms": (1000 * float(max(x for r in results for x in r.latencies))
                           if any(r.latencies for r in results) else None),
        **combine_ssm(r.ssm for r in results if r.ssm is not None),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(prog="hrc-bench", description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=30)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default="out/bench/hrc_bench.json")
    ap.add_argument("--dataset", default=None, help="mrl-1 dataset (default: the shipped one)")
    ap.add_argument("--policies", default=",".join(POLICIES))
    ap.add_argument("--model", default=None,
                    help="intent model file from bi-intent train (default: the model demo.launch "
                         "deploys, models/switching_intention.yaml; the paper's network is "
                         "models/default.yaml)")
    ap.add_argument("--force", action="store_true", help="overwrite an existing --json file")
    ap.add_argument("--ssm", choices=("on", "off"), default="off",
                    help="run the speed and separation monitor (bi_safety) every frame and "
                         "apply its speed scale to the simulated arm (default off)")
    ap.add_argument("--latency", default="none",
                    help="none (plan while simulated time stands still, the default), measured "
                         "(charge each stage's wall time to simulated time: the person moves "
                         "on while the robot perceives and plans) or a fixed latency in ms "
                         "from a camera frame to the commands it causes")
    args = ap.parse_args(argv)
    try:
        latency = parse_latency(args.latency)
    except ValueError as exc:
        ap.error(str(exc))
    refused = existing_output(args.json, args.force, "results file", "hrc-bench")
    if refused:
        ap.exit(2, refused + "\n")
    from bi_intent.dataset import load_dataset
    from bi_intent.model_io import load_model
    from hrc_sim.layout import demo_layout
    from hrc_sim.simulator import Simulator
    from hrc_demo.episode import PersonPlan, run_episode
    from hrc_demo.planning import LibraryPlanner
    from hrc_demo.poses import task_poses
    root = pathlib.Path(__file__).resolve().parents[4]
    ds = load_dataset(args.dataset or root / "src/bi_intent_ros/data/mrl1_default")
    model_path = args.model or root / "src/bi_intent_ros/models/switching_intention.yaml"
    model = load_model(model_path)
    policies = [p for p in args.policies.split(",") if p]
    bad = [p for p in policies if p not in POLICIES]
    if bad:
        ap.error(f"--policies: unknown {bad} (known: {', '.join(POLICIES)})")
    rng = np.random.default_rng(args.seed)
    test = list(ds.splits["test"])
    draws = []
    for _ in range(args.episodes):
        tid = str(rng.choice(test))
        draws.append(PersonPlan(tid, ds.trajectories[tid].main_target, float(rng.uniform(0.0, 8.0))))
    sim = Simulator(demo_layout())
    planner = LibraryPlanner(time_limit=1.5)
    poses = task_poses()
    results = {p: [] for p in policies}
    ssm = None
    if args.ssm == "on":
        from bi_safety.monitor import SsmMonitor
        ssm = SsmMonitor()
    t0 = time.time()
    for i, person in enumerate(draws):
        for p in policies:
            planner.planner.reseed([args.seed, i])   # the same episode, whatever ran before it
            r = run_episode(p, person, ds, model, sim, planner, poses, ssm=ssm, latency=latency)
            results[p].append(r)
        print(f"episode {i + 1}/{len(draws)} {person.trajectory} start {person.start:.1f} s: " +
              ", ".join(f"{p} coll {results[p][-1].collisions} clr {results[p][-1].min_clearance:.3f} "
                        f"red {results[p][-1].redundant_actions}" for p in policies), flush=True)
    table = {p: summarise(results[p]) for p in policies}
    out = {"episodes": args.episodes, "seed": args.seed, "wall_time_s": time.time() - t0,
           "model": str(model_path), "ssm": args.ssm, "latency": args.latency,
           "mode": "in-process (no ROS), simulator faster than real time", "policies": table,
           "episodes_detail": [{"trajectory": d.trajectory, "target": d.target, "start": d.start,
                                **{p: {"collisions": results[p][k].collisions,
                                       "min_clearance": results[p][k].min_clearance,
                                       "redundant": results[p][k].redundant_actions,
                                       "interrupted": results[p][k].interrupted_reaches,
                                       "task_time": results[p][k].task_time,
                                       "completed": results[p][k].task_completed,
                                       "ssm": results[p][k].ssm}
                                   for p in policies}} for k, d in enumerate(draws)]}
    write_json(args.json, out, default=float)
    keys = ["collisions", "episodes_with_collision", "min_clearance_m", "median_clearance_m",
            "redundant_actions", "interrupted_reaches", "task_completed", "task_time_median_s", "episodes_person_started",
            "replans", "plan_failures", "planning_time_median_ms"]
    keys.append("collisions_arm_moving")
    if latency is not None:
        keys += ["latency_median_ms", "latency_max_ms"]
    if ssm is not None:
        keys += ["ssm_min_margin_m", "protective_stops", "reduced_speed_time_s", "stopped_time_s",
                 "lost_person_stop_time_s", "first_sight_stops"]
    print("| policy | " + " | ".join(keys) + " |")
    print("|" + " --- |" * (len(keys) + 1))
    for p in policies:
        row = [table[p][k] for k in keys]
        print(f"| {p} | " + " | ".join(f"{v:.3f}" if isinstance(v, float) else str(v) for v in row) + " |")
    print(f"wrote {args.json} ({out['wall_time_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
