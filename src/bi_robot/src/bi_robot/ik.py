"""Inverse kinematics of the tcp for top-down grasps, in plain numpy, so that the executive's task
poses need no simulator (and no pybullet).

The kinematic model is the planner's (chomp_lite.kinematics, read from
ur5_description/urdf/ur5.urdf, the file the simulator loads too): one model of the arm, not a
second one here. Solving is damped least squares on the full 6-D pose error from a seed, so the
branch is chosen by the caller, deliberately: the seed is the configuration the arm comes from
(for a descent the pre-grasp, for a drop the lift), and a solution on another branch than the
seed's (elbow or wrist flipped, or the shoulder thrown back over the base) is refused rather
than returned, as is one farther than the tolerance from the requested pose (ValueError).

`solve_free_yaw` is for a pose whose yaw about the vertical is free up to a symmetry (a held
box set down: its footprint is the same every half turn): of the tcp orientations that keep
the box's world yaw modulo the symmetry, the one with the least joint motion from the seed.
"""
import numpy as np

from bi_geometry.quaternions import matrix_to_quaternion_xyzw, quaternion_xyzw_to_matrix

# tcp z axis pointing down (-z of base), tcp x along base x: fingers close along base y
DOWN_XYZW = (1.0, 0.0, 0.0, 0.0)
REST_Q = (0.0, -1.7, 1.9, -1.77, -1.5708, 0.0)
ORIENTATION_TOLERANCE = 1e-3     # rad
ELBOW, WRIST_2 = 2, 4            # the joints whose sign tells the branch (elbow up, wrist down)
SHOULDER_SWING = np.pi / 2       # rad: a larger change of shoulder_lift is another branch


def _yaw(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def same_branch(q, ref):
    """True if q is on ref's branch: the elbow and wrist_2 bent the same way (sign) and the
    shoulder not swung over by more than a quarter turn."""
    q, ref = np.asarray(q, float), np.asarray(ref, float)
    return bool(np.sign(q[ELBOW]) == np.sign(ref[ELBOW])
                and np.sign(np.sin(q[WRIST_2])) == np.sign(np.sin(ref[WRIST_2]))
                and abs(q[1] - ref[1]) <= SHOULDER_SWING)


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
        """Joint angles (6,) putting the tcp at position with the given orientation, on the
        seed's branch (default seed: the rest pose), each joint on the turn nearest the seed."""
        target = np.eye(4)
        target[:3, :3] = quaternion_xyzw_to_matrix(orientation_xyzw)
        target[:3, 3] = np.asarray(position, dtype=float).reshape(3)
        return self._solve(target, self.rest if seed is None else np.asarray(seed, float))

    def solve_free_yaw(self, position, yaw_of_xyzw, seed, symmetry=np.pi):
        """The tcp pointing as `yaw_of_xyzw` up to a turn by a multiple of `symmetry` about the
        vertical (the held object's footprint unchanged), on the seed's branch, at the turn
        with the least joint motion from the seed: the smallest largest joint change (the
        duration of the move there; to a micro-radian), then the smallest sum of changes."""
        seed = np.asarray(seed, float)

        def motion(q):
            d = np.abs(q - seed)
            return (round(float(d.max()), 6), float(d.sum()))

        R0 = quaternion_xyzw_to_matrix(yaw_of_xyzw)
        n = int(round(2 * np.pi / symmetry))
        if n < 1 or abs(n * symmetry - 2 * np.pi) > 1e-9:
            raise ValueError(f"IK: symmetry must divide a full turn, got {symmetry}")
        best, errors = None, []
        for k in range(n):
            target = np.eye(4)
            target[:3, :3] = _yaw(k * symmetry) @ R0
            target[:3, 3] = np.asarray(position, dtype=float).reshape(3)
            try:
                q = self._solve(target, seed)
            except ValueError as exc:
                errors.append(str(exc))
                continue
            if best is None or motion(q) < motion(best):
                best = q
        if best is None:
            raise ValueError("; ".join(errors))
        return best

    def _solve(self, target, ref):
        position = target[:3, 3]
        q, ok = self.kin.ik(target, ref, self.link, iterations=300, tol=1e-9)
        if not (ok and same_branch(q, ref)):
            # far around the base from the seed: start again with the base joint turned by the
            # azimuth between the seed's tcp and the target (DLS alone stalls or flips across it)
            here = self.kin.link_pose(ref, self.link)[:3, 3]
            turn = np.arctan2(position[1], position[0]) - np.arctan2(here[1], here[0])
            start = ref.copy()
            start[0] += (turn + np.pi) % (2 * np.pi) - np.pi
            q, ok = self.kin.ik(target, start, self.link, iterations=300, tol=1e-9)
        # each joint to the turn nearest the seed (same pose, no needless full turns)
        q = ref + (q - ref + np.pi) % (2 * np.pi) - np.pi
        T = self.kin.link_pose(q, self.link)
        err_p = float(np.linalg.norm(T[:3, 3] - position))
        cos = (np.trace(target[:3, :3].T @ T[:3, :3]) - 1.0) / 2.0
        err_o = float(np.arccos(np.clip(cos, -1.0, 1.0)))
        where = np.round(position, 3).tolist()
        if not (err_p <= self.tol and err_o <= ORIENTATION_TOLERANCE):
            raise ValueError(f"IK: no top-down tcp pose at {where} "
                             f"(residual {err_p * 1000:.1f} mm, {np.degrees(err_o):.2f} deg)")
        if not same_branch(q, ref):
            raise ValueError(f"IK: the tcp pose at {where} is only reached on another branch "
                             f"than the seed's ({np.round(q, 2).tolist()} from "
                             f"{np.round(ref, 2).tolist()})")
        return q
