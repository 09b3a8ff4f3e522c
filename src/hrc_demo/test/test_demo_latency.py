"""hrc-bench's latency model (hrc_demo.episode): commands reach the arm late, the arm and the
person move on meanwhile; on a fake simulator, then one episode on the real one."""
import math

import numpy as np
import pytest

from hrc_demo import bench
from hrc_demo.episode import DelayedRobot, PersonPlan, advance, parse_latency, run_episode
from demo_testlib import data, world  # noqa: F401 (pytest fixtures)


class FakeSim:
    dt = 0.01

    def __init__(self):
        self.time, self.log = 0.0, []

    def step(self, n=1):
        self.time = round(self.time + n * self.dt, 9)

    def follow(self, path):
        self.log.append((self.time, "follow", path))

    def hold(self):
        self.log.append((self.time, "hold"))

    def trajectory_done(self):
        return True

    def joint_velocities(self):
        return np.zeros(6)

    def trajectory_elapsed(self):
        return 1.5


def test_commands_reach_the_arm_at_their_due_time_in_order():
    sim = FakeSim()
    robot = DelayedRobot(sim)
    assert robot.motion_done() and robot.elapsed() == 1.5
    robot.follow("p1")
    robot.hold()
    assert not robot.motion_done() and robot.elapsed() == 0.0   # the new path is on its way
    robot.send(0.125)
    assert sim.log == []
    advance(sim, robot, 5)                       # to 0.05 s: not due yet
    assert sim.log == [] and sim.time == pytest.approx(0.05)
    advance(sim, robot, 10)                      # handed over at the first step at/after 0.125
    assert [e[1] for e in sim.log] == ["follow", "hold"]
    assert sim.log[0][0] == pytest.approx(0.13)
    assert sim.time == pytest.approx(0.15)       # the frame's steps are all taken
    assert robot.motion_done() and robot.next_due() == math.inf


def test_a_command_already_due_is_handed_over_before_the_next_step():
    sim = FakeSim()
    robot = DelayedRobot(sim)
    robot.follow("p")
    robot.send(-1.0)
    advance(sim, robot, 3)
    assert sim.log[0][:2] == (0.0, "follow")


def test_latency_option_is_none_measured_or_milliseconds():
    assert parse_latency("none") is None and parse_latency(None) is None
    assert parse_latency("measured") == "measured"
    assert parse_latency("40") == pytest.approx(0.040)
    for bad in ("fast", "-5", "nan"):
        with pytest.raises(ValueError, match="--latency"):
            parse_latency(bad)


def test_hrc_bench_refuses_an_unknown_latency_before_any_work(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        bench.main(["--episodes", "1", "--latency", "soon", "--json", str(tmp_path / "x.json")])
    assert e.value.code == 2 and "--latency" in capsys.readouterr().err
    assert not (tmp_path / "x.json").exists()


def test_run_episode_refuses_a_negative_latency(world):
    sim, planner, poses = world
    with pytest.raises(ValueError, match="latency"):
        run_episode("oblivious", PersonPlan("milk_06", "milk", 100.0), None, None, sim, planner,
                    poses, latency=-0.1)


def test_a_stated_latency_delays_the_first_motion_and_the_task(world, data):
    sim, planner, poses = world
    ds, model = data
    person = PersonPlan("milk_06", "milk", 100.0)        # never starts: the robot alone
    planner.planner.reseed([0, 0])
    now = run_episode("oblivious", person, ds, model, sim, planner, poses, max_time=40.0)
    moved = []
    original = sim.follow

    def follow(path):
        moved.append(sim.time)
        original(path)
    sim.follow = follow
    try:
        planner.planner.reseed([0, 0])
        late = run_episode("oblivious", person, ds, model, sim, planner, poses, max_time=40.0,
                           latency=0.3)
    finally:
        del sim.follow
    assert moved[0] >= 0.3 - 1e-9                       # the first path reached the arm late
    assert late.latencies and min(late.latencies) == pytest.approx(0.3)
    assert late.task_completed and now.task_completed
    # every leg's command comes 0.3 s after the arrival that caused it: 8 legs and home
    assert late.task_time > now.task_time + 1.0
