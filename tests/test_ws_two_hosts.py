"""The demo across two hosts (scripts/run-demo-two-hosts.sh): two network namespaces joined by a
veth pair, the robot host's master and nodes in one, the camera host's in the other, one short
case (the person reaches for the banana), the link dropped for 2 s mid-case.

Asserts: the posterior crossed the link (the robot host's probe received them), the case
completed with no robot-person contact, the executive said the link was lost and back and the
arm held still meanwhile. Needs root (ip netns): where namespaces cannot be created the test
fails with the script's reason, unless BI_SKIP_TWO_HOSTS=1 is set (then it is skipped, saying
so)."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
SKIP = os.environ.get("BI_SKIP_TWO_HOSTS", "") == "1"


@pytest.mark.skipif(SKIP, reason="BI_SKIP_TWO_HOSTS=1: the two-host test was switched off")
def test_demo_across_two_network_namespaces(tmp_path):
    out = tmp_path / "two_hosts"
    before = set(subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout.split())
    proc = subprocess.run(
        [str(ROOT / "bin/ws-env"), "bash", str(ROOT / "scripts/run-demo-two-hosts.sh"),
         "--scenario", "banana", "--case-timeout", "45", "--out", str(out),
         "--drop-link", "4:2"],
        capture_output=True, text=True, timeout=240)
    print(proc.stdout[-3000:], proc.stderr[-3000:])
    assert proc.returncode == 0, f"two-host demo failed: {proc.stderr[-800:] or proc.stdout[-800:]}"
    assert "removed namespace bi2h_robot_" in proc.stdout     # cleaned up
    report = json.loads((out / "report.json").read_text())
    robot = report["link_latency_ms"]["robot"]
    assert robot["n"] > 30, f"posteriors that crossed the link: {robot}"
    assert report["robot_person_collisions"] == 0
    assert report["task_completed"] is True, report.get("notes")
    hold = report["link_hold"]
    assert hold["link_lost"] >= 1 and hold["link_back"] >= 1, hold
    assert hold["max_joint_speed_while_lost"] < 0.05, hold
    # nothing left behind
    after = set(subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout.split())
    assert not {n for n in after - before if n.startswith("bi2h_")}, after - before
