"""The executive node's private parameters (loaded by bi_conversions.params.load)."""
from dataclasses import dataclass

from bi_conversions.params import param


@dataclass
class ExecutiveParams:
    planner_service: str = param("/plan_trajectory")   # bi_msgs/PlanTrajectory
    planning_time: float = param(1.5, min=0.0)         # s, time limit of each plan
    retry_period: float = param(0.25, min=0.01)        # s between retries of a failed plan
    tick_rate: float = param(50.0, min=1.0)            # Hz: motion ends, retries, orphans
    joint_timeout: float = param(1.0, min=0.01)        # s: older joint states hold the robot
    # s without a /camera_host/heartbeat before the link counts as lost: the arm holds, the
    # state machine starts over when it returns (hrc_demo.link.LinkWatch); 0 = not watched
    link_timeout: float = param(0.0, min=0.0)
    # s: camera stamps further than this from this host's clock are logged as a clock offset
    clock_tolerance: float = param(0.1, min=0.001)
    # the arm's interface: "sim" (the simulator's sim/command and sim/status) or
    # "trajectory_controller" (ros_control's joint_trajectory_controller conventions)
    robot_interface: str = param("sim", choices=("sim", "trajectory_controller"))
