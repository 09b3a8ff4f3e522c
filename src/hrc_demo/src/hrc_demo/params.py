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
