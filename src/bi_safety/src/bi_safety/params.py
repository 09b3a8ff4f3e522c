"""Every parameter of the speed and separation monitor, with its default and where it comes from.

One frozen dataclass, `SsmParams`, validated on construction (a wrong value raises ValueError
naming the field). The monitor node loads it from its private parameters with
`bi_conversions.params.load`, so a ROS parameter gets the same checks.

Sources of the defaults (facts are marked as such; the rest are this project's estimates and say
so):

- `human_speed` 1.6 m/s: ISO 13855:2010 (positioning of safeguards with respect to the approach
  speeds of parts of the human body), the walking speed used for approach toward a protective
  device; ISO/TS 15066:2016 clause 5.5.4 takes v_h from ISO 13855 when it is not measured. The
  tracked speed replaces it when the tracked speed is higher (`use_tracked_speed`).
- `stop_time_s` / `stop_distance_rad` / `stop_reference_speed`: Universal Robots, "UR5/CB3 User
  Manual" (version 3.4.5), Appendix A "Stopping Time and Stopping Distance", table A.1, stop
  category 0 (IEC 60204-1), measured at 100 % extension, 100 % speed (joint speed 183 deg/s)
  with the 5 kg maximum payload: joint 0 (base) 0.31 rad in 244 ms, joint 1 (shoulder) 0.70 rad
  in 530 ms, joint 2 (elbow) 0.22 rad in 164 ms. The manual gives no figures for the three wrist
  joints; they take the slowest of the three (the shoulder's deceleration), an assumption on the
  safe side.
- The stop model (this project's, not UR's): each joint decelerates at least at the rate the
  table implies (a_j = 183 deg/s / t_j), so a stop from joint speeds dq takes
  T_s = max_j |dq_j| / a_j, and the arm's points slow down linearly in that time: stopping
  distance S_s = `stop_distance_factor` * v_r * T_s with factor 0.5. The table's distances are
  0.40 to 0.42 of speed x time, below 0.5, so the model is on the safe side of the measured stops.
  The simulator's protective stop decelerates every joint at exactly a_j (hrc_sim.speed_scaling),
  so in simulation the stop the monitor assumes is the stop that happens.
- `reaction_time` 0.1 s (estimate): one camera frame at 30 fps (33 ms) + the monitor's cycle at
  50 Hz (20 ms) + the controller's cycle (8 ms at 125 Hz, the UR CB3's) + transport, rounded up.
  The keypoints' own age at the monitor is added per cycle (see monitor.py), so a late frame
  lengthens the reaction time instead of being ignored.
- `intrusion_distance` C = 0.10 m (estimate): ISO 13855 sets C = 8 (d - 14) mm for a sensor of
  detection capability d <= 40 mm; a keypoint tracker has no such rating. The capsules end at the
  knuckles (bi_person.body), so C stands for the fingers beyond them (about 0.1 m for an adult
  hand).
- `keypoint_sigma` 0.012 m and `uncertainty_k` 3 -> Z_d = 3.6 cm: the shipped dataset's sensor
  model (bi_intent.generator: depth error 2 % at 4 m growing with depth squared, after the
  RealSense D455's datasheet, plus 1.5 px jitter) at 1.5 m from the camera, the far end of the
  person's reach; Z_d = k sigma.
- `robot_uncertainty` Z_r = 0.1 mm: the UR5's pose repeatability (+/- 0.1 mm, Universal Robots
  UR5 technical specifications). The arm geometry itself is conservative: each collision
  primitive of the URDF is replaced by a capsule that contains it (chomp_lite.collision_world).
- `stale_after` 0.2 s: six camera frames at 30 fps without a keypoint: the person is lost.
- `reach_radius` 1.0 m: the UR5's reach (850 mm, technical specifications) plus C and the
  tool; a person lost while last seen within this distance of the arm's base means stop.
- `lost_hold` 2.0 s (research simplification): a person unseen for this long is taken to have
  left. The replayed person vanishes when they leave; a real cell needs a presence sensor or an
  acknowledgement instead.
- `hold_time` 0.5 s, `resume_margin` 0.05 m: after a protective stop the arm resumes only when
  S - S_p(at rest) >= resume_margin has held for hold_time (no chattering at the boundary).
- `slow_zone` 0.3 m: the speed scale rises linearly from 0 at S = S_p to 1 at S = S_p + slow_zone.
"""
import dataclasses
import math

from bi_conversions.params import param

UR5_JOINTS = 6
DEG = math.pi / 180.0


@dataclasses.dataclass(frozen=True)
class SsmParams:
    human_speed: float = param(1.6, min=0.0)                 # v_h, m/s (ISO 13855)
    use_tracked_speed: bool = param(True)                    # tracked v_h when it is higher
    reaction_time: float = param(0.1, min=0.0)               # T_r, s
    stop_category: int = param(0, min=0)                     # IEC 60204-1 category of the data
    stop_reference_speed: float = param(183.0 * DEG, min=1e-6)   # rad/s, the table's joint speed
    stop_time_s: tuple = param((0.244, 0.530, 0.164), length=3, numbers=True)   # joints 0..2
    stop_distance_rad: tuple = param((0.31, 0.70, 0.22), length=3, numbers=True)
    stop_distance_factor: float = param(0.5, min=0.0)        # S_s = factor * v_r * T_s
    intrusion_distance: float = param(0.10, min=0.0)         # C, m
    keypoint_sigma: float = param(0.012, min=0.0)            # m, per keypoint
    uncertainty_k: float = param(3.0, min=0.0)               # Z_d = k * sigma
    robot_uncertainty: float = param(0.0001, min=0.0)        # Z_r, m
    stale_after: float = param(0.2, min=0.0)                 # s
    reach_radius: float = param(1.0, min=0.0)                # m from the arm's base
    lost_hold: float = param(2.0, min=0.0)                   # s
    hold_time: float = param(0.5, min=0.0)                   # s
    resume_margin: float = param(0.05, min=0.0)              # m
    slow_zone: float = param(0.3, min=1e-3)                  # m
    tracked_speed_window: float = param(0.1, min=0.0)        # s over which the person's speed is taken

    def __post_init__(self):
        bad = []
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool):
                continue
            if isinstance(v, (int, float)):
                if not math.isfinite(v):
                    bad.append(f"{f.name} must be finite, got {v!r}")
                elif "min" in f.metadata and v < f.metadata["min"]:
                    bad.append(f"{f.name} must be >= {f.metadata['min']}, got {v!r}")
        if self.stop_category not in (0, 1, 2):
            bad.append(f"stop_category must be 0, 1 or 2 (IEC 60204-1), got {self.stop_category!r}")
        for name in ("stop_time_s", "stop_distance_rad"):
            v = tuple(getattr(self, name))
            if len(v) != 3 or not all(isinstance(x, (int, float)) and math.isfinite(x) and x > 0
                                      for x in v):
                bad.append(f"{name} must be three positive numbers (joints 0, 1, 2), got {v!r}")
            else:
                object.__setattr__(self, name, tuple(float(x) for x in v))
        if bad:
            raise ValueError("SsmParams: " + "; ".join(bad))

    def decelerations(self):
        """(6,) rad/s^2 per UR5 joint: a_j = reference speed / stop time; the wrist joints take
        the smallest of the published three."""
        a = [self.stop_reference_speed / t for t in self.stop_time_s]
        return tuple(a) + (min(a),) * (UR5_JOINTS - 3)

    @property
    def position_uncertainty(self):
        """Z_d, m."""
        return self.uncertainty_k * self.keypoint_sigma


@dataclasses.dataclass
class MonitorNodeParams:
    """The monitor node's own private parameters (the rest go to SsmParams)."""
    rate: float = param(50.0, min=1.0)                  # Hz, monitor cycles
    base_frame: str = param("base_link")
    hand: str = param("right", choices=("right", "left"))   # the person's working hand
    # s: older joint_states mean stop; a younger one's age lengthens S_r (v_r x age)
    joint_state_timeout: float = param(0.25, min=0.0)
