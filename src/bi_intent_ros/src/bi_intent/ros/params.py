"""The private parameters of the bi_intent_ros nodes: one dataclass per node, loaded and
validated by the workspace's one loader, `bi_conversions.params.load` (a value of the wrong type
or out of range stops the node at start-up with an error naming the key; a key no dataclass
knows is a warning, `leftover`). Nothing here imports rospy.
"""
from dataclasses import dataclass

from bi_conversions.params import param


@dataclass
class IntentNodeParams:
    model: str = param("", allow_empty=True)       # model file; "" = the shipped model_io.default_model_path()
    scene_yaml: str = param("", allow_empty=True)  # mrl-1 scene.yaml to take objects (and camera) from at start
    base_frame: str = param("", allow_empty=True)  # frame of the features; "" = the scene's base_frame or base_link
    tf_timeout: float = param(0.05, min=0.0)       # s a message may wait (parked, never blocking) for camera->base at its stamp
    tf_pending: int = param(30, min=1)             # messages parked per source frame while their transform is late
    max_age: float = param(1.0, min=0.0)           # s, drop keypoints older than this w.r.t. ROS now (0 = off)
    max_future: float = param(0.5, min=0.0)        # s, drop keypoints stamped further ahead of ROS now (0 = off)
    # Hz of stamps, marker arrays at most this often (0 = every frame). Not every frame: an
    # array per posterior, serialised beside it, cost the node 1 kHz (300 Hz sustained, and a
    # 30 Hz p99 three times the markerless one); rviz needs no more than this.
    marker_rate: float = param(15.0, min=0.0)
    diagnostics_period: float = param(1.0, min=0.0)  # s of wall time between DiagnosticArrays (0 = off)
    queue_size: int = param(1000, min=1)           # keypoints subscriber queue (large: never drop silently)
    reset_on_person_change: bool = param(True)     # a new PersonKeypoints.person_id starts a new track
    publish_markers: bool = param(True)
    warn_period: float = param(5.0, min=0.0)       # s between repeats of the same warning
    head_ray_length: float = param(0.8, above=0.0)  # m, marker lengths
    palm_normal_length: float = param(0.15, above=0.0)
    velocity_length: float = param(0.3, above=0.0)
    filter: dict = param({})                       # extra IntentFilter(**params), checked against the model


SUBSCRIBER_KEYS = ("keypoints", "ground_truth", "objects")


@dataclass
class ReplayParams:
    dataset: str = param("", allow_empty=True)     # mrl-1 dataset folder (required)
    trajectory: str = param("", allow_empty=True)  # one trajectory id; "" = the whole split
    split: str = param("test", choices=("train", "test", "all"))
    rate_scale: float = param(1.0, above=0.0)      # 1 = the dataset's fps, 10 = ten times faster
    hand: str = param("right", choices=("right", "left"))   # PersonKeypoints.hand
    start_delay: float = param(0.0, min=0.0)       # s to wait before the first frame (after subscribers)
    # {topic key: subscribers to wait for} before the first frame (keys: keypoints,
    # ground_truth, objects); a recorder adds one to keypoints and ground_truth
    wait_for_subscribers: dict = param({"keypoints": 1})
    subscriber_timeout: float = param(10.0, min=0.0)   # s, then start anyway with a warning
    loop: bool = param(False)                      # start over after the last trajectory

    def check(self):
        """[(key, problem)] of the rules across values."""
        w = []
        if not self.dataset:
            w.append(("dataset", "~dataset is required (an mrl-1 dataset folder)"))
        bad = [t for t, n in self.wait_for_subscribers.items()
               if t not in SUBSCRIBER_KEYS or not isinstance(n, int) or isinstance(n, bool) or n < 0]
        if bad:
            w.append(("wait_for_subscribers", f"~wait_for_subscribers: bad entries {bad} (keys "
                      f"{', '.join(SUBSCRIBER_KEYS)}; counts are integers >= 0)"))
        return w


@dataclass
class Rep155Params:
    face_id: str = param("", allow_empty=True, from_number=True)   # REP-155 face id: reads gaze_<face_id> (or face_<face_id>)
    body_id: str = param("", allow_empty=True, from_number=True)   # REP-155 body id: reads r_wrist_<body_id> / l_wrist_<body_id>
    hand: str = param("right", choices=("right", "left"))   # which wrist frame
    reference_frame: str = param("", allow_empty=True)  # frame the points are published in; "" = /humans/reference_frame or base_link
    hand_frame: str = param("", allow_empty=True)  # optional frame whose z is the palm normal; "" = unobserved
    rate: float = param(30.0, above=0.0)           # Hz at which TF is sampled and keypoints published
    tf_timeout: float = param(0.0, min=0.0)        # s, per lookup
    use_face_frame: bool = param(False)            # read face_<id> (x forward) instead of gaze_<id> (z forward)
    max_age: float = param(0.5, above=0.0)         # s; a frame whose latest transform is older is unobserved
                                                   # (a lost person's frames stay in the TF buffer)

    def check(self):
        """[(key, problem)] of the rules across values."""
        if not self.face_id and not self.body_id:
            return [("face_id", "neither ~face_id nor ~body_id is set: nothing to observe")]
        return []


@dataclass
class SceneTfParams:
    scene_yaml: str = param("", allow_empty=True)  # a scene.yaml, or an mrl-1 dataset folder holding one (required)

    def check(self):
        return [] if self.scene_yaml else [("scene_yaml", "~scene_yaml is required (a scene.yaml or a dataset folder)")]
