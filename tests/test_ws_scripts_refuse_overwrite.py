"""The workspace's scripts that write a results file refuse to overwrite one without --force,
in one line naming it, before they start anything (the commands under bin/ have their own
tests in their packages)."""
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCRIPTS = [
    (["src/bi_intent_ros/scripts/bench_node_latency.py", "--json", "{f}"], "results file {f}"),
    (["src/bi_intent_ros/scripts/soak.py", "--json", "{f}"], "results file {f}"),
    (["src/hrc_demo/scripts/reaction_samples", "--json", "{f}"], "results file {f}"),
    (["-m", "chomp_lite.make_scenarios", "{f}"], "scenarios file {f}"),
    (["scripts/replay_snapshot.py", "{f}"], "{f}"),
]


@pytest.mark.parametrize("argv,named", SCRIPTS, ids=[a[0].split("/")[-1] if a[0] != "-m" else a[1] for a, _ in SCRIPTS])
def test_an_existing_output_is_refused_in_one_line(tmp_path, argv, named):
    f = tmp_path / "existing.out"
    f.write_text("saved before\n")
    cmd = [sys.executable] + [str(ROOT / a) if a.endswith((".py", "reaction_samples")) else a
                              for a in argv]
    cmd = [c.replace("{f}", str(f)) for c in cmd]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert named.format(f=f) in lines[0] and "--force" in lines[0]
    assert f.read_text() == "saved before\n"
