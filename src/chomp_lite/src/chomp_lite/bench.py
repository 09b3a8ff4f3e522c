"""chomp-bench: CHOMP against OMPL RRTConnect+simplify on the same scenarios and FCL checker.

    ./bin/chomp-bench SCENARIOS.yaml --json OUT.json [--repeats N] [--params chomp.yaml] [--no-peer]
    ./bin/chomp-bench --random N --seed S [--no-tabletop] --json OUT.json [--peer-every K]

Random mode draws N scenes with chomp_lite.random_scenes (and plans on the tabletop, or on the
table alone with --no-tabletop). The peer runs on every K-th scene (default every scene) and on
every scene CHOMP failed, there with --drop-time s (default 10): a scene neither solves is
``dropped`` (kept in the JSON, out of the success rate). Each scene's entry also carries
``category`` (tabletop, obstacles, hand_close), ``code`` (PlanFailure name) and
``initialization`` (the initial path of the first result); the summary
adds ``dropped``, ``time_ms_p95`` and ``failures_by_category``.

For each scenario: a cold plan (``repeats`` times, timings median/p90); for scenarios with a
``motion`` the replans: before each, the obstacles move by ``wrist_step`` and the start moves
one camera frame (1/30 s) along the current trajectory, and the planner is warm-started from
the remainder of the current trajectory. The peer solves the cold problems ``repeats`` times
with the same clearances through the same Scene. Every returned path (both planners) is checked
again with the same dense FCL verification, and that check is what ``collision_free`` and
``min_clearance_m`` report. Printed: a per-scenario table and the ratios CHOMP / peer.
"""

import argparse
import sys
import time

import numpy as np
import yaml

from bi_cli import existing_output, write_json

from . import peer as peer_mod
from .parameters import ChompParameters
from .planner import Planner
from .scenarios import ScenarioError, load_scenarios

FRAME = 1.0 / 30.0


def _path_length(P):
    return float(np.linalg.norm(np.diff(np.asarray(P), axis=0), axis=1).sum()) if P is not None and len(P) > 1 else float("nan")


def _stats(ms):
    ms = np.asarray(ms, float)
    if not len(ms):
        return float("nan"), float("nan")
    return float(np.median(ms)), float(np.percentile(ms, 90))


def _sample(traj, times, t):
    """Configuration of a timed trajectory at time t (linear between waypoints)."""
    t = min(max(t, times[0]), times[-1])
    return np.array([np.interp(t, times, traj[:, j]) for j in range(traj.shape[1])])


def _remainder(traj, times, t):
    keep = times > t
    return np.vstack([_sample(traj, times, t), traj[keep]])


def run_scenario(planner, sc, repeats, peer=None):
    p = planner.params
    spheres, boxes = sc.spheres_and_boxes(0)
    scene = planner.build_scene(spheres, boxes)
    ends = scene.check(np.vstack([sc.start, sc.goal]), (0.0, 0.0, 0.0))
    thresholds = planner.requirements(ends)
    straight = scene.verify_path(np.vstack([sc.start, sc.goal]), p.verify_resolution, thresholds)
    rec = {"name": sc.name, "straight_path_person_clearance_m": straight.person_distance,
           "straight_path_static_clearance_m": straight.static_distance}
    times, cpu, results = [], [], []
    for _ in range(repeats):
        c0 = time.process_time()
        r = planner.plan(sc.start, sc.goal, spheres, boxes)
        cpu.append((time.process_time() - c0) * 1e3)
        times.append(r.planning_time * 1e3)
        results.append(r)
    r = results[0]
    ok = all(x.success for x in results)
    rec["code"] = next((x.code.name for x in results if not x.success), "NONE")
    rec["initialization"] = r.initialization             # the initial path the result came from
    check = scene.verify_path(r.trajectory, p.verify_resolution, (-np.inf,) * 3) if r.success else None
    med, p90 = _stats(times)
    rec.update({
        "success": ok, "reason": r.reason, "time_ms_median": med, "time_ms_p90": p90,
        "cpu_ms_median": _stats(cpu)[0],
        "iterations": int(r.iterations), "attempts": int(r.attempts),
        "path_length_rad": r.path_length if r.success else float("nan"),
        "min_clearance_m": check.min_distance if check else float("nan"),
        "person_clearance_m": check.person_distance if check else float("nan"),
        "static_clearance_m": check.static_distance if check else float("nan"),
        "collision_free": bool(check and check.min_distance > 0 and check.self_distance > 0),
        "duration_s": float(r.times[-1]) if r.success else float("nan"),
    })
    # moving obstacle: warm-started replans
    if sc.replans and r.success:
        wt, wcpu, wok, wit, wclear, wcold = [], [], [], [], [], []
        cur, cur_t, start = r.trajectory, r.times, sc.start
        for i in range(1, sc.replans + 1):
            start = _sample(cur, cur_t, FRAME)
            sp_i, bx_i = sc.spheres_and_boxes(i)
            warm = _remainder(cur, cur_t, FRAME)
            c0 = time.process_time()
            rw = planner.plan(start, sc.goal, sp_i, bx_i, warm_start=warm)
            wcpu.append((time.process_time() - c0) * 1e3)
            wt.append(rw.planning_time * 1e3)
            wok.append(rw.success)
            wit.append(rw.iterations)
            if rw.success:
                chk = planner.build_scene(sp_i, bx_i).verify_path(rw.trajectory, p.verify_resolution,
                                                                   (-np.inf,) * 3)
                wclear.append(chk.min_distance)
                cur, cur_t = rw.trajectory, rw.times
            rc = planner.plan(start, sc.goal, sp_i, bx_i)          # same problem, cold
            wcold.append(rc.planning_time * 1e3)
        med_w, p90_w = _stats(wt)
        rec["replans"] = {
            "count": sc.replans, "success_rate": float(np.mean(wok)),
            "time_ms_median": med_w, "time_ms_p90": p90_w, "cpu_ms_median": _stats(wcpu)[0],
            "iterations_median": float(np.median(wit)),
            "min_clearance_m": float(min(wclear)) if wclear else float("nan"),
            "cold_time_ms_median": _stats(wcold)[0],
        }
    if peer is not None:
        pt, pl, pc, ppc, pok, pcalls, split = [], [], [], [], [], [], []
        for _ in range(repeats):
            P, dt, calls = peer.plan(scene, sc.start, sc.goal, thresholds)
            pt.append(dt * 1e3)
            pcalls.append(calls)
            split.append(peer.last_split)
            if P is None:
                pok.append(False)
                continue
            chk = scene.verify_path(P, p.verify_resolution, (-np.inf,) * 3)
            free = chk.min_distance > 0 and chk.self_distance > 0
            pok.append(bool(free))
            pl.append(_path_length(P))
            pc.append(chk.min_distance)
            ppc.append(chk.person_distance)
        med, p90 = _stats(pt)
        rec["peer"] = {
            "planner": "ompl.RRTConnect+simplifySolution", "success_rate": float(np.mean(pok)),
            "time_ms_median": med, "time_ms_p90": p90,
            "path_length_rad": float(np.median(pl)) if pl else float("nan"),
            "min_clearance_m": float(np.median(pc)) if pc else float("nan"),
            "person_clearance_m": float(np.median(ppc)) if ppc else float("nan"),
            "plan_ms_median": float(np.nanmedian([1e3 * x[0] for x in split])),
            "simplify_ms_median": float(np.nanmedian([1e3 * x[1] for x in split])),
            "state_checks_median": float(np.median([c[0] for c in pcalls])),
            "motion_checks_median": float(np.median([c[1] for c in pcalls])),
        }
    return rec


def decide_dropped(planner, sc, rec, peer, drop_time):
    """A scene CHOMP failed on is dropped when the peer, given ``drop_time`` s, finds no
    verified path either (no planner solved it: not counted as a CHOMP failure)."""
    rec["dropped"] = False
    if rec["success"] or peer is None:
        return rec
    pe = rec.get("peer")
    if pe is None or pe["success_rate"] == 0:
        spheres, boxes = sc.spheres_and_boxes(0)
        scene = planner.build_scene(spheres, boxes)
        thresholds = planner.requirements(scene.check(np.vstack([sc.start, sc.goal]), (0.0, 0.0, 0.0)))
        keep = peer.time_limit
        peer.time_limit = drop_time
        try:
            P, dt, _ = peer.plan(scene, sc.start, sc.goal, thresholds)
        finally:
            peer.time_limit = keep
        solved = P is not None and _free(scene.verify_path(P, planner.params.verify_resolution, (-np.inf,) * 3))
        rec["drop_check"] = {"peer_time_limit_s": drop_time, "peer_solved": bool(solved), "time_ms": dt * 1e3}
        rec["dropped"] = not solved
    return rec


def _free(chk):
    return bool(chk.min_distance > 0 and chk.self_distance > 0)


def category_breakdown(recs):
    """Failures (non-dropped scenes CHOMP failed) per category value: {key: {value: [failed, scenes]}}."""
    out = {}
    for key in ("tabletop", "obstacles", "hand_close"):
        d = {}
        for r in recs:
            if r.get("dropped") or "category" not in r:
                continue
            v = str(r["category"][key])
            d.setdefault(v, [0, 0])
            d[v][0] += int(not r["success"])
            d[v][1] += 1
        out[key] = d
    return out


def _nanmin(a):
    a = np.asarray(a, float)
    return float(np.nanmin(a)) if np.any(np.isfinite(a)) else float("nan")


def summarize(recs):
    dropped = [r for r in recs if r.get("dropped")]
    recs = [r for r in recs if not r.get("dropped")]
    def col(key, sub=None):
        vals = [(r[sub][key] if sub else r[key]) for r in recs if (sub is None or sub in r)]
        return np.array([v for v in vals if v is not None], float)
    out = {"scenarios": len(recs),
           "success_rate": float(np.mean([r["success"] for r in recs])),
           "time_ms_median": float(np.median(col("time_ms_median"))),
           "time_ms_p90_max": float(np.max(col("time_ms_p90"))),
           "time_ms_p95": float(np.percentile(col("time_ms_median"), 95)),
           "dropped": len(dropped),
           "cpu_ms_median": float(np.median(col("cpu_ms_median"))),
           "min_clearance_m": _nanmin(col("min_clearance_m")),
           "person_clearance_m": _nanmin(col("person_clearance_m")),
           # every returned path collision-free in the re-check (a failed plan returns none)
           "collision_free_all": bool(all(r["collision_free"] for r in recs if r["success"]))}
    w = [r for r in recs if "replans" in r]
    if w:
        out["replan_time_ms_median"] = float(np.median(col("time_ms_median", "replans")))
        out["replan_cpu_ms_median"] = float(np.median(col("cpu_ms_median", "replans")))
        out["replan_success_rate"] = float(np.mean(col("success_rate", "replans")))
        out["replan_min_clearance_m"] = _nanmin(col("min_clearance_m", "replans"))
    pr = [r for r in recs if "peer" in r]
    if pr:
        pr = [r for r in pr if r["success"] and r["peer"]["success_rate"] > 0] or pr
        ct = np.array([r["time_ms_median"] for r in pr])
        pt = np.array([r["peer"]["time_ms_median"] for r in pr])
        cl = np.array([r["path_length_rad"] for r in pr])
        pl = np.array([r["peer"]["path_length_rad"] for r in pr])
        cc = np.array([r["person_clearance_m"] for r in pr])
        pc = np.array([r["peer"]["person_clearance_m"] for r in pr])
        out["peer"] = {
            "success_rate": float(np.mean([r["peer"]["success_rate"] for r in recs if "peer" in r])),
            "scenes": len([r for r in recs if "peer" in r]),
            "time_ms_median": float(np.median(pt)),
            "plan_only_ms_median": float(np.median([r["peer"]["plan_ms_median"] for r in pr])),
            "speedup_median": float(np.nanmedian(pt / ct)),            # peer time / CHOMP time
            "time_ratio_median": float(np.nanmedian(ct / pt)),         # CHOMP / peer
            "path_length_ratio_median": float(np.nanmedian(cl / pl)),  # CHOMP / peer
            "person_clearance_ratio_median": float(np.nanmedian(cc / pc)),   # CHOMP / peer
        }
    if any("category" in r for r in recs):
        out["failures_by_category"] = category_breakdown(recs)
        out["failure_codes"] = {c: sum(r.get("code") == c for r in recs if not r["success"])
                                for c in sorted({r.get("code") for r in recs if not r["success"]})}
    return out


def _fmt(v, f="{:.1f}"):
    return "-" if v is None or (isinstance(v, float) and not np.isfinite(v)) else f.format(v)


def print_table(recs, summ, out=None):
    out = out or sys.stdout
    # clearances in the table: to the person's spheres (the static minimum, 2.9 cm between the
    # upper-arm housing and the table whatever the path, is in the summary line and the JSON)
    hdr = (f"{'scenario':<36}{'ok':>4}{'ms med':>8}{'ms p90':>8}{'iter':>6}{'len':>7}{'pers cm':>9}"
           f"{'warm ms':>9}{'peer ms':>9}{'peer len':>9}{'peer cm':>8}")
    print(hdr, file=out)
    for r in recs:
        w = r.get("replans", {})
        pe = r.get("peer", {})
        print(f"{r['name']:<36}{'yes' if r['success'] else 'NO':>4}{_fmt(r['time_ms_median']):>8}"
              f"{_fmt(r['time_ms_p90']):>8}{r['iterations']:>6}{_fmt(r['path_length_rad'], '{:.2f}'):>7}"
              f"{_fmt(100 * r['person_clearance_m']):>9}{_fmt(w.get('time_ms_median')):>9}"
              f"{_fmt(pe.get('time_ms_median')):>9}{_fmt(pe.get('path_length_rad'), '{:.2f}'):>9}"
              f"{_fmt(100 * pe['person_clearance_m'] if pe else None):>8}", file=out)
    print(f"CHOMP: success {100 * summ['success_rate']:.1f}% of {summ['scenarios']}"
          + (f" ({summ['dropped']} dropped: no planner solved them)" if summ.get("dropped") else "")
          + f", median plan {summ['time_ms_median']:.1f} ms (p95 {summ['time_ms_p95']:.1f} ms) "
          f"(CPU {summ['cpu_ms_median']:.1f} ms), "
          f"min clearance {100 * summ['min_clearance_m']:.1f} cm (person {100 * summ['person_clearance_m']:.1f} cm), "
          f"collision-free {summ['collision_free_all']}", file=out)
    if "failures_by_category" in summ:
        parts = [f"{k}={v}: {f}/{n}" for k, d in summ["failures_by_category"].items() for v, (f, n) in sorted(d.items())]
        print("failures by category (failed/scenes): " + ", ".join(parts), file=out)
        print(f"failure codes: {summ['failure_codes']}", file=out)
    if "replan_time_ms_median" in summ:
        print(f"warm replans (moving obstacle): median {summ['replan_time_ms_median']:.1f} ms "
              f"(CPU {summ['replan_cpu_ms_median']:.1f} ms), success "
              f"{100 * summ['replan_success_rate']:.0f}%, min clearance {100 * summ['replan_min_clearance_m']:.1f} cm",
              file=out)
    if "peer" in summ:
        pe = summ["peer"]
        print(f"peer (OMPL RRTConnect + simplify): success {100 * pe['success_rate']:.0f}%, median "
              f"{pe['time_ms_median']:.1f} ms (RRTConnect alone {pe['plan_only_ms_median']:.1f} ms)", file=out)
        print(f"ratios CHOMP/peer (median over scenarios): time {pe['time_ratio_median']:.3f} "
              f"(peer {pe['speedup_median']:.1f}x slower), path length {pe['path_length_ratio_median']:.2f}, "
              f"clearance to the person {pe['person_clearance_ratio_median']:.2f}", file=out)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="chomp-bench", description=__doc__.split("\n\n")[0])
    ap.add_argument("scenarios", nargs="?", help="scenario YAML (see DESIGN.md)")
    ap.add_argument("--random", type=int, metavar="N", help="draw N random scenes instead of a scenario file")
    ap.add_argument("--seed", type=int, default=0, help="random scenes' seed (default 0)")
    ap.add_argument("--no-tabletop", action="store_true", help="random scenes on the table alone (no objects)")
    ap.add_argument("--peer-every", type=int, default=1, metavar="K",
                    help="random mode: the peer on every K-th scene (and on every CHOMP failure)")
    ap.add_argument("--drop-time", type=float, default=10.0,
                    help="random mode: the peer's time limit (s) deciding that a scene is unsolvable")
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--repeats", type=int, help="timed repetitions per scenario (default 5; random scenes 1)")
    ap.add_argument("--params", help="YAML of chomp parameters (e.g. config/chomp_planning.yaml)")
    ap.add_argument("--no-peer", action="store_true", help="skip the OMPL peer")
    ap.add_argument("--only", help="comma-separated scenario names")
    ap.add_argument("--force", action="store_true", help="overwrite an existing --json file")
    args = ap.parse_args(argv)
    refused = existing_output(args.json, args.force, "results file", "chomp-bench")
    if refused:
        ap.exit(2, refused + "\n")
    if args.repeats is None:
        args.repeats = 1 if args.random is not None else 5
    if args.repeats < 1:
        ap.error("--repeats must be >= 1")
    if (args.random is None) == (args.scenarios is None):
        ap.error("give a scenario file or --random N (not both)")
    if args.random is not None and (args.random < 1 or args.peer_every < 1 or not args.drop_time > 0):
        ap.error("--random N and --peer-every K must be >= 1, --drop-time > 0")
    scs = []
    if args.scenarios:
        try:
            scs = load_scenarios(args.scenarios)
        except ScenarioError as exc:
            print(f"chomp-bench: {exc}", file=sys.stderr)
            return 2
    if args.only:
        keep = [k for k in args.only.split(",") if k]
        unknown = [k for k in keep if k not in {s.name for s in scs}]
        if args.random is not None:
            ap.exit(2, "chomp-bench: --only picks scenarios of a file, not --random scenes\n")
        if unknown or not keep:
            ap.exit(2, f"chomp-bench: --only: unknown scenario(s) {', '.join(unknown) or '(none given)'}; "
                       f"known: {', '.join(s.name for s in scs)}\n")
        scs = [s for s in scs if s.name in keep]
    params = ChompParameters()
    if args.params:
        try:
            with open(args.params) as f:
                doc = yaml.safe_load(f) or {}
            params, _ = ChompParameters.from_params(doc.get("chomp", doc), args.params)
        except (OSError, yaml.YAMLError, ValueError, TypeError) as exc:
            print(f"chomp-bench: {exc}", file=sys.stderr)
            return 2
    if args.random is not None:
        from .random_scenes import random_scenes, scene_planner
        planner = scene_planner(tabletop=not args.no_tabletop, params=params)
        t0 = time.time()
        scs = random_scenes(planner, args.random, args.seed, tabletop=not args.no_tabletop)
        print(f"drew {len(scs)} scenes in {time.time() - t0:.1f} s (load average {_loadavg()})")
    else:
        planner = Planner(params)
    peer = None
    if not args.no_peer:
        if peer_mod.available():
            peer = peer_mod.RRTConnectPeer(planner.kin, resolution=params.verify_resolution, seed=params.seed)
        else:
            print(f"chomp-bench: peer skipped, ompl not importable ({peer_mod.OMPL_ERROR})", file=sys.stderr)
    planner.plan(scs[0].start, scs[0].goal)        # warm caches (invariant pairs, metric)
    t0 = time.time()
    recs = []
    for i, sc in enumerate(scs):
        use_peer = peer if (args.random is None or i % args.peer_every == 0) else None
        rec = run_scenario(planner, sc, args.repeats, use_peer)
        if args.random is not None:
            rec["category"] = sc.category
            rec["start"], rec["goal"] = [float(v) for v in sc.start], [float(v) for v in sc.goal]
            rec["obstacles"] = sc.obstacles
            decide_dropped(planner, sc, rec, peer, args.drop_time)
            if not rec["success"]:
                print(f"  {sc.name}: {'dropped' if rec['dropped'] else 'FAILED'} ({rec['code']}): "
                      f"{rec['reason']}", file=sys.stderr)
        recs.append(rec)
    summ = summarize(recs)
    summ["wall_time_s"] = time.time() - t0
    summ["load_average"] = _loadavg()
    print_table(recs, summ)
    print(f"wall time {summ['wall_time_s']:.0f} s, load average {summ['load_average']}")
    if args.json:
        write_json(args.json, {"summary": summ, "scenarios": recs, "parameters": vars(params)}, default=float)
    return 0 if summ["success_rate"] == 1.0 else 1


def _loadavg():
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "?"


if __name__ == "__main__":
    sys.exit(main())
