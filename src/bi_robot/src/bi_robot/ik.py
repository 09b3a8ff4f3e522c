"""Inverse kinematics of the tcp for top-down grasps, in plain numpy on the planner's URDF model
(chomp_lite.kinematics: ur5_description/urdf/ur5.urdf, the file the simulator loads too), so
that the executive's task poses need no simulator.

Damped least squares on the full 6-D pose error from a seed (the previous pose along the same
vertical, or the rest pose near the demo's home: elbow up, wrist down; where that stalls, from
the seed with its base joint turned toward the target), then every joint is
moved to the turn nearest the seed, and the result is checked by forward kinematics: a
solution farther than `tolerance` from the requested pose is refused (ValueError), never
returned.
"""
import numpy as np
from bi_geometry.quaternions import matrix_to_quaternion_xyzw, quaternion_xyzw_to_matrix

# tcp z axis pointing down (-z of base), tcp x along base x: fingers close along base y
DOWN_XYZW = (1.0, 0.0, 0.0, 0.0)
REST_Q = (0.0, -1.7, 1.9, -1.77, -1.5708, 0.0)
ORIENTATION_TOLERANCE = 1e-3     # rad


class TopDownIK:
    def __init__(self, kinematics=None, rest=REST_Q, tolerance=2e-3, link="tcp"):
        if kinematics is None:
            from chomp_lite.kinematics import Kinematics
            kinematics = Kinematics()
        self.kin = kinematics
        self.rest = np.asarray(rest, dtype=float)
        self.tol = float(tolerance)
        self.link = link

    def fk(self, q):
        """(position (3,), orientation (x, y, z, w)) of the tcp at q."""
        T = self.kin.link_pose(np.asarray(q, float), self.link)
        return T[:3, 3].copy(), matrix_to_quaternion_xyzw(T[:3, :3])

    def solve(self, position, orientation_xyzw=DOWN_XYZW, seed=None):
        """Joint angles (6,) putting the tcp at position with the given orientation."""
        position = np.asarray(position, dtype=float).reshape(3)
        target = np.eye(4)
        target[:3, :3] = quaternion_xyzw_to_matrix(orientation_xyzw)
        target[:3, 3] = position
        ref = self.rest if seed is None else np.asarray(seed, dtype=float)
        q, ok = self.kin.ik(target, ref, self.link, iterations=300, tol=1e-9)
        if not ok:
            # far around the base from the seed: start again with the base joint turned by the
            # azimuth between the seed's tcp and the target (DLS alone stalls across it)
            here = self.kin.link_pose(ref, self.link)[:3, 3]
            turn = np.arctan2(position[1], position[0]) - np.arctan2(here[1], here[0])
            start = ref.copy()
            start[0] += (turn + np.pi) % (2 * np.pi) - np.pi
            q, ok = self.kin.ik(target, start, self.link, iterations=300, tol=1e-9)
        # each joint to the turn nearest the seed (same pose, no needless full wrist turns)
        q = ref + (q - ref + np.pi) % (2 * np.pi) - np.pi
        T = self.kin.link_pose(q, self.link)
        err_p = float(np.linalg.norm(T[:3, 3] - position))
        cos = (np.trace(target[:3, :3].T @ T[:3, :3]) - 1.0) / 2.0
        err_o = float(np.arccos(np.clip(cos, -1.0, 1.0)))
        if not (err_p <= self.tol and err_o <= ORIENTATION_TOLERANCE):
            raise ValueError(f"IK: no top-down tcp pose at {position.round(3).tolist()} "
                             f"(residual {err_p * 1000:.1f} mm, {np.degrees(err_o):.2f} deg)")
        return q
