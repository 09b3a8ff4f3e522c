"""Forward kinematics, point Jacobians and a damped-least-squares IK, all read from the URDF.

The arm is a serial chain of revolute joints (the six UR5 joints). Every link of the URDF is
attached to one "body": body 0 is the root (base_link), body k+1 is moved by arm joint k and
everything fixed to it. Joints that are not arm joints (the gripper's prismatic fingers) are
frozen at values given at construction (default: the URDF's upper limit, i.e. fingers open,
the largest collision footprint). All functions are batched over leading dimensions of q.
"""

import numpy as np

from .urdf_model import UrdfError, default_urdf_path, load_urdf

UR5_JOINTS = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
              "wrist_1_joint", "wrist_2_joint", "wrist_3_joint")


def _skew(v):
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _axis_rotation(axis, angle):
    """Rotation matrices (..., 3, 3) about a fixed unit axis by angles (...) (Rodrigues)."""
    K = _skew(axis)
    angle = np.asarray(angle, float)[..., None, None]
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


def _joint_motion(joint, value):
    T = np.eye(4)
    if joint.type in ("revolute", "continuous"):
        T[:3, :3] = _axis_rotation(joint.axis, value)
    elif joint.type == "prismatic":
        T[:3, 3] = joint.axis * value
    return T


def cross(a, b):
    """a x b over the last axis, broadcast (np.cross is several times slower on these shapes)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def rotation_log(R):
    """Rotation vector (axis * angle) of a rotation matrix."""
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    c = np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(c)
    s = np.linalg.norm(v) / 2.0
    if s < 1e-9:
        if c > 0:
            return np.zeros(3)
        # angle ~ pi: axis from the largest diagonal of (R + I) / 2
        B = (R + np.eye(3)) / 2.0
        k = int(np.argmax(np.diag(B)))
        axis = B[:, k] / np.sqrt(max(B[k, k], 1e-12))
        return axis * angle
    return v / (2.0 * s) * angle


class Kinematics:
    """UR5 kinematics from a URDF (default: ur5_description/urdf/ur5.urdf)."""

    def __init__(self, urdf_path=None, arm_joints=UR5_JOINTS, fixed_joint_values=None):
        self.model = load_urdf(urdf_path or default_urdf_path())
        m = self.model
        self.joint_names = tuple(arm_joints)
        for n in self.joint_names:
            if n not in m.joints:
                raise UrdfError(f"{m.path}: arm joint '{n}' not in the URDF")
            if m.joints[n].type not in ("revolute", "continuous"):
                raise UrdfError(f"{m.path}: arm joint '{n}' must be revolute")
        index = {n: k for k, n in enumerate(self.joint_names)}
        self.fixed_joint_values = {}
        for j in m.joints.values():
            if j.type != "fixed" and j.name not in index:
                v = (fixed_joint_values or {}).get(j.name, j.upper if np.isfinite(j.upper) else 0.0)
                self.fixed_joint_values[j.name] = float(np.clip(v, j.lower, j.upper))
        n = len(self.joint_names)
        self.lower = np.array([m.joints[k].lower for k in self.joint_names])
        self.upper = np.array([m.joints[k].upper for k in self.joint_names])
        self.max_velocity = np.array([m.joints[k].velocity for k in self.joint_names])
        self.axes = np.array([m.joints[k].axis for k in self.joint_names])
        self.pre = np.zeros((n, 4, 4))      # parent body frame <- joint frame at q = 0
        self.parent_body = np.zeros(n, int)
        self.link_body, self.link_offset = {m.root: 0}, {m.root: np.eye(4)}
        stack = [m.root]
        while stack:                        # walk the tree from the root
            link = stack.pop()
            for j in m.child_joints[link]:
                off = self.link_offset[link]
                if j.name in index:
                    k = index[j.name]
                    self.pre[k] = off @ j.origin
                    self.parent_body[k] = self.link_body[link]
                    self.link_body[j.child], self.link_offset[j.child] = k + 1, np.eye(4)
                else:
                    self.link_body[j.child] = self.link_body[link]
                    self.link_offset[j.child] = off @ j.origin @ _joint_motion(
                        j, self.fixed_joint_values.get(j.name, 0.0))
                stack.append(j.child)
        for k in range(n):
            if self.parent_body[k] != k:
                raise UrdfError(f"{m.path}: arm joints are not a serial chain in the order {self.joint_names}")
        self.n_bodies = n + 1
        K = np.array([_skew(a) for a in self.axes])
        self._pre_I = self.pre[:, :3, :3].copy()
        self._pre_K = self._pre_I @ K
        self._pre_K2 = self._pre_I @ K @ K
        self.body_links = [[ln for ln, b in self.link_body.items() if b == i] for i in range(self.n_bodies)]

    @property
    def dof(self):
        return len(self.joint_names)

    # ---------------------------------------------------------------- forward kinematics
    def body_transforms(self, q):
        """World <- body frames, shape (..., n_bodies, 4, 4), for q of shape (..., dof)."""
        q = np.asarray(q, float)
        lead = q.shape[:-1]
        T = np.empty(lead + (self.n_bodies, 4, 4))
        T[..., 0, :, :] = np.eye(4)
        M = np.zeros(lead + (4, 4))
        M[..., 3, 3] = 1.0
        s, c = np.sin(q)[..., None, None], np.cos(q)[..., None, None]
        for k in range(self.dof):
            # pre[k] @ Rot(axis_k, q_k), with Rot = I + s K + (1 - c) K^2 expanded
            M[..., :3, :3] = self._pre_I[k] + s[..., k, :, :] * self._pre_K[k] + (1.0 - c[..., k, :, :]) * self._pre_K2[k]
            M[..., :3, 3] = self.pre[k, :3, 3]
            T[..., k + 1, :, :] = T[..., k, :, :] @ M
        return T

    def joint_frames(self, T):
        """World axes (..., dof, 3) and origins (..., dof, 3) of the arm joints, from body_transforms."""
        F = T[..., :-1, :, :] @ self.pre     # world <- joint frame (at the joint's q = 0)
        axes = (F[..., :3, :3] @ self.axes[:, :, None])[..., 0]
        return axes, F[..., :3, 3]

    def link_pose(self, q, link):
        """World <- link frame (..., 4, 4)."""
        if link not in self.link_body:
            raise KeyError(f"unknown link '{link}'; links: {sorted(self.link_body)}")
        T = self.body_transforms(q)
        return T[..., self.link_body[link], :, :] @ self.link_offset[link]

    def points(self, T, bodies, local):
        """World positions (..., P, 3) of points ``local`` (P, 3) fixed on ``bodies`` (P,)."""
        Tb = T[..., bodies, :, :]
        return (Tb[..., :3, :3] @ np.asarray(local, float)[:, :, None])[..., 0] + Tb[..., :3, 3]

    def point_jacobians(self, T, bodies, x):
        """d x / d q, shape (..., P, 3, dof), for world points x (..., P, 3) on ``bodies`` (P,)."""
        axes, origins = self.joint_frames(T)
        r = x[..., :, None, :] - origins[..., None, :, :]                    # (..., P, dof, 3)
        J = cross(axes[..., None, :, :], r)                                   # (..., P, dof, 3)
        moved = np.arange(self.dof)[None, :] < np.asarray(bodies)[:, None]  # joint k moves body > k
        J = J * moved[..., None]
        return np.swapaxes(J, -1, -2)

    def point_jacobians_at(self, T, bodies, x):
        """d x / d q (M, 3, dof) for M world points x (M, 3), point m on body bodies[m] of the
        configuration whose body transforms are T[m] (M, n_bodies, 4, 4)."""
        axes, origins = self.joint_frames(T)                              # (M, dof, 3)
        J = cross(axes, x[:, None, :] - origins)                          # (M, dof, 3)
        J = J * (np.arange(self.dof)[None, :] < np.asarray(bodies)[:, None])[..., None]
        return np.swapaxes(J, -1, -2)

    def jacobian(self, q, link, point=(0.0, 0.0, 0.0)):
        """6 x dof geometric Jacobian (linear rows of the point, then angular) of a link."""
        return self._jacobian_at(self.body_transforms(np.asarray(q, float)), link, point)

    def _jacobian_at(self, T, link, point=(0.0, 0.0, 0.0)):
        """``jacobian`` from the body transforms T of the configurations."""
        b = self.link_body[link]
        local = (self.link_offset[link] @ np.r_[np.asarray(point, float), 1.0])[:3]
        x = self.points(T, np.array([b]), local[None])
        Jv = self.point_jacobians(T, np.array([b]), x)[..., 0, :, :]
        axes, _ = self.joint_frames(T)
        Jw = np.swapaxes(axes, -1, -2) * (np.arange(self.dof) < b)
        return np.concatenate([Jv, Jw], axis=-2)

    # ---------------------------------------------------------------- inverse kinematics
    def ik(self, target, seed, link="tcp", iterations=200, tol=1e-6, damping=1e-3):
        """Damped-least-squares IK for a 4x4 pose of ``link``; returns (q, converged)."""
        q, ok = self.ik_many(np.asarray(target, float)[None], np.asarray(seed, float)[None], link,
                             iterations, tol, damping)
        return q[0], bool(ok[0])

    def ik_many(self, targets, seeds, link="tcp", iterations=200, tol=1e-6, damping=1e-3):
        """``ik`` of B poses (B, 4, 4) from seeds (B, dof) at once, each stopping where it
        converges; returns (q (B, dof), converged (B,))."""
        q = np.array(seeds, float)
        targets = np.asarray(targets, float)
        done = np.zeros(len(q), bool)
        for _ in range(iterations):
            live = np.flatnonzero(~done)
            Tb = self.body_transforms(q[live])               # once for the pose and the Jacobian
            T = Tb[:, self.link_body[link]] @ self.link_offset[link]
            dp = targets[live, :3, 3] - T[:, :3, 3]
            dw = np.array([rotation_log(g[:3, :3] @ t[:3, :3].T) for g, t in zip(targets[live], T)])
            err = np.concatenate([dp, dw.reshape(-1, 3)], axis=1)
            conv = np.linalg.norm(err, axis=1) < tol
            done[live[conv]] = True
            live, err, Tb = live[~conv], err[~conv], Tb[~conv]
            if not len(live):
                break
            J = self._jacobian_at(Tb, link)                                    # (L, 6, dof)
            JJ = J @ np.swapaxes(J, 1, 2) + damping * np.eye(6)
            dq = (np.swapaxes(J, 1, 2) @ np.linalg.solve(JJ, err[..., None]))[..., 0]
            q[live] = q[live] + np.clip(dq, -0.3, 0.3)
        return np.clip(q, self.lower, self.upper), done
