#!/usr/bin/env python3
"""`make figures`: rerun every benchmark whose figures the README quotes, on this machine, into
one folder (default out/figures/), with the machine's description and one markdown summary.

Each step runs one of the README's own commands (its JSON into the folder, its output into
NAME.log and NAME.err), and the summary (summary.md, and figures.json for programs) gives per
step the command, its exit status, its wall time, the load average before and after it, and
what it printed (its markdown tables as tables). A step whose program is not there (e.g.
`bi-intent bench-robustness` before it exists) is listed as skipped and the run goes on; a step
that fails is listed as failed and the run ends with exit status 1 after the other steps.

These are benchmarks, never tests: the figures depend on the machine and on what else runs on
it, hence the load averages beside them. `--quick` runs fewer episodes / repeats / seconds (a
check that everything runs, minutes instead of a quarter of an hour; its figures are noisier).
`--images` adds the README's pictures (the demo's screenshots and posterior plot, the replay
view; they take a few minutes more) into images/, `--install-images` copies them over the
README's files.

  bin/ws-env python scripts/figures.py [--quick] [--out DIR] [--only a,b] [--skip a,b] [--list]
"""
import argparse
import datetime
import json
import os
import platform
import shlex
import shutil
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = "src/bi_intent_ros/data/mrl1_default"


@dataclass
class Step:
    name: str
    title: str
    full: list                 # command, {out} is the output folder
    quick: list = None         # the --quick command (None: the same as full)
    needs: list = field(default_factory=list)   # files that must exist, else skipped
    probe: list = None         # a command that must succeed, else skipped
    images: bool = False       # only with --images
    installs: dict = field(default_factory=dict)  # image ({out}/{root} relative) -> README path;
                                                  # "DIR/*.png" -> "DOCS/": those already in DOCS
    offered: dict = field(default_factory=dict)   # flag -> its arguments, added when the probe's
    help: str = ""                                # --help output mentions the flag ("quick:" flags
                                                  # only with --quick)

    def command(self, quick, out):
        cmd = list(self.quick if quick and self.quick is not None else self.full)
        for flag, args in self.offered.items():
            name = flag.split(":", 1)[-1]
            if (quick or not flag.startswith("quick:")) and name in self.help:
                cmd += args
        return [fill(c, out) for c in cmd]


def fill(text, out):
    """{out} and {root} filled in; paths inside the workspace relative to it (the commands run there)."""
    out = Path(out)
    if out.is_absolute() and out.is_relative_to(ROOT):
        out = out.relative_to(ROOT)
    return str(text).replace("{out}", str(out)).replace("{root}", str(ROOT))


def steps():
    py = "python"
    return [
        Step("table1", "Intent prediction, Table I protocol (README: Results / Intent prediction)",
             ["bin/bi-intent", "evaluate", DATA, "--json", "{out}/table1.json", "--plots",
              "{out}/bi_plots", "--force"], needs=["bin/bi-intent"],
             installs={"{out}/bi_plots/*.png": "src/bi_intent_ros/docs/img/"}),
        Step("velocity", "Intent prediction from the wrist's velocity alone (evaluate --modalities velocity)",
             ["bin/bi-intent", "evaluate", DATA, "--modalities", "velocity", "--json", "{out}/velocity.json",
              "--force"], needs=["bin/bi-intent"]),
        Step("switches", "Intent prediction with an intent switch in every trajectory",
             ["bash", "-c", "bin/bi-intent generate {out}/mrl1_switches --seed 1 --switches --force && "
              "bin/bi-intent evaluate {out}/mrl1_switches --json {out}/switches.json "
              "--plots {out}/switches_plots --force"], needs=["bin/bi-intent"],
             installs={"{out}/switches_plots/posterior_banana_07.png":
                       "src/bi_intent_ros/docs/img/switches_posterior_banana_07.png"}),
        Step("robustness", "Intent prediction under perturbations (bi-intent bench-robustness)",
             ["bin/bi-intent", "bench-robustness"], needs=["bin/bi-intent"],
             probe=["bin/bi-intent", "bench-robustness", "--help"],
             offered={"--json": ["--json", "{out}/robustness.json"], "--force": ["--force"],
                      "quick:--quick": ["--quick"]}),
        Step("update", "Posterior update alone, us per update (bench_update.py)",
             [py, "src/bi_intent_ros/scripts/bench_update.py"],
             [py, "src/bi_intent_ros/scripts/bench_update.py", "--repeats", "2"],
             needs=["src/bi_intent_ros/scripts/bench_update.py"]),
        Step("cold_path", "intent_node's steps back to back and with a 33 ms gap (bench_cold_path.py)",
             [py, "src/bi_intent_ros/scripts/bench_cold_path.py"],
             [py, "src/bi_intent_ros/scripts/bench_cold_path.py", "--repeats", "1"],
             needs=["src/bi_intent_ros/scripts/bench_cold_path.py"]),
        Step("node_latency", "The intent node on a ROS graph (bench_node_latency.py)",
             [py, "src/bi_intent_ros/scripts/bench_node_latency.py", "--json", "{out}/intent_node_latency.json", "--force"],
             [py, "src/bi_intent_ros/scripts/bench_node_latency.py", "--duration", "10",
              "--rates", "100,1000", "--step", "2", "--json", "{out}/intent_node_latency.json", "--force"],
             needs=["src/bi_intent_ros/scripts/bench_node_latency.py"]),
        Step("virtual_obstacle", "Virtual obstacle: spheres and volume ratio (virtual-obstacle)",
             ["bin/virtual-obstacle", "--wrist", "0.9", "-0.1", "0.3", "--target", "0.5", "0", "0.03",
              "--volume-samples", "2000000", "--seed", "0"],
             ["bin/virtual-obstacle", "--wrist", "0.9", "-0.1", "0.3", "--target", "0.5", "0", "0.03",
              "--volume-samples", "200000", "--seed", "0"], needs=["bin/virtual-obstacle"]),
        Step("chomp", "Planner: CHOMP with FCL against OMPL (chomp-bench)",
             ["bin/chomp-bench", "src/chomp_lite/config/scenarios.yaml", "--json", "{out}/chomp_bench.json",
              "--repeats", "5", "--force"],
             ["bin/chomp-bench", "src/chomp_lite/config/scenarios.yaml", "--json", "{out}/chomp_bench.json",
              "--repeats", "1", "--force"], needs=["bin/chomp-bench", "src/chomp_lite/config/scenarios.yaml"]),
        Step("chomp_random", "Planner on 50 random tabletop scenes, OMPL on every 10th (chomp-bench --random)",
             ["bin/chomp-bench", "--random", "50", "--seed", "1", "--peer-every", "10",
              "--json", "{out}/chomp_random_tabletop.json", "--force"],
             ["bin/chomp-bench", "--random", "4", "--seed", "1", "--no-peer",
              "--json", "{out}/chomp_random_tabletop.json", "--force"], needs=["bin/chomp-bench"]),
        Step("chomp_random_table", "The same on the table alone (chomp-bench --random --no-tabletop)",
             ["bin/chomp-bench", "--random", "50", "--seed", "2", "--no-tabletop", "--peer-every", "10",
              "--json", "{out}/chomp_random_table.json", "--force"],
             ["bin/chomp-bench", "--random", "4", "--seed", "2", "--no-tabletop", "--no-peer",
              "--json", "{out}/chomp_random_table.json", "--force"], needs=["bin/chomp-bench"]),
        Step("hrc", "Whole system, randomised episodes, three robot policies (hrc-bench)",
             ["bin/hrc-bench", "--episodes", "30", "--seed", "0", "--policies", "bi,reactive,oblivious",
              "--json", "{out}/hrc_bench.json", "--force"],
             ["bin/hrc-bench", "--episodes", "3", "--seed", "0", "--policies", "bi,reactive,oblivious",
              "--json", "{out}/hrc_bench.json", "--force"], needs=["bin/hrc-bench"]),
        Step("hrc_ssm", "The same with the speed and separation monitor (hrc-bench --ssm on)",
             ["bin/hrc-bench", "--episodes", "30", "--seed", "0", "--policies", "bi,reactive,oblivious",
              "--ssm", "on", "--json", "{out}/hrc_bench_ssm.json", "--force"],
             ["bin/hrc-bench", "--episodes", "3", "--seed", "0", "--policies", "bi,reactive,oblivious",
              "--ssm", "on", "--json", "{out}/hrc_bench_ssm.json", "--force"], needs=["bin/hrc-bench"]),
        Step("reaction", "Reaction time, keypoints to new trajectory in the simulator (reaction_samples)",
             [py, "src/hrc_demo/scripts/reaction_samples", "--repeats", "20", "--out-dir",
              "{out}/reaction", "--json", "{out}/reaction_samples.json", "--force"],
             [py, "src/hrc_demo/scripts/reaction_samples", "--repeats", "2", "--out-dir",
              "{out}/reaction", "--json", "{out}/reaction_samples.json", "--force"],
             needs=["src/hrc_demo/scripts/reaction_samples"]),
        Step("demo_images", "The demo's pictures (make demo: rviz, pybullet, posterior)",
             ["bash", "scripts/run-demo.sh"], needs=["scripts/run-demo.sh"], images=True,
             installs={"{root}/out/demo/2_milk_obstacle_rviz.png": "src/hrc_demo/doc/demo_rviz.png",
                       "{root}/out/demo/2_milk_obstacle_pybullet.png": "src/hrc_demo/doc/demo_pybullet.png",
                       "{root}/out/demo/posterior.png": "src/hrc_demo/doc/demo_posterior.png"}),
        Step("replay_image", "The replay view of the virtual obstacle (replay_snapshot.py)",
             [py, "scripts/replay_snapshot.py", "{out}/rviz_replay.png", "--force"], needs=["scripts/replay_snapshot.py"],
             images=True, installs={"{out}/rviz_replay.png": "src/ur5_virtual_obstacle/doc/rviz_replay.png"}),
    ]


def install_pairs(installs, out):
    """(made file, README path) to copy: a plain entry when the file was made; a "*" entry for
    each match whose name the README's folder already has (the pictures it shows)."""
    pairs = []
    for src, dst in installs.items():
        src = Path(fill(src, out))
        if "*" in src.name:
            pairs += [(f, str(Path(dst) / f.name)) for f in sorted(src.parent.glob(src.name))
                      if (ROOT / dst / f.name).exists()]
        elif src.exists():
            pairs.append((src, dst))
    return pairs


def loadavg():
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


def machine():
    cpu = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = ""
    try:
        kb = int(Path("/proc/meminfo").read_text().split("MemTotal:")[1].split()[0])
        mem = f"{kb / 1024 / 1024:.1f} GiB"
    except (OSError, IndexError, ValueError):
        pass
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return {"host": socket.gethostname(), "cpu": cpu or platform.processor() or "unknown",
            "cores": os.cpu_count(), "memory": mem, "kernel": platform.release(),
            "python": platform.python_version(),
            "commit": commit + (" (with uncommitted changes)" if dirty else "")}


def skip_reason(step):
    for f in step.needs:
        if not (ROOT / f).exists():
            return f"{f} not found"
    if step.probe:
        try:
            r = subprocess.run(step.probe, cwd=ROOT, capture_output=True, timeout=120)
        except (OSError, subprocess.TimeoutExpired) as e:
            return f"`{' '.join(step.probe)}` did not run ({e})"
        if r.returncode != 0:
            return f"`{' '.join(step.probe)}` exited with {r.returncode} (not available yet)"
        step.help = r.stdout.decode(errors="replace")
    return None


def select(all_steps, only, skip, images):
    names = [s.name for s in all_steps]
    for label, chosen in (("--only", only), ("--skip", skip)):
        bad = [n for n in chosen if n not in names]
        if bad:
            raise SystemExit(f"figures: {label}: unknown step(s) {', '.join(bad)}; steps: {', '.join(names)}")
    out = [s for s in all_steps if (not only or s.name in only) and s.name not in skip]
    return [s for s in out if images or not s.images or s.name in only]


def run_step(step, cmd, out, timeout):
    log, err = out / f"{step.name}.log", out / f"{step.name}.err"
    rec = {"name": step.name, "title": step.title, "command": shlex.join(cmd), "load_before": loadavg()}
    t0 = time.monotonic()
    with open(log, "w") as fo, open(err, "w") as fe:
        try:
            # unbuffered: a step's log shows its progress while it runs (and up to where it stopped)
            r = subprocess.run(cmd, cwd=ROOT, stdout=fo, stderr=fe, timeout=timeout or None,
                               env=dict(os.environ, PYTHONUNBUFFERED="1"))
            rec["status"] = "ok" if r.returncode == 0 else "failed"
            rec["exit"] = r.returncode
        except subprocess.TimeoutExpired:
            rec["status"], rec["exit"] = "failed", None
            fe.write(f"\nfigures: stopped after {timeout:g} s\n")
        except OSError as e:
            rec["status"], rec["exit"] = "failed", None
            fe.write(f"\nfigures: cannot run: {e}\n")
    rec["wall_s"] = round(time.monotonic() - t0, 1)
    rec["load_after"] = loadavg()
    rec["log"], rec["err"] = log.name, err.name
    return rec


def printed(path, tail=25):
    """(markdown table lines, other lines: the last `tail`) of a step's output."""
    try:
        lines = [ln.rstrip() for ln in Path(path).read_text(errors="replace").splitlines()]
    except OSError:
        return [], []
    table = [ln for ln in lines if ln.startswith("|") and ln.endswith("|")]
    other = [ln for ln in lines if ln and ln not in table]
    return table, other[-tail:]


def summary_md(meta, records, out):
    m = meta["machine"]
    lines = ["# Figures of the README, as measured", "",
             f"Measured {meta['started']} - {meta['finished']} UTC on `{m['host']}`: {m['cpu']}, "
             f"{m['cores']} cores, {m['memory']}, Linux {m['kernel']}, Python {m['python']}; "
             f"workspace commit {m['commit']}; {'--quick' if meta['quick'] else 'full'} run "
             f"(`{meta['command']}`).", "",
             f"Load average (1, 5, 15 min) before the run {meta['load_before']}, after it "
             f"{meta['load_after']}. Other work on the machine shows in these: the timings are "
             "only comparable with figures measured at a similar load.", "",
             "| step | status | wall s | load before | load after |", "| --- | --- | --- | --- | --- |"]
    for r in records:
        lines.append(f"| {r['name']} | {r['status']}{' (' + r['reason'] + ')' if r.get('reason') else ''} "
                     f"| {r.get('wall_s', '')} | {r.get('load_before') or ''} | {r.get('load_after') or ''} |")
    for r in records:
        lines += ["", f"## {r['name']}: {r['title']}", ""]
        if r["status"] == "skipped":
            lines += [f"Skipped: {r['reason']}.", ""]
            continue
        lines += ["```", r["command"], "```", "",
                  f"{r['status']} (exit {r['exit']}) in {r['wall_s']} s; load average before "
                  f"{r['load_before']}, after {r['load_after']}; output {r['log']}, messages {r['err']}.", ""]
        table, other = printed(out / r["log"])
        if table:
            lines += table + [""]
        if other:
            lines += ["```"] + other + ["```"]
        if r["status"] != "ok":
            _, err_tail = printed(out / r["err"], tail=15)
            lines += ["", "Its last messages:", "", "```"] + err_tail + ["```"]
        if r.get("installed"):
            lines += ["", "Copied over the README's images: " + ", ".join(f"`{p}`" for p in r["installed"])]
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description="Rerun the benchmarks behind the README's figures "
                                             "into one folder with the machine's description.")
    ap.add_argument("--quick", action="store_true", help="fewer episodes / repeats / seconds")
    ap.add_argument("--out", default=str(ROOT / "out" / "figures"), help="output folder (default out/figures)")
    ap.add_argument("--only", default="", help="comma-separated steps to run (see --list)")
    ap.add_argument("--skip", default="", help="comma-separated steps to leave out")
    ap.add_argument("--images", action="store_true", help="also retake the README's pictures")
    ap.add_argument("--install-images", action="store_true",
                    help="copy the pictures made over the README's files (implies --images)")
    ap.add_argument("--timeout", type=float, default=0.0, help="stop a step after this many s (0: never)")
    ap.add_argument("--list", action="store_true", help="print the steps and their commands, run nothing")
    a = ap.parse_args(argv)
    a.images = a.images or a.install_images
    split = lambda s: [x for x in s.split(",") if x]  # noqa: E731
    chosen = select(steps(), split(a.only), split(a.skip), a.images)
    out = Path(a.out).resolve()
    if a.list:
        for s in chosen:
            reason = skip_reason(s)
            print(f"{s.name:17s} " + (f"(skipped: {reason})" if reason else shlex.join(s.command(a.quick, out))))
        return 0
    out.mkdir(parents=True, exist_ok=True)
    now = lambda: datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")  # noqa: E731
    meta = {"command": " ".join(["scripts/figures.py"] + (argv if argv is not None else sys.argv[1:])),
            "quick": a.quick, "started": now(), "load_before": loadavg(), "machine": machine()}
    print(f"[figures] {meta['machine']['cpu']}, {meta['machine']['cores']} cores, load {meta['load_before']}; "
          f"into {out}", flush=True)
    records = []
    for s in chosen:
        reason = skip_reason(s)
        if reason:
            records.append({"name": s.name, "title": s.title, "status": "skipped", "reason": reason})
            print(f"[figures] {s.name}: skipped ({reason})", flush=True)
            continue
        cmd = s.command(a.quick, out)
        print(f"[figures] {s.name}: {shlex.join(cmd)}", flush=True)
        rec = run_step(s, cmd, out, a.timeout)
        if a.install_images and rec["status"] == "ok":
            rec["installed"] = []
            for src, dst in install_pairs(s.installs, out):
                shutil.copyfile(src, ROOT / dst)
                rec["installed"].append(dst)
        records.append(rec)
        print(f"[figures] {s.name}: {rec['status']} in {rec['wall_s']} s, load {rec['load_after']}", flush=True)
    meta["finished"], meta["load_after"] = now(), loadavg()
    (out / "figures.json").write_text(json.dumps({**meta, "steps": records}, indent=2) + "\n")
    (out / "summary.md").write_text(summary_md(meta, records, out))
    failed = [r["name"] for r in records if r["status"] == "failed"]
    print(f"[figures] summary: {out / 'summary.md'}; "
          f"{sum(r['status'] == 'ok' for r in records)} ok, {len(failed)} failed"
          f"{' (' + ', '.join(failed) + ')' if failed else ''}, "
          f"{sum(r['status'] == 'skipped' for r in records)} skipped", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
