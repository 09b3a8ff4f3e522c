"""The private parameters of the bi_intent_ros nodes, read in one place into plain dataclasses.

`from_params(Cls, mapping)` takes the node's private namespace as a dict (what
`rospy.get_param("~", {})` returns, or a YAML mapping) and returns the dataclass plus a list of
warnings: unknown keys, values of the wrong type and values out of range are reported (naming
the parameter) and replaced by the default, so a typo never passes silently and never kills the
node. Nothing here imports rospy.
"""
import dataclasses
import math
from dataclasses import dataclass, field
from typing import Dict, List


@dataclass
class IntentNodeParams:
    model: str = ""                  # model file; "" = the shipped model_io.default_model_path()
    scene_yaml: str = ""             # mrl-1 scene.yaml to take objects (and camera) from at start
    base_frame: str = ""             # frame of the features; "" = the scene's base_frame or base_link
    tf_timeout: float = 0.05         # s a message may wait (parked, never blocking) for camera->base at its stamp
    tf_pending: int = 30             # messages parked per source frame while their transform is late
    max_age: float = 1.0             # s, drop keypoints older than this w.r.t. ROS now (0 = off)
    max_future: float = 0.5          # s, drop keypoints stamped further ahead of ROS now (0 = off)
    marker_rate: float = 0.0         # Hz of stamps, marker arrays at most this often (0 = every frame)
    diagnostics_period: float = 1.0  # s of wall time between DiagnosticArrays (0 = off)
    queue_size: int = 1000           # keypoints subscriber queue (large: never drop silently)
    reset_on_person_change: bool = True  # a new PersonKeypoints.person_id starts a new track
    publish_markers: bool = True
    warn_period: float = 5.0         # s between repeats of the same warning
    head_ray_length: float = 0.8     # m, marker lengths
    palm_normal_length: float = 0.15
    velocity_length: float = 0.3
    filter: Dict[str, object] = field(default_factory=dict)  # extra IntentFilter(**params)

    def check(self):
        """[(field, problem)] for values out of range."""
        w = []
        for name in ("tf_timeout", "max_age", "max_future", "warn_period", "marker_rate",
                     "diagnostics_period"):
            if not getattr(self, name) >= 0:
                w.append((name, f"~{name} = {getattr(self, name)} must be >= 0"))
        for name in ("head_ray_length", "palm_normal_length", "velocity_length"):
            if not getattr(self, name) > 0:
                w.append((name, f"~{name} = {getattr(self, name)} must be > 0"))
        if self.queue_size < 1:
            w.append(("queue_size", f"~queue_size = {self.queue_size} must be >= 1"))
        if self.tf_pending < 1:
            w.append(("tf_pending", f"~tf_pending = {self.tf_pending} must be >= 1"))
        return w


@dataclass
class ReplayParams:
    dataset: str = ""                # mrl-1 dataset folder (required)
    trajectory: str = ""             # one trajectory id; "" = the whole split
    split: str = "test"              # train | test | all
    rate_scale: float = 1.0          # 1 = the dataset's fps, 10 = ten times faster
    hand: str = "right"              # PersonKeypoints.hand
    start_delay: float = 0.0         # s to wait before the first frame (after subscribers)
    # {topic key: subscribers to wait for} before the first frame (keys: keypoints,
    # ground_truth, objects); a recorder adds one to keypoints and ground_truth
    wait_for_subscribers: Dict[str, int] = field(default_factory=lambda: {"keypoints": 1})
    subscriber_timeout: float = 10.0  # s, then start anyway with a warning
    loop: bool = False               # start over after the last trajectory

    def check(self):
        """[(field, problem)] for values out of range."""
        w = []
        if not self.dataset:
            w.append(("dataset", "~dataset is required (an mrl-1 dataset folder)"))
        if self.split not in ("train", "test", "all"):
            w.append(("split", f"~split = {self.split!r} is not one of train, test, all"))
        if not (self.rate_scale > 0 and math.isfinite(self.rate_scale)):
            w.append(("rate_scale", f"~rate_scale = {self.rate_scale} must be a positive number"))
        if self.hand not in ("right", "left"):
            w.append(("hand", f"~hand = {self.hand!r} is not right or left"))
        for name in ("start_delay", "subscriber_timeout"):
            if not getattr(self, name) >= 0:
                w.append((name, f"~{name} = {getattr(self, name)} must be >= 0"))
        bad = [t for t, n in self.wait_for_subscribers.items()
               if t not in ("keypoints", "ground_truth", "objects") or not isinstance(n, int)]
        if bad:
            w.append(("wait_for_subscribers", f"~wait_for_subscribers: bad entries {bad} (keys keypoints, "
                      "ground_truth, objects; integer counts)"))
        return w


@dataclass
class Rep155Params:
    face_id: str = ""                # REP-155 face id: reads gaze_<face_id> (or face_<face_id>)
    body_id: str = ""                # REP-155 body id: reads r_wrist_<body_id> / l_wrist_<body_id>
    hand: str = "right"              # which wrist frame
    reference_frame: str = ""        # frame the points are published in; "" = /humans/reference_frame or base_link
    hand_frame: str = ""             # optional frame whose z is the palm normal; "" = unobserved
    rate: float = 30.0               # Hz at which TF is sampled and keypoints published
    tf_timeout: float = 0.0          # s, per lookup
    use_face_frame: bool = False     # read face_<id> (x forward) instead of gaze_<id> (z forward)
    max_age: float = 0.5             # s; a frame whose latest transform is older is unobserved
                                     # (a lost person's frames stay in the TF buffer)

    def check(self):
        """[(field, problem)] for values out of range."""
        w = []
        if not self.face_id and not self.body_id:
            w.append(("face_id", "neither ~face_id nor ~body_id is set: nothing to observe"))
        if self.hand not in ("right", "left"):
            w.append(("hand", f"~hand = {self.hand!r} is not right or left"))
        if not self.rate > 0:
            w.append(("rate", f"~rate = {self.rate} must be > 0"))
        if not self.tf_timeout >= 0:
            w.append(("tf_timeout", f"~tf_timeout = {self.tf_timeout} must be >= 0"))
        if not self.max_age > 0:
            w.append(("max_age", f"~max_age = {self.max_age} must be > 0"))
        return w


def _coerce(value, default, name):
    """value as the type of default, or raise TypeError naming the parameter."""
    kind = type(default)
    if kind is bool:
        if isinstance(value, bool):
            return value
    elif kind is int:
        if isinstance(value, int) and not isinstance(value, bool):
            return value
    elif kind is float:
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return float(value)
    elif kind is str:
        if isinstance(value, str):
            return value
    elif kind is list:
        if isinstance(value, (list, tuple)):
            return list(value)
    elif kind is dict:
        if isinstance(value, dict):
            return dict(value)
    raise TypeError(f"~{name} = {value!r} is a {type(value).__name__}, expected {kind.__name__}")


def from_params(cls, mapping):
    """(cls instance, [warnings]) from a mapping of private parameters."""
    mapping = dict(mapping or {})
    defaults = cls()
    values, warnings = {}, []
    names = {f.name for f in dataclasses.fields(cls)}
    for key in sorted(set(mapping) - names):
        warnings.append(f"unknown parameter ~{key} (known: {', '.join(sorted(names))}); ignored")
    for f in dataclasses.fields(cls):
        if f.name not in mapping:
            continue
        try:
            values[f.name] = _coerce(mapping[f.name], getattr(defaults, f.name), f.name)
        except TypeError as e:
            warnings.append(f"{e}; using the default {getattr(defaults, f.name)!r}")
    params = cls(**values)
    # out-of-range values the user set fall back to their defaults; what is left (a required
    # value missing) is returned as a warning for the node to judge
    for fname, problem in params.check():
        if fname in values:
            warnings.append(f"{problem}; using the default {getattr(defaults, fname)!r}")
            params = dataclasses.replace(params, **{fname: getattr(defaults, fname)})
    warnings.extend(problem for _, problem in params.check())
    return params, warnings
