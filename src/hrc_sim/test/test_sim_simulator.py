"""hrc_sim's simulator on real pybullet (DIRECT): tracking, grasp, release, person, contacts."""
import numpy as np
import pytest

import bi_tabletop as tt
from bi_robot.ik import TopDownIK
from hrc_sim.layout import demo_layout
from hrc_sim.simulator import Simulator
from bi_robot.trajectory import JointPath

HOME = np.array(tt.HOME_Q)


@pytest.fixture(scope="module")
def sim():
    s = Simulator(demo_layout())
    yield s
    s.close()


@pytest.fixture(scope="module")
def ik():
    return TopDownIK(rest=tt.HOME_Q)


def move(sim, q, duration=2.0, settle=0.3):
    sim.follow(JointPath.from_arrays([duration], [q]))
    sim.step(int((duration + settle) / sim.dt))


def test_holds_position_without_sagging(sim):
    sim.reset(HOME)
    sim.step(480)
    assert np.abs(sim.joint_positions() - HOME).max() < 1e-3


def test_tracks_a_trajectory_with_position_control(sim):
    sim.reset(HOME)
    goal = HOME + np.array([0.6, 0.3, -0.4, 0.3, 0.2, 0.8])
    path = JointPath.from_arrays([1.0, 2.5], [HOME + 0.5 * (goal - HOME), goal])
    sim.follow(path)
    worst = 0.0
    for _ in range(int(2.5 / sim.dt)):
        sim.step()
        q_des, _ = sim.follower.setpoint(sim.time)
        worst = max(worst, float(np.abs(sim.joint_positions() - q_des).max()))
    sim.step(120)
    assert worst < 0.02                      # rad, while moving
    assert np.abs(sim.joint_positions() - goal).max() < 1e-3


def test_grasp_attaches_only_at_the_object_and_release_drops_in_the_bowl(sim, ik):
    sim.reset(HOME)
    g = sim.grasp_point("cereal")     # nearest the bowl: nothing else lies on the way
    q_pre, q_grasp = ik.solve(g + [0, 0, 0.12], seed=HOME), None
    q_grasp = ik.solve(g, seed=q_pre)
    move(sim, q_pre)
    assert sim.grasp("cereal") == ""         # 12 cm above: out of reach, nothing attached
    move(sim, q_grasp, 1.0)
    assert sim.grasp("milk") == ""           # not the object at the gripper
    assert sim.grasp("cereal") == "cereal"
    assert sim.gripper_object == "cereal"
    bowl = np.array(tt.BOWL_POSITION)
    top = bowl[2] + tt.BOWL_SIZE[2] / 2
    q_up = ik.solve(g + [0, 0, 0.10], seed=q_grasp)
    q_drop = ik.solve([bowl[0], bowl[1], top + tt.OBJECT_SIZES["cereal"][2] + 0.02], seed=HOME)
    move(sim, q_up, 1.0)
    z_lifted = sim.object_position("cereal")[2]
    assert z_lifted > tt.OBJECT_POSITIONS["cereal"][2] + 0.08   # the object came along
    move(sim, q_drop, 2.5)
    assert "cereal" not in sim.in_bowl()      # still in the gripper
    assert sim.release() == "cereal"
    sim.step(480)
    p = sim.object_position("cereal")
    assert np.linalg.norm(p[:2] - bowl[:2]) < 0.05      # fell straight down onto the bowl
    assert sim.in_bowl() == ["cereal"]
    assert sim.moved_by_robot == ["cereal"]



def test_a_reset_while_holding_lets_the_object_go(sim, ik):
    """The episode may reset the simulator while the arm holds an object (the two-host demo's
    robot host starts the task before the episode): the object must stay at its layout pose
    and not come along with the arm, nor be what the next grasp elsewhere returns."""
    sim.reset(HOME)
    g = sim.grasp_point("cereal")
    q_grasp = ik.solve(g, seed=ik.solve(g + [0, 0, 0.12], seed=HOME))
    move(sim, q_grasp, 1.5)
    assert sim.grasp("cereal") == "cereal"
    sim.reset(HOME)
    assert sim.gripper_object == ""
    start = np.array(sim.object_position("cereal"))
    q_milk = ik.solve(sim.grasp_point("milk") + [0, 0, 0.12], seed=HOME)
    move(sim, q_milk, 1.5)
    assert np.linalg.norm(np.array(sim.object_position("cereal")) - start) < 0.02
    assert sim.grasp() == ""                 # above the milk: nothing in reach, no cereal

def body_points(wrist, toward=(0.0, 0.0, 0.0)):
    """Keypoints of a person at the far end of the table, wrist where given."""
    nose = np.array([1.05, -0.05, 0.45])
    return {"nose": nose, "left_eye": nose + [0.02, -0.04, 0.04], "right_eye": nose + [0.02, 0.04, 0.04],
            "chin": nose - [0, 0, 0.08], "wrist": np.asarray(wrist, float),
            "index_mcp": np.asarray(wrist, float) + [-0.07, 0.02, 0.0],
            "pinky_mcp": np.asarray(wrist, float) + [-0.06, -0.03, 0.0]}


def test_clearance_and_contacts_come_from_pybullet(sim, ik):
    sim.reset(HOME)
    sim.step(10)
    assert sim.clearance().min_distance == float("inf")      # nobody there
    tcp, _ = sim.tcp_pose()
    far = tcp + [0.45, 0.0, 0.0]
    sim.set_person(body_points(far), target="")
    c = sim.clearance()
    assert 0.1 < c.min_distance < 0.5 and not c.contacts
    sim.set_person(body_points(tcp + [0.01, 0.0, 0.0]), target="")   # the hand on the gripper
    c = sim.clearance()
    assert c.min_distance <= 0.0 and c.contacts
    assert any(part == "hand" for _, part, _ in c.contacts)
    # the person's capsules never push the robot (collision mask empty): the arm stays put
    q = sim.joint_positions()
    sim.step(120)
    assert np.abs(sim.joint_positions() - q).max() < 1e-3
    sim.set_person(None)
    assert not sim.person_present and sim.clearance().min_distance == float("inf")


def test_person_picks_only_the_object_they_reach_for_and_leaves_with_it(sim):
    sim.reset(HOME)
    banana = np.array(tt.OBJECT_POSITIONS["banana"])
    sim.set_person(body_points(banana + [0.0, 0.0, 0.05]), target="milk")
    assert sim.person_object == ""            # hand at the banana, but reaching for the milk
    sim.set_person(body_points(banana + [0.0, 0.0, 0.05]), target="banana")
    assert sim.person_object == "banana"
    sim.set_person(body_points(banana + [0.2, 0.0, 0.15]), target="banana")
    assert np.linalg.norm(sim.object_position("banana") - banana) > 0.1   # carried away
    assert sim.grasp("banana") == ""          # the robot cannot take it from the person
    sim.set_person(None)
    assert sim.moved_by_person == ["banana"] and "banana" not in sim.in_bowl()
    sim.reset(HOME)                           # and reset brings it back, dynamic again
    sim.step(60)
    assert np.linalg.norm(sim.object_position("banana") - banana) < 1e-3


def test_camera_image_renders_the_scene_without_gl(sim):
    sim.reset(HOME)
    img = sim.camera_image(160, 120)
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    red = (img[:, :, 0] > 180) & (img[:, :, 1] < 80) & (img[:, :, 2] < 80)
    assert red.sum() > 5                      # the milk jug is drawn


def test_a_moving_person_makes_a_bounded_number_of_pybullet_shapes(sim):
    """pybullet keeps a shape (and some of a body) after the body goes: a capsule's body per
    1 cm length bin is made once and reused, however many keypoints frames arrive (a body and
    shapes per rebuild grew the simulator by ~0.45 MB/s under a 1 kHz stream). A fresh shape's
    id counts the shapes made."""
    import pybullet as pb
    rng = np.random.default_rng(0)
    tcp, _ = sim.tcp_pose()

    def next_shape_id():
        return pb.createCollisionShape(pb.GEOM_SPHERE, radius=0.01, physicsClientId=sim.cid)

    for _ in range(200):               # warm: every bin the stream below can reach
        sim.set_person(body_points(tcp + rng.uniform(-0.3, 0.3, 3) + [0.45, 0.0, 0.0]), target="")
    before, bodies = next_shape_id(), pb.getNumBodies(physicsClientId=sim.cid)
    for _ in range(2000):
        sim.set_person(body_points(tcp + rng.uniform(-0.3, 0.3, 3) + [0.45, 0.0, 0.0]), target="")
    assert next_shape_id() - before < 20            # a few bins not seen in the warm-up at most
    assert pb.getNumBodies(physicsClientId=sim.cid) - bodies < 10
    for cap in sim._capsules.values():             # the shown body is the capsule's current bin
        pos, _ = pb.getBasePositionAndOrientation(cap["body"], physicsClientId=sim.cid)
        assert pos[2] > -5.0 and cap["length"] >= 0.01
    sim.set_person(None)
