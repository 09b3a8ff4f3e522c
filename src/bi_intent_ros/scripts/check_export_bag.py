#!/usr/bin/env python3
"""How well `bi-intent export-bag` labels reaches: generated datasets (the default generator,
sensor noise and dropped detections included) written as real rosbag files the way a replay
is recorded, exported with the default options, and compared with the generator's labels.

  bin/ws-env python src/bi_intent_ros/scripts/check_export_bag.py [--seeds 4] [--per-object 10]

Three recordings per seed: `replay` (one person_id per trajectory, as replay_node publishes),
`session` (one person, each trajectory followed by a 0.8 s return to where the next starts;
generated with p_from_object 0, so that each return ends at the resting position, which has no
generator label),
`switches` (replay of --switches data: some trajectories hold two grasps in a row). Per kind:
trajectories, reaches found, reaches labelled, labels wrong (not one of the trajectory's
targets, or for `replay`/`session` not its main target) and the share of the labelled reaches'
frames whose generator label (where it has one) equals the exported label.
"""
import argparse
import os
import tempfile
from dataclasses import replace
from pathlib import Path

from bi_intent.dataset import Dataset
from bi_intent.export_bag import export_bag
from bi_intent.generator import GeneratorConfig, generate
from bi_intent.ros.session_bag import replay_frames, session_frames, write_session_bag


def check(kind, seed, per_object, tmp):
    cfg = GeneratorConfig(per_object=per_object)
    if kind == "session":         # every reach starts at the resting position, so that every
        cfg = replace(cfg, p_from_object=0.0)   # return is one to score as unlabelled
    scene, trajs, splits = generate(seed, cfg, switches=(kind == "switches"))
    ds = Dataset(root=None, scene=scene, trajectories={t.id: t for t in trajs}, splits=splits)
    ids = sorted(ds.trajectories)
    frames = session_frames(ds, ids) if kind == "session" else replay_frames(ds, ids)
    bag = write_session_bag(Path(tmp) / f"{kind}_{seed}.bag", scene, frames,
                            person=(lambda _t: "p") if kind == "session" else None)
    _s, _t, _sp, reaches, _n = export_bag(bag, Path(tmp) / f"{kind}_{seed}")
    n = {"trajectories": len(ids), "reaches": len(reaches), "labelled": 0, "wrong": 0,
         "frames": 0, "frames_agree": 0}
    # each frame's generator label ("" for the session's return frames)
    seen, truth = {}, []
    for _t, tid, _p in frames:
        k = seen[tid] = seen.get(tid, -1) + 1
        truth.append(ds.trajectories[tid].target[k] if tid else "")
    for r in reaches:
        if not r.target:
            continue
        n["labelled"] += 1
        covered = [frames[k][1] for k in range(r.start, r.end) if frames[k][1]]
        tid = max(set(covered), key=covered.count)        # the trajectory it mostly covers
        allowed = (set(ds.trajectories[tid].target) - {""} if kind == "switches"
                   else {ds.trajectories[tid].main_target})
        n["wrong"] += r.target not in allowed
        for k in range(r.start, r.end):
            if truth[k]:
                n["frames"] += 1
                n["frames_agree"] += truth[k] == r.target
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--per-object", type=int, default=10)
    a = ap.parse_args()
    print("| recording | trajectories | reaches found | labelled | wrong label | frames agreeing % |")
    print("| --- | --- | --- | --- | --- | --- |")
    with tempfile.TemporaryDirectory() as tmp:
        for kind in ("replay", "session", "switches"):
            tot = {}
            for seed in range(a.seeds):
                for k, v in check(kind, seed, a.per_object, tmp).items():
                    tot[k] = tot.get(k, 0) + v
            print(f"| {kind} | {tot['trajectories']} | {tot['reaches']} | {tot['labelled']} | "
                  f"{tot['wrong']} | {100.0 * tot['frames_agree'] / max(tot['frames'], 1):.1f} |")
    print(f"seeds 0..{a.seeds - 1}, {a.per_object} per object; load average "
          f"{' '.join(open('/proc/loadavg').read().split()[:3])}, pid {os.getpid()}")


if __name__ == "__main__":
    main()
