"""Separation distance S and protective separation distance S_p (ISO/TS 15066:2016, 5.5.4).

    S_p = S_h + S_r + S_s + C + Z_d + Z_r

- S_h = v_h (T_r + T_s + age): the person's motion while the robot reacts and stops; `age` is how
  old the keypoints are at the monitor (a late frame is a longer reaction);
- S_r = v_r (T_r + state_age): the robot's motion during the reaction time, at its current
  speed, and since its joint state was measured (`state_age`: a late joint state);
- S_s = f v_r T_s: the robot's stopping distance (the stop model of bi_safety.params);
- C, Z_d, Z_r: the intrusion distance and the person's and robot's position uncertainties.

S is the distance between the arm's capsules (chomp_lite's capsules containing the URDF's
collision primitives) and the person's capsules (bi_person.body), taken per arm capsule; v_r is
that capsule's directed speed toward the person (its closest point's velocity along the line to
the person, a part moving away counts 0, plus radius x angular speed); T_s = max_j |dq_j| / a_j.
Each arm capsule has its own S - S_p; the monitor keeps the smallest (a slow part near the
person and a fast one farther off are both checked).

The speed scale is 1 when S >= S_p + slow_zone, 0 at S <= S_p and linear in between.
"""
from dataclasses import dataclass

import numpy as np
from chomp_lite.collision_world import primitive_capsules
from chomp_lite.geometry import segment_distance
from chomp_lite.kinematics import Kinematics


class SafetyInputError(ValueError):
    """An input the monitor must not compute with (names what is wrong): it means stop."""


@dataclass
class Terms:
    """One evaluation of S_p and its terms (m, s, m/s)."""
    S_h: float
    S_r: float
    S_s: float
    C: float
    Z_d: float
    Z_r: float
    v_h: float
    v_r: float
    T_r: float
    T_s: float

    @property
    def S_p(self):
        return self.S_h + self.S_r + self.S_s + self.C + self.Z_d + self.Z_r

    def as_dict(self):
        d = {k: float(getattr(self, k)) for k in ("S_h", "S_r", "S_s", "C", "Z_d", "Z_r", "v_h",
                                                 "v_r", "T_r", "T_s")}
        d["S_p"] = float(self.S_p)
        return d


def stop_time(dq, params):
    """T_s (s) of a stop from joint speeds dq (rad/s) at the decelerations of params."""
    dq = np.asarray(dq, float)
    if dq.shape != (6,) or not np.all(np.isfinite(dq)):
        raise SafetyInputError(f"joint velocities: expected 6 finite values, got {dq.tolist()}")
    return float(np.max(np.abs(dq) / np.asarray(params.decelerations())))


def protective_distance(v_h, v_r, dq, params, age=0.0, state_age=0.0):
    """Terms of S_p for a person speed v_h, the arm's closest-point speed v_r (m/s), the joint
    speeds dq (rad/s), keypoints `age` s old and a joint state `state_age` s old."""
    for name, v in (("person speed", v_h), ("robot speed", v_r), ("keypoint age", age),
                    ("joint state age", state_age)):
        if not np.isfinite(v) or v < 0:
            raise SafetyInputError(f"{name}: expected a finite value >= 0, got {v!r}")
    T_s = stop_time(dq, params)
    T_r = params.reaction_time
    return Terms(S_h=v_h * (T_r + T_s + age), S_r=v_r * (T_r + state_age),
                 S_s=params.stop_distance_factor * v_r * T_s, C=params.intrusion_distance,
                 Z_d=params.position_uncertainty, Z_r=params.robot_uncertainty,
                 v_h=v_h, v_r=v_r, T_r=T_r, T_s=T_s)


def speed_scale(S, S_p, slow_zone):
    """1 when S >= S_p + slow_zone, 0 when S <= S_p, linear in between; NaN input: 0."""
    if not (np.isfinite(S_p) and slow_zone > 0) or np.isnan(S):
        return 0.0
    return float(np.clip((S - S_p) / slow_zone, 0.0, 1.0))


@dataclass
class Separation:
    """The arm's capsules against the person: per arm capsule (P of them) its gap to the nearest
    person capsule and its directed speed toward it; `distance` etc. of the nearest pair."""
    distance: float            # S, m: the smallest gap (inf without a person)
    arm_point: np.ndarray      # closest point on the arm (surface), base frame
    person_point: np.ndarray   # closest point on the person (surface)
    arm_link: str
    person_part: str
    robot_speed: float         # v_r of the nearest pair's arm capsule, m/s
    gaps: np.ndarray = None    # (P,) m, each arm capsule to its nearest person capsule
    speeds: np.ndarray = None  # (P,) m/s, each arm capsule's directed speed toward it
    arm_points: np.ndarray = None      # (P, 3) surface points of those pairs
    person_points: np.ndarray = None   # (P, 3)
    person_parts: list = None          # (P,) names of those person capsules
    links: list = None                 # (P,) arm link of each capsule

    def pair(self, i):
        """The same record for arm capsule i's pair (the one that limits, say)."""
        return Separation(float(self.gaps[i]), self.arm_points[i], self.person_points[i],
                          self.links[i], self.person_parts[i], float(self.speeds[i]),
                          self.gaps, self.speeds, self.arm_points, self.person_points,
                          self.person_parts, self.links)


class ArmModel:
    """The arm's capsules at a configuration, and the speed of any of its points."""

    def __init__(self, kin=None):
        self.kin = kin or Kinematics()
        self.body, self.a, self.b, self.r, self.links = primitive_capsules(self.kin)

    def capsules(self, q):
        """World ends (P, 3), (P, 3) and radii (P,) of the arm's capsules at q."""
        q = np.asarray(q, float)
        if q.shape != (self.kin.dof,) or not np.all(np.isfinite(q)):
            raise SafetyInputError(f"joint positions: expected {self.kin.dof} finite values, "
                                   f"got {q.tolist()}")
        T = self.kin.body_transforms(q)
        return self.kin.points(T, self.body, self.a), self.kin.points(T, self.body, self.b), self.r

    def separation(self, q, dq, person_capsules):
        """S between the arm at q and the person's capsules, per arm capsule and overall, and
        each capsule's directed speed v_r toward the person (ISO/TS 15066 5.5.4: the robot's
        speed in the direction of the operator): the velocity of its closest point projected
        on the line to the person, not below 0, plus the capsule's radius times its angular
        speed (its surface may turn toward the person whatever its axis does)."""
        if not person_capsules:
            return Separation(float("inf"), None, None, "", "", 0.0)
        A, B, R = self.capsules(q)
        dq = np.asarray(dq, float)
        if dq.shape != (self.kin.dof,) or not np.all(np.isfinite(dq)):
            raise SafetyInputError(f"joint velocities: expected {self.kin.dof} finite values, "
                                   f"got {dq.tolist()}")
        PA = np.array([c.a for c in person_capsules], float)
        PB = np.array([c.b for c in person_capsules], float)
        PR = np.array([c.radius for c in person_capsules], float)
        if not (np.all(np.isfinite(PA)) and np.all(np.isfinite(PB)) and np.all(np.isfinite(PR))):
            bad = [c.name for c in person_capsules
                   if not (np.all(np.isfinite(c.a)) and np.all(np.isfinite(c.b)))]
            raise SafetyInputError(f"person capsules: NaN or infinite points in {bad}")
        d, ca, cp = segment_distance(A[:, None], B[:, None], PA[None], PB[None], points=True)
        gap = d - R[:, None] - PR[None]
        rows = np.arange(len(R))
        j = np.argmin(gap, axis=1)                          # each arm capsule's nearest part
        gaps, dist = gap[rows, j], d[rows, j]
        a_axis, p_axis = ca[rows, j], cp[rows, j]
        u = (p_axis - a_axis) / np.maximum(dist, 1e-12)[:, None]   # arm -> person
        T = self.kin.body_transforms(np.asarray(q, float))
        J = self.kin.point_jacobians(T, self.body, a_axis)           # (P, 3, dof)
        v = J @ dq                                                     # (P, 3)
        axes, _ = self.kin.joint_frames(T)
        moved = np.arange(self.kin.dof)[None, :] < np.asarray(self.body)[:, None]
        w = np.linalg.norm(np.einsum("pk,kx->px", moved * dq, axes), axis=1)   # (P,) rad/s
        speeds = np.maximum(0.0, np.einsum("px,px->p", v, u)) + w * R
        arm_pts = a_axis + u * R[:, None]
        person_pts = p_axis - u * PR[j][:, None]
        parts = [person_capsules[k].name for k in j]
        i = int(np.argmin(gaps))
        return Separation(float(gaps[i]), arm_pts[i], person_pts[i], self.links[i], parts[i],
                          float(speeds[i]), gaps, speeds, arm_pts, person_pts, parts,
                          list(self.links))
