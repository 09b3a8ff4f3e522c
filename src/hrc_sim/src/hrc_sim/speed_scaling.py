"""The simulator's side of speed and separation monitoring: time scaling of the running trajectory.

The monitor (bi_safety) publishes a speed scale k in [0, 1]. The simulator follows its
trajectory on a clock of its own, the trajectory time, which advances k seconds per simulated
second: the path stays the same, the joint velocities are k times the trajectory's. k follows
the monitor's value, downward no faster than the joints can decelerate and upward at
`up_rate` per second:

- down: each joint's speed k |dq_j| falls by at most a_j dt per step, with a_j the UR5's
  decelerations of bi_safety.params (from the UR5 manual's stop table), so a stop from joint
  speeds dq takes max_j |dq_j| / a_j = T_s: the stopping time the monitor assumed, and the arm's
  points slow down linearly over it (the monitor's S_s = v_r T_s / 2);
- up: k rises by at most up_rate dt per step (0 to 1 in 1 / up_rate s).

With k = 1 throughout the trajectory time equals the simulated time, step for step.

This is the same contract a real UR offers through its speed scaling (see bi_safety's README):
the controller scales the running program's time, it does not replan.
"""
import math

import numpy as np


class SpeedScaling:
    def __init__(self, decelerations=None, up_rate=2.0):
        if decelerations is None:
            from bi_safety.params import SsmParams
            decelerations = SsmParams().decelerations()
        self.decelerations = np.asarray(decelerations, float)
        if not (np.all(np.isfinite(self.decelerations)) and np.all(self.decelerations > 0)):
            raise ValueError(f"speed scaling: decelerations must be positive, got {decelerations}")
        if not (math.isfinite(up_rate) and up_rate > 0):
            raise ValueError(f"speed scaling: up_rate must be positive, got {up_rate!r}")
        self.up_rate = float(up_rate)
        self.reset()

    def reset(self, clock=0.0):
        self.clock = float(clock)      # trajectory time, s
        self.scale = 1.0               # applied now
        self.target = 1.0              # last commanded

    def command(self, scale):
        """The monitor's speed scale (NaN or out of range: clamped, NaN means 0)."""
        scale = float(scale)
        self.target = 0.0 if math.isnan(scale) else min(1.0, max(0.0, scale))

    def advance(self, dt, nominal_velocity):
        """One step of dt s with the trajectory's own joint velocities `nominal_velocity`
        (rad/s at scale 1) now; returns the scale applied at the step's end."""
        old = self.scale
        if self.target < old:
            need = float(np.max(np.abs(np.asarray(nominal_velocity, float)) / self.decelerations))
            step = dt / need if need > 0 else math.inf   # scale lost per step at a_j
            new = max(self.target, old - step)
        else:
            new = min(self.target, old + self.up_rate * dt)
        self.scale = new
        self.clock += 0.5 * (old + new) * dt if old != new else old * dt
        return new
