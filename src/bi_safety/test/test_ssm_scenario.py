"""In-process (no ROS): the monitor stops the simulated arm before it reaches the person who
walks into its path, with S - S_p >= 0 while it moves; without the monitor the arm touches them."""
import numpy as np
import pytest

from bi_robot.trajectory import JointPath
from bi_safety.monitor import SsmMonitor
from bi_safety.record import SsmRecord
from hrc_sim.layout import demo_layout
from hrc_sim.simulator import Simulator

import ssm_scenario as sc


@pytest.fixture(scope="module")
def sim():
    s = Simulator(demo_layout())
    yield s
    s.close()


def run(sim, monitor, until=9.0):
    sim.reset(sc.HOME)
    path = JointPath.from_arrays([0.0, sc.TRAJ_DURATION], [sc.HOME, sc.REACH],
                                 [np.zeros(6), np.zeros(6)])
    rec, contacts, started, log = SsmRecord(), 0, False, []
    dt = 1 / 30
    while sim.time < until:
        t = sim.time
        if t >= sc.TRAJ_START and not started:
            sim.follow(path)
            started = True
        pts = sc.person_points(t)
        sim.set_person(pts)
        if monitor is not None:
            if pts is not None:
                monitor.observe(t, pts)
            out = monitor.step(t, sim.joint_positions(), sim.joint_velocities())
            sim.speed.command(out.scale)
            rec.add(out, dt)
            log.append((t, out.stop, float(np.abs(sim.joint_velocities()).max())))
        sim.step(8)
        contacts += bool(sim.clearance().contacts)
    return rec.summary(), contacts, log


def test_without_the_monitor_the_arm_touches_the_person(sim):
    _, contacts, _ = run(sim, None, until=5.0)
    assert contacts > 0


def test_the_monitor_stops_the_arm_before_contact_and_resumes_after(sim):
    s, contacts, log = run(sim, SsmMonitor(), until=13.0)
    assert contacts == 0
    assert s["protective_stops"] >= 1
    assert s["first_sight_stops"] == 0            # the person was seen far away first
    assert s["ssm_min_margin_m"] >= 0.0           # the check: S - S_p never negative in motion
    standing = [v for t, stop, v in log if 4.5 <= t < sc.LEAVE_AT]
    assert max(standing) < 0.01                   # at rest while the person stands in the path
    assert sim.trajectory_done()                  # after they left, the reach was finished
    assert np.abs(sim.joint_positions() - sc.REACH).max() < 5e-3
