"""The demo's world in pybullet DIRECT mode: the UR5, the table, the bowl, the objects, the person.

- The UR5 comes from src/ur5_description/urdf/ur5.urdf with a fixed base; every movable joint
  (the six arm joints and the two fingers) is position-controlled every step, so nothing sags.
- A grasp attaches the object nearest the tool centre point (link `tcp`) with a fixed constraint
  when the tcp is within `grasp_tolerance` of the object's grasp point; the gripper's own links do
  not collide with the graspable objects (finger contacts are not simulated, the constraint is
  the grasp). A release removes the constraint and the object falls; it counts as delivered when
  it rests at the drop location (in the bowl or set down beside it, see in_bowl).
- The person is a set of kinematic capsules (bi_person.body) that never push anything (their
  collision mask is empty); robot-person contact and clearance are measured with pybullet's own
  getClosestPoints between the robot (and the object in its gripper) and every capsule: a
  contact is a pair of closest points at distance <= 0. When the person's hand arrives at an
  object (wrist or knuckles within `person_pick_radius` of its box, 8 cm as task_node's
  "grasped") the person takes it: it follows the hand and
  leaves the scene with the person.
"""
from dataclasses import dataclass, field
import pathlib

import numpy as np
import pybullet as pb
from bi_geometry import quaternion_xyzw_z_onto

from bi_robot.joints import UR5_JOINT_NAMES as ARM_JOINTS
from bi_robot.trajectory import TrajectoryFollower

from bi_person.body import PersonModel
from hrc_sim.speed_scaling import SpeedScaling

FINGER_JOINTS = ("gripper_left_finger_joint", "gripper_right_finger_joint")
FINGER_OPEN = 0.055
GRIPPER_LINKS = ("gripper_base_link", "gripper_left_finger_link", "gripper_right_finger_link",
                 "tcp", "tool0", "flange")
FAR_AWAY = np.array([0.0, 0.0, -10.0])   # where absent bodies are parked (below the floor)
# the person's capsule lengths are rounded up to this: pybullet keeps a shape after its body is
# removed (and some of the body too), so rebuilding a capsule per length seen grew the simulator
# by ~0.45 MB/s under a 1 kHz keypoints stream; with the lengths binned, one body per capsule
# and bin is made once, parked away when not in use and reused
CAPSULE_LENGTH_BIN_M = 0.01


def default_urdf_path():
    here = pathlib.Path(__file__).resolve()
    for parent in here.parents:
        cand = parent / "src" / "ur5_description" / "urdf" / "ur5.urdf"
        if cand.is_file():
            return cand
    try:
        import rospkg
        return pathlib.Path(rospkg.RosPack().get_path("ur5_description")) / "urdf" / "ur5.urdf"
    except Exception as exc:  # noqa: BLE001 - report where we looked
        raise FileNotFoundError("ur5_description/urdf/ur5.urdf not found above "
                                f"{here} nor through rospkg ({exc})") from exc


@dataclass
class BoxSpec:
    name: str
    center: np.ndarray         # base frame, m
    size: np.ndarray           # full extents, m
    color: tuple = (0.6, 0.6, 0.6, 1.0)
    mass: float = 0.0


@dataclass
class Layout:
    """Where things are (base_link frame): a table top, objects on it, the bowl."""
    table: BoxSpec
    objects: list               # BoxSpec with mass > 0
    bowl_center: np.ndarray     # centre of the bowl's floor (its bottom face), m
    bowl_size: np.ndarray       # outer extents (sx, sy, height), m
    bowl_wall: float = 0.01

    def object(self, name):
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(f"no object {name!r} in the layout (have {[o.name for o in self.objects]})")


@dataclass
class Clearance:
    min_distance: float                       # m; inf when no person
    contacts: list = field(default_factory=list)   # (robot part, person part, distance <= 0)
    closest: tuple = ("", "")                 # (robot part, person part) of the minimum


class Simulator:
    def __init__(self, layout: Layout, urdf_path=None, time_step=1.0 / 240.0,
                 grasp_tolerance=0.04, person_pick_radius=0.08, person_hand="right",
                 max_clearance_query=1.0, joint_force_scale=4.0, drop_zone_margin=(0.28, 0.06)):
        self.layout = layout
        self.dt = float(time_step)
        self.grasp_tolerance = float(grasp_tolerance)
        self.person_pick_radius = float(person_pick_radius)
        self.max_query = float(max_clearance_query)
        self.drop_zone_margin = tuple(drop_zone_margin)
        self.cid = pb.connect(pb.DIRECT)
        c = self.cid
        pb.setGravity(0, 0, -9.81, physicsClientId=c)
        pb.setTimeStep(self.dt, physicsClientId=c)
        urdf = str(urdf_path or default_urdf_path())
        self.robot = pb.loadURDF(urdf, [0, 0, 0], [0, 0, 0, 1], useFixedBase=True,
                                 physicsClientId=c)
        self._joint_index, self._link_index, limits, forces = {}, {}, {}, {}
        for j in range(pb.getNumJoints(self.robot, physicsClientId=c)):
            info = pb.getJointInfo(self.robot, j, physicsClientId=c)
            name, link = info[1].decode(), info[12].decode()
            self._link_index[link] = j
            if info[2] != pb.JOINT_FIXED:
                self._joint_index[name] = j
                limits[name] = (info[8], info[9])
                forces[name] = info[10]
        missing = [n for n in ARM_JOINTS + FINGER_JOINTS if n not in self._joint_index]
        if missing or "tcp" not in self._link_index:
            raise ValueError(f"{urdf}: joints {missing} or link 'tcp' missing")
        self.joint_names = list(ARM_JOINTS)
        self.all_joint_names = list(ARM_JOINTS) + list(FINGER_JOINTS)
        self._arm = [self._joint_index[n] for n in ARM_JOINTS]
        self._fingers = [self._joint_index[n] for n in FINGER_JOINTS]
        self._all = self._arm + self._fingers
        self.limits = np.array([limits[n] for n in ARM_JOINTS])
        self._forces = [forces[n] * joint_force_scale for n in self.all_joint_names]
        self._tcp = self._link_index["tcp"]
        self._link_names = {i: n for n, i in self._link_index.items()}
        self._link_names[-1] = "base_link"
        self.follower = TrajectoryFollower(len(ARM_JOINTS))
        self.speed = SpeedScaling()      # the monitor's speed scale (hrc_sim.speed_scaling)
        self._build_static()
        self._build_objects()
        self._build_person(person_hand)
        self.time = 0.0
        self.reset()

    # ------------------------------------------------------------------ building
    def _box(self, spec, mass):
        c = self.cid
        half = (np.asarray(spec.size) / 2).tolist()
        col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=c)
        vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=spec.color,
                                   physicsClientId=c)
        return pb.createMultiBody(mass, col, vis, list(spec.center), physicsClientId=c)

    def _build_static(self):
        c = self.cid
        self.table = self._box(self.layout.table, 0.0)
        sx, sy, h = (float(v) for v in self.layout.bowl_size)
        w = self.layout.bowl_wall
        parts = [((0, 0, w / 2), (sx / 2, sy / 2, w / 2)),
                 ((sx / 2 - w / 2, 0, h / 2), (w / 2, sy / 2, h / 2)),
                 ((-sx / 2 + w / 2, 0, h / 2), (w / 2, sy / 2, h / 2)),
                 ((0, sy / 2 - w / 2, h / 2), (sx / 2, w / 2, h / 2)),
                 ((0, -sy / 2 + w / 2, h / 2), (sx / 2, w / 2, h / 2))]
        col = pb.createCollisionShapeArray([pb.GEOM_BOX] * 5, halfExtents=[p[1] for p in parts],
                                           collisionFramePositions=[p[0] for p in parts],
                                           physicsClientId=c)
        vis = pb.createVisualShapeArray([pb.GEOM_BOX] * 5, halfExtents=[p[1] for p in parts],
                                        visualFramePositions=[p[0] for p in parts],
                                        rgbaColors=[(0.9, 0.9, 0.85, 1.0)] * 5,
                                        physicsClientId=c)
        self.bowl = pb.createMultiBody(0.0, col, vis, list(self.layout.bowl_center),
                                       physicsClientId=c)

    def _build_objects(self):
        self.objects = {}
        for spec in self.layout.objects:
            body = self._box(spec, spec.mass if spec.mass > 0 else 0.2)
            pb.changeDynamics(body, -1, lateralFriction=0.8, physicsClientId=self.cid)
            for link in GRIPPER_LINKS:
                if link in self._link_index:
                    pb.setCollisionFilterPair(self.robot, body, self._link_index[link], -1, 0,
                                              physicsClientId=self.cid)
            self.objects[spec.name] = body

    def _build_person(self, hand):
        self.person_model = PersonModel(hand)
        self._capsules = {}
        self._capsule_bodies = {}       # (capsule, length bin) -> pybullet body
        for name, r, length in (("head", 0.10, 0.18), ("upper_arm", 0.05, 0.30),
                                ("forearm", 0.04, 0.28), ("hand", 0.035, 0.08)):
            # unit-length shapes are not possible in pybullet; the capsule's body is swapped
            # when its length moves to another 1 cm bin (the person's segments are rigid anyway)
            self._capsules[name] = self._capsule(name, r, length)
        self.person_present = False

    @staticmethod
    def _length_bin(length):
        """The capsule length bin of a segment: rounded up (a capsule never shorter than it)."""
        return max(1, int(np.ceil(length / CAPSULE_LENGTH_BIN_M - 1e-9)))

    def _capsule(self, name, radius, length):
        """The body of capsule `name` at `length`'s bin (made the first time, parked at FAR_AWAY)."""
        c = self.cid
        b = self._length_bin(length)
        body = self._capsule_bodies.get((name, b))
        if body is None:
            L = b * CAPSULE_LENGTH_BIN_M
            col = pb.createCollisionShape(pb.GEOM_CAPSULE, radius=radius, height=L, physicsClientId=c)
            vis = pb.createVisualShape(pb.GEOM_CAPSULE, radius=radius, length=L,
                                       rgbaColor=(0.95, 0.75, 0.6, 1.0), physicsClientId=c)
            body = pb.createMultiBody(0.0, col, vis, FAR_AWAY.tolist(), physicsClientId=c)
            pb.setCollisionFilterGroupMask(body, -1, 0, 0, physicsClientId=c)
            self._capsule_bodies[(name, b)] = body
        return {"body": body, "radius": radius, "bin": b, "length": b * CAPSULE_LENGTH_BIN_M}

    # ------------------------------------------------------------------ state
    def reset(self, q=None):
        """Objects back to their layout poses, robot at q (default: all zeros but a safe home),
        gripper open and empty, the person gone, time 0."""
        c = self.cid
        q = np.zeros(6) if q is None else np.asarray(q, dtype=float)
        for i, j in enumerate(self._arm):
            pb.resetJointState(self.robot, j, q[i], 0.0, physicsClientId=c)
        for j in self._fingers:
            pb.resetJointState(self.robot, j, FINGER_OPEN, 0.0, physicsClientId=c)
        if getattr(self, "_grasp_cid", None) is not None:     # (none before the first reset)
            # a reset while holding: without this the object stayed welded to the tcp (the
            # gripper said empty, the next grasp anywhere returned it)
            pb.removeConstraint(self._grasp_cid, physicsClientId=c)
        self._grasp_cid = None
        self.gripper_object = ""
        self.person_object = ""
        self.moved_by_robot = []
        self.moved_by_person = []
        self._released = []
        self._person_holding_offset = None
        for spec in self.layout.objects:
            body = self.objects[spec.name]
            # undo a pick (collisions off), a park (mass 0) and a release (arm ignored)
            pb.changeDynamics(body, -1, mass=spec.mass if spec.mass > 0 else 0.2,
                              physicsClientId=c)
            pb.setCollisionFilterGroupMask(body, -1, 1, -1, physicsClientId=c)
            for link in range(-1, pb.getNumJoints(self.robot, physicsClientId=c)):
                enable = 0 if self._link_names.get(link) in GRIPPER_LINKS else 1
                pb.setCollisionFilterPair(self.robot, body, link, -1, enable, physicsClientId=c)
            pb.resetBasePositionAndOrientation(body, list(spec.center), [0, 0, 0, 1],
                                               physicsClientId=c)
            pb.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=c)
        self.set_person(None)
        self.person_model.reset()
        self.follower.hold(q)
        self._finger_target = FINGER_OPEN
        self.time = 0.0
        self.speed.reset()

    def joint_positions(self, include_fingers=False):
        idx = self._all if include_fingers else self._arm
        return np.array([s[0] for s in pb.getJointStates(self.robot, idx, physicsClientId=self.cid)])

    def joint_velocities(self, include_fingers=False):
        idx = self._all if include_fingers else self._arm
        return np.array([s[1] for s in pb.getJointStates(self.robot, idx, physicsClientId=self.cid)])

    def tcp_pose(self):
        s = pb.getLinkState(self.robot, self._tcp, computeForwardKinematics=True,
                            physicsClientId=self.cid)
        return np.array(s[4]), np.array(s[5])

    def object_position(self, name):
        return np.array(pb.getBasePositionAndOrientation(self.objects[name],
                                                         physicsClientId=self.cid)[0])

    def grasp_point(self, name):
        """Where the tcp must be to grasp `name`: on its vertical axis, 3 cm below its top
        (or at its centre when it is shorter than 6 cm)."""
        spec = self.layout.object(name)
        top = self.object_position(name)[2] + spec.size[2] / 2
        return np.array([*self.object_position(name)[:2], top - min(0.03, spec.size[2] / 2)])

    # ------------------------------------------------------------------ commands
    def follow(self, path):
        """Start following a JointPath now (replaces the current trajectory)."""
        k = self.speed.scale     # the follower's clock is the (speed-scaled) trajectory time
        dq = self.joint_velocities() / k if k > 0.05 else np.zeros(6)
        self.follower.start(path, self.speed.clock, self.joint_positions(), dq)

    def trajectory_done(self):
        return self.follower.done(self.speed.clock)

    def trajectory_elapsed(self):
        """Trajectory time since the current path started (s; 0 when none)."""
        return self.speed.clock - self.follower._t0 if self.follower.active else 0.0

    def hold(self):
        self.follower.hold(self.joint_positions())

    def grasp(self, name=None):
        """Attach `name` (or the nearest object) when the tcp is at its grasp point.
        Returns the object's name, or "" when nothing is in reach."""
        if self.gripper_object:
            return self.gripper_object
        tcp, tcp_q = self.tcp_pose()
        best, best_d = "", self.grasp_tolerance
        for n in ([name] if name else self.objects):
            if n == self.person_object or n in self.moved_by_person:
                continue
            d = float(np.linalg.norm(self.grasp_point(n) - tcp))
            if d <= best_d:
                best, best_d = n, d
        if not best:
            return ""
        c = self.cid
        body = self.objects[best]
        obj_p, obj_q = pb.getBasePositionAndOrientation(body, physicsClientId=c)
        inv_p, inv_q = pb.invertTransform(tcp, tcp_q)
        rel_p, rel_q = pb.multiplyTransforms(inv_p, inv_q, obj_p, obj_q)
        self._grasp_cid = pb.createConstraint(self.robot, self._tcp, body, -1, pb.JOINT_FIXED,
                                              [0, 0, 0], rel_p, [0, 0, 0], rel_q, [0, 0, 0, 1],
                                              physicsClientId=c)
        pb.changeConstraint(self._grasp_cid, maxForce=200, physicsClientId=c)
        for link in range(-1, pb.getNumJoints(self.robot, physicsClientId=c)):
            pb.setCollisionFilterPair(self.robot, body, link, -1, 0, physicsClientId=c)
        self.gripper_object = best
        half_width = 0.5 * float(min(self.layout.object(best).size[:2]))
        self._finger_target = min(FINGER_OPEN, max(0.0, half_width - 0.006))
        return best

    def release(self):
        """Open the gripper; the object falls. Returns its name ("" when empty)."""
        if not self.gripper_object:
            self._finger_target = FINGER_OPEN
            return ""
        c = self.cid
        name = self.gripper_object
        pb.removeConstraint(self._grasp_cid, physicsClientId=c)
        self._grasp_cid = None
        self.gripper_object = ""
        self._finger_target = FINGER_OPEN
        # the released object keeps ignoring the arm: the arm may still overlap it as it falls
        # (a collision switched back on inside a penetration throws the object away)
        self._released.append(name)
        return name

    # ------------------------------------------------------------------ person
    def set_person(self, points_base, target=None):
        """Move the person's capsules to keypoints given in the base frame (dict name ->
        xyz; None/NaN entries unobserved). None: the person left the scene (they take what
        they hold with them). `target`: the object the simulated person is reaching for (the
        replay's ground truth); only that one is picked up when the hand arrives; "": the
        person is not reaching for anything (nothing is picked); None: whichever object the
        hand arrives at."""
        c = self.cid
        caps = None if points_base is None else self.person_model.update(points_base)
        if caps is None:
            if points_base is None:
                if self.person_object:
                    self._park(self.person_object)
                    self.person_object = ""
                self.person_model.reset()
            for cap in self._capsules.values():
                pb.resetBasePositionAndOrientation(cap["body"], FAR_AWAY.tolist(), [0, 0, 0, 1],
                                                   physicsClientId=c)
            self.person_present = False
            return
        self.person_present = True
        for cap in caps:
            slot = self._capsules[cap.name]
            length = float(np.linalg.norm(cap.b - cap.a))
            if self._length_bin(length) != slot["bin"]:
                pb.resetBasePositionAndOrientation(slot["body"], FAR_AWAY.tolist(), [0, 0, 0, 1],
                                                   physicsClientId=c)
                slot.update(self._capsule(cap.name, cap.radius, length))
            pb.resetBasePositionAndOrientation(slot["body"], ((cap.a + cap.b) / 2).tolist(),
                                               quaternion_xyzw_z_onto(cap.b - cap.a), physicsClientId=c)
        self._person_hand_point = caps[-1].b
        self._update_person_object(target)

    def _update_person_object(self, target=None):
        c = self.cid
        hand = self._person_hand_point
        wrist = self.person_model.wrist
        if not self.person_object and target != "":
            for name, body in self.objects.items():
                if name == self.gripper_object or name in self.moved_by_person or \
                        (target is not None and name != target):
                    continue
                spec = self.layout.object(name)
                p = self.object_position(name)
                # distance from the hand (wrist or knuckles, the nearer) to the object's box
                d = min(np.linalg.norm(np.maximum(np.abs(x - p) - spec.size / 2, 0.0))
                        for x in (hand, wrist))
                if d <= self.person_pick_radius:
                    self.person_object = name
                    self.moved_by_person.append(name)
                    if name in self.moved_by_robot:
                        self.moved_by_robot.remove(name)
                    self._person_holding_offset = p - hand
                    pb.setCollisionFilterGroupMask(body, -1, 0, 0, physicsClientId=c)
                    break
        if self.person_object:
            body = self.objects[self.person_object]
            pb.resetBasePositionAndOrientation(body, (hand + self._person_holding_offset).tolist(),
                                               [0, 0, 0, 1], physicsClientId=c)
            pb.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=c)

    def _park(self, name):
        body = self.objects[name]
        k = list(self.objects).index(name)
        pb.resetBasePositionAndOrientation(body, [-2.0, 0.3 * k, 0.1], [0, 0, 0, 1],
                                           physicsClientId=self.cid)
        pb.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.cid)
        pb.changeDynamics(body, -1, mass=0.0, physicsClientId=self.cid)

    # ------------------------------------------------------------------ stepping
    def step(self, n=1):
        c = self.cid
        for _ in range(n):
            q_des, dq_des = self.follower.setpoint(self.speed.clock)
            if q_des is None:
                q_des, dq_des = self.joint_positions(), np.zeros(6)
            k = self.speed.advance(self.dt, dq_des)
            dq_des = dq_des * k
            targets = list(q_des) + [self._finger_target] * 2
            vels = list(dq_des) + [0.0, 0.0]
            pb.setJointMotorControlArray(self.robot, self._all, pb.POSITION_CONTROL,
                                         targetPositions=targets, targetVelocities=vels,
                                         forces=self._forces,
                                         positionGains=[0.6] * 6 + [0.2] * 2,
                                         velocityGains=[1.0] * 8, physicsClientId=c)
            pb.stepSimulation(physicsClientId=c)
            self.time += self.dt
        self._update_bowl()

    def _update_bowl(self):
        for name in list(self._released):
            if name in self.in_bowl():
                self._released.remove(name)
                if name not in self.moved_by_robot:
                    self.moved_by_robot.append(name)

    def in_bowl(self):
        """Objects resting at the drop location: in the bowl, or set down beside it (the
        bowl's footprint grown by `drop_zone_margin` in x and y: the bowl is 16 cm wide and
        holds one of the three objects), and slow."""
        cx, cy, cz = self.layout.bowl_center
        sx, sy, h = self.layout.bowl_size
        mx, my = self.drop_zone_margin
        out = []
        for name, body in self.objects.items():
            if name == self.gripper_object or name == self.person_object:
                continue
            p = self.object_position(name)
            v = np.linalg.norm(pb.getBaseVelocity(body, physicsClientId=self.cid)[0])
            if (abs(p[0] - cx) < sx / 2 + mx and abs(p[1] - cy) < sy / 2 + my
                    and cz - 0.01 < p[2] < cz + h + self.layout.object(name).size[2] / 2 + 0.03
                    and v < 0.05):
                out.append(name)
        return out

    def clearance(self):
        """Robot(+held object)-person distance now, from pybullet's getClosestPoints."""
        if not self.person_present:
            return Clearance(float("inf"))
        c = self.cid
        best = Clearance(float("inf"))
        robot_parts = [(self.robot, None)]
        if self.gripper_object:
            robot_parts.append((self.objects[self.gripper_object], "object:" + self.gripper_object))
        for cap_name, cap in self._capsules.items():
            for body, label in robot_parts:
                for pt in pb.getClosestPoints(body, cap["body"], self.max_query, physicsClientId=c):
                    d = float(pt[8])
                    part = label or self._link_names.get(pt[3], str(pt[3]))
                    if d < best.min_distance:
                        best.min_distance, best.closest = d, (part, cap_name)
                    if d <= 0.0:
                        best.contacts.append((part, cap_name, d))
        return best

    # ------------------------------------------------------------------ images
    def camera_image(self, width=480, height=360, eye=(1.6, -1.4, 1.3), target=(0.45, 0.0, 0.1)):
        """RGB image (H, W, 3 uint8) from pybullet's TinyRenderer (no GL needed)."""
        c = self.cid
        view = pb.computeViewMatrix(list(eye), list(target), [0, 0, 1], physicsClientId=c)
        proj = pb.computeProjectionMatrixFOV(50, width / height, 0.05, 6.0, physicsClientId=c)
        _, _, rgba, _, _ = pb.getCameraImage(width, height, view, proj,
                                             renderer=pb.ER_TINY_RENDERER, physicsClientId=c)
        return np.reshape(np.asarray(rgba, dtype=np.uint8), (height, width, 4))[:, :, :3]

    def close(self):
        if self.cid is not None and pb.isConnected(self.cid):
            pb.disconnect(self.cid)
        self.cid = None

