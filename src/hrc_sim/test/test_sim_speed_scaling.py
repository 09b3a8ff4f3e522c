"""The simulator honours the monitor's speed scale: time scaling, and a stop within the time and
distance the monitor assumed (bi_safety's stop model)."""
import math

import numpy as np
import pytest

from bi_robot.trajectory import JointPath
from bi_safety.params import SsmParams
from bi_safety.separation import stop_time
import bi_tabletop as tt
from hrc_sim.layout import demo_layout
from hrc_sim.simulator import Simulator
from hrc_sim.speed_scaling import SpeedScaling

HOME = np.array(tt.HOME_Q)
A = SsmParams().decelerations()


def test_scale_one_keeps_the_trajectory_time_equal_to_the_time():
    s = SpeedScaling(A)
    t = 0.0
    for _ in range(1000):
        s.advance(1 / 240, [1.0, 0, 0, 0, 0, 0])
        t += 1 / 240
    assert s.clock == t and s.scale == 1.0


def test_a_stop_takes_the_monitors_stopping_time():
    s = SpeedScaling(A)
    dq = np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0])      # shoulder at 1 rad/s
    s.command(0.0)
    dt, t, angle = 1e-3, 0.0, 0.0
    while s.scale > 0:
        k0 = s.scale
        s.advance(dt, dq)
        angle += 0.5 * (k0 + s.scale) * dt * 1.0
        t += dt
    T_s = stop_time(dq, SsmParams())
    assert t == pytest.approx(T_s, abs=dt)
    assert angle == pytest.approx(0.5 * 1.0 * T_s, abs=2 * dt)       # linear slow-down
    assert s.clock == pytest.approx(0.5 * T_s, abs=2 * dt)


def test_scale_follows_the_command_up_at_the_ramp_rate_and_nan_means_zero():
    s = SpeedScaling(A, up_rate=2.0)
    s.command(0.0)
    s.advance(1.0, np.zeros(6))               # at rest: the stop is immediate
    assert s.scale == 0.0
    s.command(0.8)
    s.advance(0.1, np.zeros(6))
    assert s.scale == pytest.approx(0.2)
    s.advance(1.0, np.zeros(6))
    assert s.scale == pytest.approx(0.8)
    s.command(math.nan)
    assert s.target == 0.0
    s.command(7.0)
    assert s.target == 1.0
    with pytest.raises(ValueError, match="decelerations"):
        SpeedScaling([1, 2, 0, 1, 1, 1])


@pytest.fixture(scope="module")
def sim():
    s = Simulator(demo_layout())
    yield s
    s.close()


def test_half_scale_covers_half_the_path(sim):
    sim.reset(HOME)
    goal = HOME + np.array([0.8, 0, 0, 0, 0, 0])
    sim.follow(JointPath.from_arrays([0.0, 2.0], [HOME, goal], [np.zeros(6), np.zeros(6)]))
    sim.speed.command(0.5)
    sim.step(int(2.0 / sim.dt))               # at rest at the start: the scale drops at once
    assert sim.trajectory_elapsed() == pytest.approx(0.5 * 2.0, abs=0.01)
    assert not sim.trajectory_done()
    sim.speed.command(1.0)
    sim.step(int(1.5 / sim.dt))
    assert sim.trajectory_done()
    assert np.abs(sim.joint_positions() - goal).max() < 5e-3


def test_the_simulated_arm_stops_within_the_assumed_time_and_angle(sim):
    """A stop commanded at speed: the arm itself (pybullet, position control) comes to rest
    within the monitor's T_s (plus the tracking lag of two control steps) and turns no
    farther than the monitor's stopping angle allows (the speed there times T_s / 2)."""
    sim.reset(HOME)
    goal = HOME + np.array([2.0, 0, 0, 0, 0, 2.0])      # base and wrist 3
    sim.follow(JointPath.from_arrays([0.0, 2.0], [HOME, goal], [np.zeros(6), np.zeros(6)]))
    sim.step(int(1.0 / sim.dt))               # mid-path: the Hermite peak speed, 1.5 rad/s
    dq = sim.joint_velocities()
    q0 = sim.joint_positions()
    T_s = stop_time(dq, SsmParams())
    assert T_s == pytest.approx(1.5 / A[5], rel=0.05)   # the wrist's (slowest) deceleration
    sim.speed.command(0.0)
    t0 = sim.time
    while np.abs(sim.joint_velocities()).max() > 0.01 and sim.time - t0 < 2.0:
        sim.step()
    assert sim.time - t0 <= T_s + 2 * sim.dt + 0.02
    angle = float(np.abs(sim.joint_positions() - q0).max())
    assert angle <= 0.5 * float(np.abs(dq).max()) * T_s + 0.01
    held = sim.joint_positions()
    sim.step(240)
    assert np.abs(sim.joint_positions() - held).max() < 1e-3     # stays stopped
