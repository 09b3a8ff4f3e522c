"""The demo across two hosts (scripts/run-demo-two-hosts.sh): two network namespaces joined by a
veth pair, the robot host's master and nodes in one, the camera host's in the other.

- one short case (the person reaches for the banana), the link dropped for 2 s mid-case (0.3 s after
  the case's first grasp, the arm lifting the cereal): the posteriors crossed the link (the robot host's probe received them), the case completed with
  no robot-person contact, the executive said the link was lost and back and the arm held
  still meanwhile;
- the camera host's clock 2 s ahead (--clock-offset 2): named in the log on both hosts, the
  case completes;
- the script stopped (SIGTERM) mid-episode: its trap removes both namespaces and ends every
  process it started.

Needs root (ip netns): where namespaces cannot be created the tests fail with the script's
reason, unless BI_SKIP_TWO_HOSTS=1 is set (then they are skipped, saying so)."""
import json
import os
import pathlib
import signal
import subprocess
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCRIPT = [str(ROOT / "bin/ws-env"), "bash", str(ROOT / "scripts/run-demo-two-hosts.sh")]
SKIP = os.environ.get("BI_SKIP_TWO_HOSTS", "") == "1"
pytestmark = pytest.mark.skipif(SKIP, reason="BI_SKIP_TWO_HOSTS=1: the two-host tests were "
                                "switched off")


def namespaces():
    """The network namespaces of this machine by name (`ip netns list`)."""
    try:
        out = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    except FileNotFoundError:
        pytest.fail("no `ip` command (iproute2): the two-host test cannot create network "
                    "namespaces (set BI_SKIP_TWO_HOSTS=1 to skip it on this machine)")
    return {line.split()[0] for line in out.splitlines() if line.strip()}


def processes_naming(text):
    """PIDs of the processes whose command line contains `text`."""
    pids = []
    for proc in pathlib.Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                if text in (proc / "cmdline").read_bytes().decode(errors="replace"):
                    pids.append(int(proc.name))
            except OSError:
                pass                            # ended meanwhile
    return pids


def test_demo_across_two_network_namespaces(tmp_path):
    out = tmp_path / "two_hosts"
    before = namespaces()
    proc = subprocess.run(SCRIPT + ["--scenario", "banana", "--case-timeout", "45",
                                    "--out", str(out), "--drop-link", "0.3:2",
                                    "--drop-after", "grasped:1"],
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
    assert not {n for n in namespaces() - before if n.startswith("bi2h_")}
    assert processes_naming(str(out)) == []


def test_an_interrupted_run_leaves_nothing_behind(tmp_path):
    out = tmp_path / "interrupted"
    proc = subprocess.Popen(SCRIPT + ["--scenario", "banana", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    mine = {f"bi2h_robot_{proc.pid}", f"bi2h_camera_{proc.pid}"}   # ws-env execs the script
    try:
        deadline = time.monotonic() + 120
        while not (out / "episode.log").exists() and proc.poll() is None:
            assert time.monotonic() < deadline, "the episode never started"
            time.sleep(0.2)
        assert proc.poll() is None, proc.stdout.read()
        assert mine <= namespaces(), f"{mine} not in {namespaces()}"
        proc.send_signal(signal.SIGTERM)        # the script only, not its process group
        text, _ = proc.communicate(timeout=40)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    print(text[-2000:])
    assert proc.returncode == 143, text[-800:]
    assert "terminated" in text and "removed namespace bi2h_camera_" in text, text[-800:]
    assert not mine & namespaces()
    deadline = time.monotonic() + 5             # SIGKILLed ones: gone once reaped
    while processes_naming(str(out)) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert processes_naming(str(out)) == [], "processes of the run still alive"


def test_a_camera_clock_2_s_ahead_is_named_on_both_hosts_and_the_case_completes(tmp_path):
    """The camera host's stamps (keypoints, heartbeat) shifted by +2 s: intent_node (camera
    host), obstacle_node and the executive (robot host) each log the offset, and the case still
    completes with no contact, the posteriors crossing the link."""
    out = tmp_path / "clock"
    proc = subprocess.run(SCRIPT + ["--scenario", "banana", "--case-timeout", "45",
                                    "--out", str(out), "--clock-offset", "2"],
                          capture_output=True, text=True, timeout=240)
    print(proc.stdout[-2000:], proc.stderr[-2000:])
    assert proc.returncode == 0, f"two-host demo failed: {proc.stderr[-800:] or proc.stdout[-800:]}"
    robot_log = (out / "robot_host.log").read_text()
    camera_log = (out / "camera_host.log").read_text()
    for log, who, source in ((camera_log, "intent_node", "person/keypoints"),
                             (robot_log, "obstacle_node", "/person/keypoints"),
                             (robot_log, "executive", "/camera_host/heartbeat")):
        said = [line for line in log.splitlines()
                if f"{who}: clock offset: {source} stamps are" in line and "s ahead of" in line]
        assert said, f"{who} did not name the clock offset of {source}"
    report = json.loads((out / "report.json").read_text())
    assert report["link_latency_ms"]["robot"]["n"] > 30
    assert report["robot_person_collisions"] == 0
    assert report["task_completed"] is True, report.get("notes")
