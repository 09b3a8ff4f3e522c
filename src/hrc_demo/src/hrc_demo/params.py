"""The private parameters of the hrc_demo nodes, one dataclass per node (loaded by
bi_conversions.params.load)."""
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
    # s between the preparing thread's turns (hrc_demo.prepared; a turn also at once on a new
    # task state or obstacle target), each planning what is stale through the planner service
    # (the next approach and the wait at home: two plans at most); 0 = nothing prepared. Every
    # 0.05 s kept the planner node busy during every approach, so a gentler pace
    prepare_period: float = param(0.25, min=0.0)


@dataclass
class EpisodeParams:
    """episode_node: plays the person's cases and writes the report."""
    out_dir: str = param("", allow_empty=True)     # report and images; "" = <workspace>/out/demo
    dataset: str = param("", allow_empty=True)     # mrl-1 dataset of the person; "" = the default one
    scenario: str = param("paper")                 # hrc_demo.scenario.scenario_cases names
    seed: int = param(0, min=0)                    # 0: the default trajectories; > 0: drawn from the test split
    repeats: int = param(1, min=1)                 # the scenario's cases this many times in turn
    case_timeout: float = param(60.0, above=0.0)   # s, a longer case is ended and noted in the report
    display: str = param("", allow_empty=True)     # X display of rviz screenshots; "" = /headless_display
    clock_offset: float = param(0.0)               # s added to the person's stamps (a clock-check test)


@dataclass
class LinkProbeParams:
    """link_probe: the camera host / robot host link seen from one side."""
    host: str = param("this")                      # a name for the report: camera | robot
    out: str = param("", allow_empty=True)         # JSON written every second; "" = none
    heartbeat_rate: float = param(0.0, min=0.0)    # Hz of /camera_host/heartbeat; 0 = none
    clock_offset: float = param(0.0)               # s added to the heartbeat's stamps
    watch_hold: bool = param(False)                # the robot host's probe: joint speed while the link is lost


@dataclass
class HeadlessRvizParams:
    """headless_rviz: rviz on its own Xvfb display."""
    config: str = param("", allow_empty=True)      # rviz config file
    size: str = param("1280x800")                  # WIDTHxHEIGHT of the virtual screen
    log: str = param("", allow_empty=True)         # rviz's output; "" = $ROS_HOME/log/headless_rviz_<display>_<pid>.log
