"""Parameters (one dataclass, validated, MoveIt's renamed key) and bi_msgs conversions."""
import math

import numpy as np
import pytest
import yaml
from bi_msgs.msg import CollisionBox, Sphere, VirtualObstacle
from bi_msgs.srv import PlanTrajectoryRequest, PlanTrajectoryResponse

from chomp_lite import ros_conversions as rc
from chomp_lite.failures import PlanFailure
from chomp_lite.kinematics import UR5_JOINTS
from chomp_lite.node_params import load_node_params
from chomp_lite.parameters import ChompParameters


def test_defaults_validate_and_shipped_yaml_loads(tmp_path):
    ChompParameters().validate()
    import os
    path = os.path.join(os.path.dirname(__file__), "..", "config", "chomp_planning.yaml")
    with open(path) as f:
        cfg, params, notes = load_node_params(yaml.safe_load(f))
    assert notes == []
    assert params.min_clearance == 0.03 and cfg["base_frame"] == "base_link"


def test_renamed_key_warns_and_is_used():
    with pytest.warns(UserWarning, match="collision_clearence.*renamed"):
        p, notes = ChompParameters.from_params({"collision_clearence": 0.09})
    assert p.collision_clearance == 0.09 and len(notes) == 1


def test_unknown_key_warns():
    with pytest.warns(UserWarning, match="unknown chomp parameter 'learnign_rate'"):
        ChompParameters.from_params({"learnign_rate": 0.1})


@pytest.mark.parametrize("key,value,match", [
    ("learning_rate", -1.0, "learning_rate.*> 0"),
    ("num_waypoints", 1, "num_waypoints"),
    ("trajectory_initialization_method", "fillTrajectory", "one of"),
    ("enable_failure_recovery", "yes", "true or false"),
    ("min_clearance", float("nan"), "finite"),
    ("collision_clearance", 0.02, "exceed min_clearance"),
    ("portfolio_order", "random", "one of"),
    ("portfolio_best_of", 0, ">= 1"),
    ("straight_budget", -1, ">= 0"),
    ("straight_horizon", -1.0, ">= 0"),
    ("max_obstacle_spheres", 0, ">= 1"),
    ("max_extra_boxes", 0, ">= 1"),
])
def test_bad_values_name_the_key(key, value, match):
    with pytest.raises(ValueError, match=match):
        ChompParameters.from_params({key: value})


def test_node_param_errors():
    with pytest.raises(ValueError, match="replan_lookahead"):
        load_node_params({"replan_lookahead": -1})


def sphere(x, y, z, r):
    s = Sphere()
    s.center.x, s.center.y, s.center.z, s.radius = x, y, z, r
    return s


def test_request_conversion_reorders_joints_and_reads_obstacles():
    req = PlanTrajectoryRequest()
    order = list(reversed(UR5_JOINTS))
    req.joint_names = order
    req.start = [float(i) for i in range(6)]             # in reversed order
    req.goal = [0.0] * 6
    ob = VirtualObstacle()
    ob.header.frame_id = "base_link"
    ob.kind = VirtualObstacle.KIND_ELLIPSOID
    ob.spheres = [sphere(0.5, 0.1, 0.2, 0.05)]
    req.obstacles = [ob]
    b = CollisionBox()
    b.name = "crate"
    b.pose.position.x, b.pose.orientation.z, b.pose.orientation.w = 0.4, math.sin(0.25), math.cos(0.25)
    b.size.x, b.size.y, b.size.z = 0.1, 0.2, 0.3
    req.boxes = [b]
    args = rc.plan_request(req, UR5_JOINTS)
    np.testing.assert_allclose(args["start"], [5, 4, 3, 2, 1, 0])
    assert args["spheres"][0].radius == 0.05 and args["spheres"][0].group == "person"
    R = args["boxes"][0].rotation                         # 0.5 rad about z, from (x, y, z, w)
    np.testing.assert_allclose(R[:2, :2], [[math.cos(0.5), -math.sin(0.5)], [math.sin(0.5), math.cos(0.5)]], atol=1e-12)
    assert args["boxes"][0].name == "crate" and args["time_limit"] is None


@pytest.mark.parametrize("mutate,match", [
    (lambda r: r.obstacles.append(VirtualObstacle(kind=1)), "empty sphere list"),
    (lambda r: r.obstacles.append(VirtualObstacle(kind=2, spheres=[sphere(0, 0, 0, -1)])), "radius"),
    (lambda r: r.obstacles.append(VirtualObstacle(kind=7)), "kind = 7"),
    (lambda r: setattr(r, "joint_names", ["x"] * 6), "permutation"),
    (lambda r: r.boxes.append(CollisionBox()), "size"),
    (lambda r: setattr(r, "max_planning_time", -1.0), "max_planning_time"),
])
def test_bad_requests_raise_naming_the_field(mutate, match):
    req = PlanTrajectoryRequest(start=[0.0] * 6, goal=[0.1] * 6)
    mutate(req)
    with pytest.raises(rc.RequestError, match=match):
        rc.plan_request(req, UR5_JOINTS)


def test_wrong_frame_and_bad_quaternion():
    ob = VirtualObstacle(kind=1, spheres=[sphere(0, 0, 0, 0.1)])
    ob.header.frame_id = "camera_color_optical_frame"
    with pytest.raises(rc.RequestError, match="frame_id"):
        rc.obstacle_spheres([ob], "base_link")
    with pytest.raises(rc.RequestError, match="norm"):
        rc.quaternion_xyzw_to_matrix([0, 0, 0, 0])
    with pytest.raises(rc.RequestError, match="norm"):
        rc.quaternion_xyzw_to_matrix([0, 0, 0, 2.0])
    with pytest.raises(rc.RequestError, match="quaternion"):
        rc.quaternion_xyzw_to_matrix([0, 0, np.nan, 1.0])
    ob.header.frame_id = "base_link"
    ob.kind = VirtualObstacle.KIND_NONE
    ob.spheres = []
    assert rc.obstacle_spheres([ob], "base_link") == []    # no person: nothing to avoid


def test_service_codes_are_the_library_codes():
    # every PlanFailure is a constant of the response, with the same value, and nothing else is
    consts = {k: v for k, v in vars(PlanTrajectoryResponse).items() if k.isupper() and isinstance(v, int)}
    assert consts == {f.name: int(f) for f in PlanFailure}


def test_fill_response_carries_the_code():
    from chomp_lite.planner import PlanResult
    resp = rc.fill_response(PlanTrajectoryResponse(), PlanResult(False, "start in collision: x",
                                                                 code=PlanFailure.START_IN_COLLISION_PERSON))
    assert resp.code == PlanTrajectoryResponse.START_IN_COLLISION_PERSON and not resp.success
