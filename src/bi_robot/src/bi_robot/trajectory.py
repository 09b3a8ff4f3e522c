"""Following a timed joint trajectory: the setpoint (position, velocity) at any time.

The semantics are those of ROS's joint_trajectory_controller, reduced to what the demo needs:
a new trajectory replaces the old one from the moment it is received; when its first point has
time_from_start > 0, the robot moves from wherever it is to that point in that time (so a
trajectory never jumps); between points positions are interpolated by cubic Hermite splines on
the points' velocities when given, linearly otherwise; after the last point the setpoint holds
the last position with zero velocity.
"""
from dataclasses import dataclass

import numpy as np


class TrajectoryError(ValueError):
    """A trajectory that cannot be followed (names the field that is wrong)."""


@dataclass
class JointPath:
    """A timed joint path: times[k] (s from its start) and positions[k] (rad)."""
    times: np.ndarray                  # (K,), strictly increasing, >= 0
    positions: np.ndarray              # (K, n)
    velocities: np.ndarray | None = None   # (K, n) or None

    @classmethod
    def from_arrays(cls, times, positions, velocities=None, n_joints=None):
        times = np.asarray(times, dtype=float).reshape(-1)
        positions = np.asarray(positions, dtype=float)
        if positions.ndim != 2 or positions.shape[0] != times.shape[0] or times.size == 0:
            raise TrajectoryError(
                f"points: {times.size} times but positions of shape {positions.shape}")
        if n_joints is not None and positions.shape[1] != n_joints:
            raise TrajectoryError(f"points.positions: {positions.shape[1]} values, "
                                  f"the robot has {n_joints} joints")
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(positions))):
            raise TrajectoryError("points: NaN or infinite time_from_start or position")
        if np.any(times < 0) or np.any(np.diff(times) <= 0):
            raise TrajectoryError("points.time_from_start: must be >= 0 and strictly increasing")
        if velocities is not None:
            velocities = np.asarray(velocities, dtype=float)
            if velocities.shape != positions.shape or not np.all(np.isfinite(velocities)):
                velocities = None          # unusable velocities: fall back to linear
        return cls(times, positions, velocities)

    @property
    def duration(self):
        return float(self.times[-1])


class TrajectoryFollower:
    """Holds the active trajectory and answers setpoint(t) for the position controller."""

    def __init__(self, n_joints):
        self.n = n_joints
        self._path = None          # JointPath with the start state prepended when needed
        self._t0 = 0.0
        self._hold = None          # position held when no trajectory is active

    def hold(self, q):
        """Stop following; hold position q."""
        self._path = None
        self._hold = np.asarray(q, dtype=float).copy()

    def start(self, path: JointPath, t_now: float, q_now, dq_now=None):
        """Follow `path` from time t_now, starting from the current state (q_now, dq_now)."""
        q_now = np.asarray(q_now, dtype=float)
        dq_now = np.zeros(self.n) if dq_now is None else np.asarray(dq_now, dtype=float)
        times, pos, vel = path.times, path.positions, path.velocities
        if times[0] > 1e-9:
            # prepend the current state so the robot blends into the first point
            times = np.concatenate([[0.0], times])
            pos = np.vstack([q_now, pos])
            vel = None if vel is None else np.vstack([dq_now, vel])
        self._path = JointPath(times, pos, vel)
        self._t0 = float(t_now)
        self._hold = pos[-1].copy()

    @property
    def active(self):
        return self._path is not None

    def done(self, t_now):
        return self._path is None or t_now - self._t0 >= self._path.duration

    def setpoint(self, t_now):
        """(position, velocity) the controller should track at time t_now, or (None, None)
        when nothing was ever commanded."""
        if self._path is None:
            if self._hold is None:
                return None, None
            return self._hold, np.zeros(self.n)
        s = t_now - self._t0
        p = self._path
        if s >= p.duration:
            return p.positions[-1], np.zeros(self.n)
        if s <= 0:
            return p.positions[0], np.zeros(self.n)
        k = int(np.searchsorted(p.times, s, side="right")) - 1
        k = min(max(k, 0), len(p.times) - 2)
        h = p.times[k + 1] - p.times[k]
        u = (s - p.times[k]) / h
        q0, q1 = p.positions[k], p.positions[k + 1]
        if p.velocities is None:
            return q0 + u * (q1 - q0), (q1 - q0) / h
        v0, v1 = p.velocities[k] * h, p.velocities[k + 1] * h
        h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
        h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
        q = h00 * q0 + h10 * v0 + h01 * q1 + h11 * v1
        dh00, dh10 = 6 * u**2 - 6 * u, 3 * u**2 - 4 * u + 1
        dh01, dh11 = -6 * u**2 + 6 * u, 3 * u**2 - 2 * u
        dq = (dh00 * q0 + dh10 * v0 + dh01 * q1 + dh11 * v1) / h
        return q, dq
