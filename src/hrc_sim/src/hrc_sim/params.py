"""The simulator node's private parameters (loaded by bi_conversions.params.load)."""
from dataclasses import dataclass

from bi_conversions.params import param

from hrc_sim.layout import HOME


@dataclass
class SimParams:
    base_frame: str = param("base_link")
    rate: float = param(240.0, min=1.0)               # Hz, physics steps
    home: tuple = param(HOME, length=6, numbers=True)  # rad, the start and reset pose
    person_timeout: float = param(0.5, min=0.0)       # s without keypoints: the person left
    urdf: str = param("", allow_empty=True)           # "" = ur5_description's URDF
    publish_rate: float = param(125.0, min=1.0)       # Hz, /joint_states
    status_rate: float = param(30.0, min=1.0)         # Hz, sim/status and markers
    # s; > 0: the monitor is required, and no safety/speed_scale for this long means scale 0
    speed_scale_timeout: float = param(0.0, min=0.0)
