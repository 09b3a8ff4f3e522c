"""scripts/figures.py (`make figures`): its argument handling and summary, on the one step that
takes a second (the benchmarks themselves are not tests)."""
import importlib.util
import json
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("figures", ROOT / "scripts" / "figures.py")
figures = importlib.util.module_from_spec(spec)
sys.modules["figures"] = figures
spec.loader.exec_module(figures)


def test_every_readme_command_is_a_step(capsys):
    assert figures.main(["--list"]) == 0
    listed = capsys.readouterr().out
    readme = (ROOT / "README.md").read_text()
    for program in ("bi-intent evaluate", "chomp-bench", "hrc-bench", "bench_node_latency.py",
                    "reaction_samples", "virtual-obstacle", "bench_update.py"):
        assert program in readme and program in listed, program
    assert "demo_images" not in listed           # pictures only with --images


def test_quick_commands_are_shorter_and_paths_relative(capsys):
    figures.main(["--list", "--quick", "--only", "hrc,chomp"])
    out = capsys.readouterr().out.splitlines()
    assert [ln.split()[0] for ln in out] == ["chomp", "hrc"]
    assert "--repeats 1" in out[0] and "--episodes 3" in out[1]
    assert "out/figures/hrc_bench.json" in out[1] and str(ROOT) not in out[1]


def test_unknown_step_is_named():
    with pytest.raises(SystemExit, match="unknown step.*nope.*table1"):
        figures.main(["--only", "nope"])


def test_missing_program_is_skipped_not_failed():
    s = figures.Step("x", "x", ["true"], needs=["bin/no-such-tool"])
    assert "bin/no-such-tool not found" in figures.skip_reason(s)
    s = figures.Step("y", "y", ["true"], probe=["false"])
    assert "exited with 1" in figures.skip_reason(s)
    s = figures.Step("z", "z", ["tool"], probe=["echo", "usage: --json --quick"],
                     offered={"--json": ["--json", "{out}/z.json"], "quick:--quick": ["--quick"]})
    assert figures.skip_reason(s) is None
    assert s.command(False, "/o") == ["tool", "--json", "/o/z.json"]
    assert s.command(True, "/o") == ["tool", "--json", "/o/z.json", "--quick"]


def test_one_quick_step_writes_the_summary(tmp_path):
    assert figures.main(["--quick", "--only", "virtual_obstacle", "--out", str(tmp_path)]) == 0
    meta = json.loads((tmp_path / "figures.json").read_text())
    assert meta["machine"]["cores"] >= 1 and len(meta["load_before"]) == 3
    step = {r["name"]: r for r in meta["steps"]}["virtual_obstacle"]
    assert step["status"] == "ok" and "--volume-samples 200000" in step["command"]
    md = (tmp_path / "summary.md").read_text()
    assert "cores" in md and "Load average" in md and step["command"] in md
    assert (tmp_path / "virtual_obstacle.log").stat().st_size > 0


def test_install_pairs_only_replace_pictures_the_readme_has(tmp_path):
    made = tmp_path / "plots"
    made.mkdir()
    for n in ("confusion_bayesian_intention.png", "confusion_no_such_method.png"):
        (made / n).write_bytes(b"png")
    pairs = figures.install_pairs({f"{made}/*.png": "src/bi_intent_ros/docs/img/",
                                   f"{tmp_path}/missing.png": "x.png"}, tmp_path)
    assert [(p.name, d) for p, d in pairs] == [
        ("confusion_bayesian_intention.png", "src/bi_intent_ros/docs/img/confusion_bayesian_intention.png")]
