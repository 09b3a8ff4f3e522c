#!/usr/bin/env python3
"""Shortening on and off (``shorten_steps`` 0, the default, and 3) on the same random scenes, in one
process, scene by scene interleaved so that both see the same load; the OMPL peer once per
K-th scene, its one path shared by both, so the two path-length ratios differ only by CHOMP.

    bin/ws-env python src/chomp_lite/scripts/bench_shortening.py --seed 12 --no-tabletop \
        [--scenes 200] [--peer-every 5] [--json out.json]

Prints, per setting: success, path length over the straight joint line (median, mean), CPU
time of the plan (median, p95, and the median per-scene ratio to shortening off), the warm
replans of the bench (obstacle moved 2 cm, 3 per scene: CPU median, share that iterated,
success), the smallest person clearance, and the median CHOMP / OMPL path length over the
scenes all three solved.
"""

import argparse
import sys
import time

import numpy as np

from bi_cli import existing_output, write_json
from chomp_lite import peer as peer_mod
from chomp_lite.bench import FRAME, _remainder, _sample
from chomp_lite.parameters import ChompParameters
from chomp_lite.random_scenes import random_scenes, scene_planner


def _plan_scene(pl, sc):
    sp, bx = sc.spheres_and_boxes(0)
    c0 = time.process_time()
    r = pl.plan(sc.start, sc.goal, sp, bx)
    rec = {"ok": r.success, "cpu_ms": (time.process_time() - c0) * 1e3, "init": r.initialization,
           "length": r.path_length if r.success else None,
           "person_m": r.person_clearance if r.success else None, "warm": []}
    if r.success:
        cur, cur_t = r.trajectory, r.times
        for i in range(1, sc.replans + 1):
            sp_i, bx_i = sc.spheres_and_boxes(i)
            c0 = time.process_time()
            rw = pl.plan(_sample(cur, cur_t, FRAME), sc.goal, sp_i, bx_i, warm_start=_remainder(cur, cur_t, FRAME))
            rec["warm"].append(((time.process_time() - c0) * 1e3, rw.iterations, rw.success))
            if rw.success:
                cur, cur_t = rw.trajectory, rw.times
    return rec


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--scenes", type=int, default=200)
    ap.add_argument("--no-tabletop", action="store_true")
    ap.add_argument("--peer-every", type=int, default=5, help="OMPL on every K-th scene (0: never)")
    ap.add_argument("--json")
    ap.add_argument("--force", action="store_true", help="overwrite an existing --json file")
    args = ap.parse_args(argv)
    refused = existing_output(args.json, args.force, "results file", "bench_shortening")
    if refused:
        ap.exit(2, refused + "\n")
    tab = not args.no_tabletop
    settings = {"off": ChompParameters(shorten_steps=0), "on": ChompParameters(shorten_steps=3)}
    pls = {k: scene_planner(tabletop=tab, params=p) for k, p in settings.items()}
    kin = pls["off"].kin
    scs = random_scenes(pls["off"], args.scenes, args.seed, tabletop=tab)
    peer = None
    if args.peer_every and peer_mod.available():
        peer = peer_mod.RRTConnectPeer(kin, resolution=settings["off"].verify_resolution,
                                       seed=settings["off"].seed)
    for pl in pls.values():
        pl.plan(scs[0].start, scs[0].goal)                 # warm caches
    load0, t0 = open("/proc/loadavg").read().split()[:3], time.time()
    rows = []
    for i, sc in enumerate(scs):
        row = {"name": sc.name, "straight": float(np.linalg.norm(sc.goal - sc.start))}
        for k, pl in pls.items():
            row[k] = _plan_scene(pl, sc)
        if peer is not None and i % args.peer_every == 0:
            sp, bx = sc.spheres_and_boxes(0)
            scene = pls["off"].build_scene(sp, bx)
            thr = pls["off"].requirements(scene.check(np.vstack([sc.start, sc.goal]), (0.0, 0.0, 0.0)))
            P, _, _ = peer.plan(scene, sc.start, sc.goal, thr)
            if P is not None:
                chk = scene.verify_path(P, settings["off"].verify_resolution, (-np.inf,) * 3)
                if chk.min_distance > 0 and chk.self_distance > 0:
                    row["ompl"] = float(np.linalg.norm(np.diff(P, axis=0), axis=1).sum())
            row.setdefault("ompl", None)
        rows.append(row)
    summary = {"seed": args.seed, "tabletop": tab, "scenes": len(rows), "load_start": load0,
               "load_end": open("/proc/loadavg").read().split()[:3],
               "utc": [time.strftime("%H:%M", time.gmtime(t0)), time.strftime("%H:%M", time.gmtime())]}
    off_cpu = np.array([r["off"]["cpu_ms"] for r in rows])
    peered = [r for r in rows if r.get("ompl") and r["off"]["ok"] and r["on"]["ok"]]
    for k in pls:
        recs = [r[k] for r in rows]
        cpu = np.array([x["cpu_ms"] for x in recs])
        rel = np.array([x["length"] / r["straight"] for x, r in zip(recs, rows) if x["ok"]])
        warm = [w for x in recs for w in x["warm"]]
        summary[k] = {
            "success": int(sum(x["ok"] for x in recs)),
            "length_over_straight_median": float(np.median(rel)), "length_over_straight_mean": float(rel.mean()),
            "cpu_ms_median": float(np.median(cpu)), "cpu_ms_p95": float(np.percentile(cpu, 95)),
            "cpu_over_off_median": float(np.median(cpu / off_cpu)),
            "warm_cpu_ms_median": float(np.median([w[0] for w in warm])) if warm else None,
            "warm_iterated_share": float(np.mean([w[1] > 0 for w in warm])) if warm else None,
            "warm_success": float(np.mean([w[2] for w in warm])) if warm else None,
            "person_clearance_min_m": float(min(x["person_m"] for x in recs if x["ok"])),
            "ompl_scenes": len(peered),
            "path_length_ratio_median": (float(np.median([r[k]["length"] / r["ompl"] for r in peered]))
                                         if peered else None),
        }
    if peered:
        summary["straight_over_ompl_median"] = float(np.median([r["straight"] / r["ompl"] for r in peered]))
    for k in pls:
        s = summary[k]
        print(f"{k}: success {s['success']}/{len(rows)}, length / straight median {s['length_over_straight_median']:.3f} "
              f"(mean {s['length_over_straight_mean']:.3f}), CPU median {s['cpu_ms_median']:.1f} ms "
              f"(p95 {s['cpu_ms_p95']:.1f}, per-scene ratio to off {s['cpu_over_off_median']:.3f}), warm CPU "
              f"{s['warm_cpu_ms_median']:.1f} ms ({100 * s['warm_iterated_share']:.1f} % iterated, success "
              f"{100 * s['warm_success']:.1f} %), person min {100 * s['person_clearance_min_m']:.1f} cm, "
              f"CHOMP / OMPL {s['path_length_ratio_median'] if s['path_length_ratio_median'] is None else round(s['path_length_ratio_median'], 3)}"
              f" on {s['ompl_scenes']} scenes")
    if peered:
        print(f"straight line / OMPL (the bound of the ratio): {summary['straight_over_ompl_median']:.3f}")
    print(f"load average {' '.join(summary['load_start'])} -> {' '.join(summary['load_end'])}, UTC "
          f"{summary['utc'][0]}-{summary['utc'][1]}")
    if args.json:
        write_json(args.json, {"summary": summary, "rows": rows}, default=float)
    return 0


if __name__ == "__main__":
    sys.exit(main())
