"""The executive on the real simulator and planner: hold and retry on planner failure, the
person leaving mid-episode, an episode per policy."""
import numpy as np

from hrc_demo.episode import PersonPlan, SimRobot, run_episode
from hrc_demo.executive import APPROACH, DESCEND, Executive
from demo_testlib import Recorder, data, world  # noqa: F401 (pytest fixtures)


def test_planner_failure_holds_position_and_retries(world):
    sim, planner, poses = world
    sim.reset(poses.home)
    robot = Recorder(sim)
    exe = Executive(planner, robot, poses, retry_period=0.2)
    # a person's sphere around the milk's pre-grasp: no verified plan can end there
    import bi_tabletop as tt
    pre = np.array(tt.pregrasp_pose("milk")[:3, 3])
    exe.set_obstacles([(pre, 0.15)])
    q0 = sim.joint_positions()
    t = 0.0
    for _ in range(40):                        # 1.3 s of failing retries
        exe.tick(t, "milk")
        sim.step(8)
        t = sim.time
    fails = [e for e in exe.events if e.kind == "plan_failed"]
    assert len(fails) >= 4                     # retried every retry_period
    assert "goal in collision" in fails[0].detail["reason"]
    assert robot.followed == []                # nothing unchecked was ever sent
    assert np.abs(sim.joint_positions() - q0).max() < 1e-3    # held its position
    exe.set_obstacles([])                      # the person goes away
    for _ in range(200):
        exe.tick(t, "milk")
        sim.step(8)
        t = sim.time
        if exe.phase == DESCEND:
            break
    assert len(robot.followed) >= 1 and exe.phase in (APPROACH, DESCEND)
    assert any(e.kind == "replan" and e.detail["trigger"] == "retry" for e in exe.events)


def test_person_leaving_mid_reach(world, data):
    sim, planner, poses = world
    ds, model = data
    # the person starts for the banana and walks away halfway: the robot does all three
    r = run_episode("bi", PersonPlan("banana_07", "banana", 1.0, leave_after=0.6), ds, model,
                    sim, planner, poses, max_time=40.0)
    assert r.collisions == 0
    assert r.moved_by_person == []
    assert sorted(r.moved_by_robot) == ["banana", "cereal", "milk"]
    assert r.task_completed


def test_bi_episode_gives_the_banana_to_the_person(world, data):
    sim, planner, poses = world
    ds, model = data
    r = run_episode("bi", PersonPlan("banana_07", "banana", 6.0), ds, model, sim, planner, poses,
                    max_time=40.0)
    assert r.collisions == 0 and r.min_clearance > 0.05
    assert r.moved_by_person == ["banana"] and sorted(r.moved_by_robot) == ["cereal", "milk"]
    assert r.redundant_actions == 0 and r.task_completed


def test_orphaned_claims_come_back_only_after_the_person_is_gone():
    from hrc_demo.executive import orphaned_subtasks
    assert orphaned_subtasks(["banana", "milk"], ["milk"], person_absent_for=1.0) == []
    assert orphaned_subtasks(["banana", "milk"], ["milk"], person_absent_for=5.0) == ["banana"]


def test_work_order_is_the_sequence_s_unless_a_claim_was_orphaned():
    from hrc_demo.executive import CONTESTED_TIMEOUT, ORPHAN_TIMEOUT, work_order
    # the person in view: the sequence's subtask, its contested ones
    assert work_order("cereal", False, ["banana"], ["cereal"], [], 0.2) == ("cereal", False, ["cereal"])
    # finished, the person gone long enough: the untouched claim comes back to the robot
    assert work_order("", True, ["banana", "milk"], [], ["milk"], ORPHAN_TIMEOUT + 1) == ("banana", False, [])
    # finished, the person only just out of view: nothing yet, and nothing contested after a while
    assert work_order("", True, ["banana"], ["banana"], [], ORPHAN_TIMEOUT - 1) == ("", True, [])
    assert work_order("milk", False, [], ["milk"], [], CONTESTED_TIMEOUT - 0.5)[2] == ["milk"]


def test_a_restarted_executive_carries_on_with_the_held_object(world):
    sim, planner, poses = world
    sim.reset(poses.home)
    # the robot holds the cereal at its pre-grasp, as a killed executive left it
    from bi_robot.trajectory import JointPath
    for q in poses.grasp["cereal"]:
        sim.follow(JointPath.from_arrays([1.5], [q]))
        sim.step(400)
    assert sim.grasp("cereal") == "cereal"
    sim.follow(JointPath.from_arrays([1.0], [poses.grasp["cereal"][0]]))
    sim.step(300)
    done = []
    exe = Executive(planner, SimRobot(sim), poses, report=lambda e, s: done.append((e, s)))
    t = sim.time
    for _ in range(400):
        exe.tick(t, "cereal")
        sim.step(8)
        t = sim.time
        if ("done", "cereal") in done:
            break
    kinds = [e.kind for e in exe.events]
    assert kinds[0] == "resumed" and "grasped" not in kinds
    assert ("done", "cereal") in done
    sim.step(240)
    assert "cereal" in sim.in_bowl()
