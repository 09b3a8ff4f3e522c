"""Inverse kinematics of the tcp for top-down grasps, on the same URDF as the simulator.

pybullet's damped-least-squares IK (calculateInverseKinematics) run in its own DIRECT client
from a rest pose near the demo's home (elbow up, wrist down), then checked with pybullet's
forward kinematics: a solution farther than `tolerance` from the requested pose is refused
(ValueError) instead of being returned.
"""
import numpy as np
import pybullet as pb

from bi_robot.joints import UR5_JOINT_NAMES as ARM_JOINTS
from hrc_sim.simulator import default_urdf_path

# tcp z axis pointing down (-z of base), tcp x along base -x: fingers close along base y
DOWN_XYZW = (1.0, 0.0, 0.0, 0.0)


class TopDownIK:
    def __init__(self, urdf_path=None, rest=(0.0, -1.7, 1.9, -1.77, -1.5708, 0.0), tolerance=2e-3):
        self.cid = pb.connect(pb.DIRECT)
        self.robot = pb.loadURDF(str(urdf_path or default_urdf_path()), useFixedBase=True,
                                 physicsClientId=self.cid)
        self.rest = np.asarray(rest, dtype=float)
        self.tol = tolerance
        names = {}
        for j in range(pb.getNumJoints(self.robot, physicsClientId=self.cid)):
            info = pb.getJointInfo(self.robot, j, physicsClientId=self.cid)
            names[info[12].decode()] = j
            names["joint:" + info[1].decode()] = j
        self.tcp = names["tcp"]
        self.arm = [names["joint:" + n] for n in ARM_JOINTS]
        self.movable = [j for j in range(pb.getNumJoints(self.robot, physicsClientId=self.cid))
                        if pb.getJointInfo(self.robot, j, physicsClientId=self.cid)[2] != pb.JOINT_FIXED]

    def fk(self, q):
        for i, j in enumerate(self.arm):
            pb.resetJointState(self.robot, j, float(q[i]), physicsClientId=self.cid)
        s = pb.getLinkState(self.robot, self.tcp, computeForwardKinematics=True,
                            physicsClientId=self.cid)
        return np.array(s[4]), np.array(s[5])

    def solve(self, position, orientation_xyzw=DOWN_XYZW, seed=None):
        """Joint angles (6,) putting the tcp at position with the given orientation."""
        position = np.asarray(position, dtype=float)
        q = self.rest.copy() if seed is None else np.asarray(seed, dtype=float).copy()
        n_mov = len(self.movable)
        for _ in range(3):
            for i, j in enumerate(self.arm):
                pb.resetJointState(self.robot, j, float(q[i]), physicsClientId=self.cid)
            sol = pb.calculateInverseKinematics(
                self.robot, self.tcp, position.tolist(), list(orientation_xyzw),
                lowerLimits=[-2 * np.pi] * n_mov, upperLimits=[2 * np.pi] * n_mov,
                jointRanges=[4 * np.pi] * n_mov,
                restPoses=list(self.rest) + [0.0] * (n_mov - 6),
                maxNumIterations=200, residualThreshold=1e-6, physicsClientId=self.cid)
            q = np.array(sol[:6])
        q = self._refine((q + np.pi) % (2 * np.pi) - np.pi, position, orientation_xyzw)
        # each joint to the turn nearest the seed (same pose, no needless full wrist turns)
        ref = self.rest if seed is None else np.asarray(seed, dtype=float)
        q = ref + (q - ref + np.pi) % (2 * np.pi) - np.pi
        p, o = self.fk(q)
        err_p = np.linalg.norm(p - position)
        err_o = 1 - abs(float(np.dot(o, orientation_xyzw)))
        if err_p > self.tol or err_o > 1e-4:
            raise ValueError(f"IK: no top-down tcp pose at {position.round(3).tolist()} "
                             f"(residual {err_p * 1000:.1f} mm)")
        return q

    def _refine(self, q, position, orientation_xyzw, iterations=60):
        """Damped Newton steps on the full 6-D pose error with pybullet's Jacobian."""
        target_R = np.array(pb.getMatrixFromQuaternion(orientation_xyzw)).reshape(3, 3)
        n_mov = len(self.movable)
        for _ in range(iterations):
            p, o = self.fk(q)
            R = np.array(pb.getMatrixFromQuaternion(o.tolist())).reshape(3, 3)
            # orientation error as a rotation vector (small-angle: half the skew part)
            dR = target_R @ R.T
            w = 0.5 * np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]])
            err = np.concatenate([position - p, w])
            if np.linalg.norm(err) < 1e-7:
                break
            all_q = [pb.getJointState(self.robot, j, physicsClientId=self.cid)[0]
                     for j in self.movable]
            jl, ja = pb.calculateJacobian(self.robot, self.tcp, [0, 0, 0], all_q, [0.0] * n_mov,
                                          [0.0] * n_mov, physicsClientId=self.cid)
            cols = [self.movable.index(j) for j in self.arm]
            J = np.vstack([np.array(jl)[:, cols], np.array(ja)[:, cols]])
            q = q + J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), err)
        return q

    def close(self):
        if pb.isConnected(self.cid):
            pb.disconnect(self.cid)
