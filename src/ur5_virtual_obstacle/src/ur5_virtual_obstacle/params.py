"""obstacle_node's and task_node's own private parameters (bi_conversions.params.load); the
rest of each node's parameters are its library's: PolicyConfig (loaded the same way) and
TaskSequence's keyword arguments (validated by TaskSequence)."""
from dataclasses import dataclass

from bi_conversions.params import param


@dataclass
class ObstacleNodeParams:
    base_frame: str = param("base_link")
    wrist_keypoint: str = param("wrist")
    posterior_timeout: float = param(0.5, min=0.0)    # s, a posterior older than this is stale
    tf_timeout: float = param(0.1, min=0.0)           # s
    # s: keypoints stamped further than this from this host's clock are a clock offset
    # (logged; the wrist's expiry then counts on the camera's clock: bi_conversions.clock)
    clock_tolerance: float = param(0.1, min=0.001)


@dataclass
class TaskNodeParams:
    base_frame: str = param("base_link")
    wrist_keypoint: str = param("wrist")
    tf_timeout: float = param(0.1, min=0.0)           # s
