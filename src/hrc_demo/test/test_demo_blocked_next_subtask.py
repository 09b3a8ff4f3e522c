"""Task adaptation whose next subtask is blocked by the person (demo case 2: the person takes the
milk, the banana's pre-grasp 30 cm away is inside their obstacle): the executive reacts within
one plan by going to the waiting pose along a verified path, then takes the blocked subtask up
when the person has left. Real simulator and planner."""
import numpy as np

import bi_tabletop as tt
from hrc_demo.executive import APPROACH, DESCEND, Executive
from demo_testlib import Recorder, world  # noqa: F401 (pytest fixture)


def run(exe, sim, t, subtask, steps, until=None):
    for _ in range(steps):
        exe.tick(t, subtask)
        sim.step(8)
        t = sim.time
        if until is not None and until():
            break
    return t


def test_blocked_next_subtask_waits_at_home_at_once_then_resumes(world):
    sim, planner, poses = world
    sim.reset(poses.home)
    robot = Recorder(sim)
    exe = Executive(planner, robot, poses, retry_period=0.2)
    # on the way to the milk
    t = run(exe, sim, 0.0, "milk", 15)
    assert exe.phase == APPROACH and exe.subtask == "milk" and not robot.motion_done()
    # the person's obstacle covers the banana's pre-grasp; task_node moves on to the banana
    pre = np.array(tt.pregrasp_pose("banana")[:3, 3])
    spheres = [(pre, 0.15)]
    exe.set_obstacles(spheres)
    n_before = len(robot.followed)
    exe.tick(t, "banana")                      # abandons the milk
    exe.tick(t, "banana")                      # starts the banana: its plan fails
    kinds = [e.kind for e in exe.events]
    assert "abandoned" in kinds
    fail = [e for e in exe.events if e.kind == "plan_failed"][-1]
    assert fail.subtask == "banana" and "goal in collision" in fail.detail["reason"]
    # the reaction is the very next motion: a verified path to home, not a hold
    react = exe.events[-1]
    assert react.kind == "replan" and react.detail["trigger"] == "abandon"
    assert "waiting" in react.detail["note"]
    assert len(robot.followed) == n_before + 1 and robot.held == 0
    wait = robot.followed[-1]
    # home, the tool's roll left as it was (Executive._retreat_home)
    assert np.allclose(wait.positions[-1][:5], poses.home[:5], atol=1e-6)
    assert np.isclose(wait.positions[-1][5], wait.positions[0][5], atol=1e-6)
    assert planner.valid(wait, 0.0, spheres)
    # while the person stays, retries fail and the robot keeps waiting (no more reactions)
    t = run(exe, sim, sim.time, "banana", 60)
    assert sum(e.kind == "plan_failed" for e in exe.events) >= 3
    assert [e.detail["trigger"] for e in exe.events if e.kind == "replan"] == ["abandon"]
    assert np.abs(sim.joint_positions()[:5] - poses.home[:5]).max() < 0.05
    # the person leaves: a retry plans to the banana and the subtask goes on
    exe.set_obstacles([])
    run(exe, sim, t, "banana", 300, until=lambda: exe.phase == DESCEND)
    retry = [e for e in exe.events if e.kind == "replan" and e.detail["trigger"] == "retry"]
    assert retry and retry[0].subtask == "banana"
    assert exe.phase == DESCEND and exe.subtask == "banana"


def test_first_subtask_blocked_still_holds(world):
    """Without a task adaptation (the very first plan fails) the robot holds, as before."""
    sim, planner, poses = world
    sim.reset(poses.home)
    robot = Recorder(sim)
    exe = Executive(planner, robot, poses, retry_period=0.2)
    exe.set_obstacles([(np.array(tt.pregrasp_pose("milk")[:3, 3]), 0.15)])
    run(exe, sim, 0.0, "milk", 10)
    assert robot.followed == [] and robot.held == 1
    assert not any(e.kind == "replan" for e in exe.events)
