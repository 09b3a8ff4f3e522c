"""Synthetic mrl-1 datasets in the paper's setting (section IV): a UR5 at the end of a table, a
cereal box (affordance both), a banana (flexion) and a milk jug (neutral) 12 inches apart, a
D455-like camera facing the person, 30 FPS, K trajectories per object.

The human-motion model (every effect has a knob in GeneratorConfig; defaults and their sources
are listed in docs/LIBRARY.md):
- the head turns toward the intended object `head_lead_s` before the hand moves (min-jerk head
  rotation, partial head contribution `head_gain` to the gaze shift, aiming scatter);
- reaches are minimum-jerk (Flash & Hogan 1985) with a lateral bow; with `p_arc` the bow is a
  pronounced clockwise arc (seen from above), the paper's milk-read-as-banana case;
- the palm rolls from its resting state to the grasp orientation of the object's affordance,
  done at `preshape_end` of the reach; the cereal box is grasped either way (`p_both_flexion`);
- inattentive glances at the robot or another object (`p_glance`);
- with `p_from_object` the hand starts at another object (direct moves from one to the next);
- intent switches (`p_switch`): mid-reach redirection, superposed min-jerk (Flash & Henis 1991),
  or two grasps in a row; the label changes when the new intent starts (head onset);
- keypoint noise in the camera: pixel jitter plus depth noise growing with depth squared
  (stereo), and dropped face / hand detections in bursts.
Sensor and person variants (issue 12): the object layout (`layout` row / grid of `n_objects`,
checked against the person's reach), `noise_scale`, `speed_scale`, the `observed` keypoints, the
person's `grasp_offset_m`, and a test person (`generate(..., test_cfg=)`) whose config makes the
test split's trajectories. None of them draws random numbers, so at their defaults the output is
unchanged, and away from them each trajectory keeps its random stream.
The same seed and config give byte-identical files.
"""
import math
from dataclasses import dataclass, fields, replace

import bi_tabletop as layout
import numpy as np
from bi_geometry import apply_transform, invert_transform

from .dataset import FACE_POINTS, KEYPOINT_NAMES, Scene, SceneObject, Trajectory, write_dataset
from .features import FACE_MODEL_ARRAY


LAYOUTS = ("paper", "row", "grid", "points")
LABEL_FROM = ("intent", "start")   # labels begin when the intent starts | at the first frame
MAX_OBJECTS = 100                  # obj_00 .. obj_99
MIN_SPACING_M = 0.05               # closest centre-to-centre spacing of a row / grid
REACH_MAX_M = 0.70                 # assumption: farthest wrist goal from the shoulder (arm ~0.6 m, leaning)
NOISE_SCALE_MAX = 10.0
SPEED_SCALE_RANGE = (0.3, 3.0)
GRASP_OFFSET_MAX_M = 0.10
# knobs that define the scene or the dataset's shape: a test person cannot change them
SCENE_KNOBS = ("fps", "per_object", "spacing_m", "layout", "n_objects", "n_distractors", "observed",
               "label_from", "points_m")


@dataclass(frozen=True)
class GeneratorConfig:
    fps: float = 30.0                      # paper IV-B: 30 FPS
    per_object: int = 10                   # paper IV-B: 10 trajectories per object
    spacing_m: float = layout.OBJECT_SPACING   # paper IV-B: objects 12 inches apart
    # timing
    idle_s: tuple = (0.3, 0.6)             # still time before the intent starts (uniform)
    head_lead_s: float = 0.5               # head onset -> hand onset (mean), s
    head_lead_sd_s: float = 0.15
    head_turn_s: tuple = (0.3, 0.5)        # head rotation duration (uniform)
    head_gain: float = 0.8                 # fraction of the gaze shift done by the head
    head_aim_sd_deg: float = 4.0           # scatter of where the head ends up pointing
    reach_s: float = 0.85                  # reach duration mean, s
    reach_sd_s: float = 0.12
    hold_s: tuple = (0.2, 0.4)             # time at the object after arrival (uniform)
    correction_latency_s: float = 0.2      # new target -> hand redirection (switches)
    # path shape
    bow_sd: float = 0.06                   # lateral bow, max deviation / path length (sd)
    p_arc: float = 0.2                     # pronounced clockwise arc
    arc_ratio: float = 0.2                 # its max deviation / path length
    lift_m: float = 0.05                   # mid-reach lift of the wrist
    # hand orientation
    rest_roll_deg: tuple = (5.0, 35.0)     # palm-normal angle to z at rest (palm down)
    flexion_roll_deg: float = 15.0         # grasp from above
    neutral_roll_deg: float = 90.0         # side grasp, thumb up
    roll_sd_deg: float = 10.0
    preshape_end: float = 0.7              # fraction of the reach when the palm is set
    p_both_flexion: float = 0.5            # cereal box grasped from above
    # distractions and sequences
    p_glance: float = 0.3                  # a trajectory has one inattentive glance
    glance_s: tuple = (0.2, 0.5)
    p_from_object: float = 0.3             # hand starts at another object
    p_switch: float = 0.0                  # a trajectory changes intent once (--switches: 1.0)
    n_distractors: int = 0                 # extra objects on the table that are never targets
    # sensing
    pixel_sd: float = 1.5                  # keypoint jitter, px
    depth_rms_frac_4m: float = 0.02        # D455 depth RMS error <= 2 % at 4 m, scales with z^2
    p_drop: float = 0.03                   # per-frame start probability of a dropped detection
    drop_len_frames: float = 3.0           # mean length of a dropout burst
    face_scale_sd: float = 0.05            # person-to-person face size variation
    face_shape_sd_m: float = 0.003         # per-point face-shape variation (vs FACE_MODEL)
    # sensor and person variants (issue 12); at their defaults they change nothing and draw no
    # random numbers, so the default dataset stays byte-identical
    layout: str = "paper"                  # paper (milk, banana, cereal) | row | grid | points
    n_objects: int = 3                     # targets of a row / grid layout
    noise_scale: float = 1.0               # multiplies pixel jitter and depth noise
    speed_scale: float = 1.0               # reach duration (and its sd) divided by this
    observed: str = "all"                  # "all" or a comma list of keypoint names
    grasp_offset_m: tuple = (0.0, 0.0, 0.0)   # base-frame offset of this person's wrist goals
    # "start": the whole trajectory carries its first target, the still frames before the
    # reach included, as in recordings labelled per trial (the real sets of issue 12)
    label_from: str = "intent"
    # layout=points: the targets' (x, y) offsets from the row's centre, flat "x0,y0,x1,y1,..." (m),
    # for an irregular layout such as a recorded table's
    points_m: tuple = ()

    def __post_init__(self):
        bad = []
        try:                          # a list or array from a library caller becomes a tuple
            object.__setattr__(self, "grasp_offset_m", tuple(float(x) for x in self.grasp_offset_m))
        except (TypeError, ValueError):
            bad.append(f"grasp_offset_m must be three numbers dx,dy,dz, got {self.grasp_offset_m!r}")
        for name in ("layout", "observed", "label_from"):
            if not isinstance(getattr(self, name), str):
                bad.append(f"{name} must be a string, got {getattr(self, name)!r}")
        if bad:
            raise ValueError("; ".join(bad))
        for f in fields(self):
            v = getattr(self, f.name)
            nums = v if isinstance(v, tuple) else (v,) if isinstance(v, (int, float)) else ()
            if not all(isinstance(x, (int, float)) and math.isfinite(x) for x in nums):
                bad.append(f"{f.name} must be finite, got {v!r}")
                continue
            if f.name.startswith("p_") and not 0.0 <= v <= 1.0:
                bad.append(f"{f.name} must be in [0, 1]")
            if isinstance(v, tuple) and f.name not in ("grasp_offset_m", "points_m") and (len(v) != 2 or v[0] > v[1]):
                bad.append(f"{f.name} must be 'low,high' with low <= high")
        if bad:                       # the checks below assume finite numbers
            raise ValueError("; ".join(bad))
        if self.per_object < 1:
            bad.append("per_object must be >= 1")
        if self.fps <= 0:
            bad.append("fps must be > 0")
        if self.n_distractors < 0 or self.n_distractors > 40:
            bad.append("n_distractors must be in 0..40 (they need room on the table)")
        if not 0.0 <= self.noise_scale <= NOISE_SCALE_MAX:
            bad.append(f"noise_scale must be in [0, {NOISE_SCALE_MAX:g}] (0 = noise-free keypoints), "
                       f"got {self.noise_scale:g}")
        if not SPEED_SCALE_RANGE[0] <= self.speed_scale <= SPEED_SCALE_RANGE[1]:
            bad.append(f"speed_scale must be in [{SPEED_SCALE_RANGE[0]:g}, {SPEED_SCALE_RANGE[1]:g}] "
                       f"(reach duration divided by it), got {self.speed_scale:g}")
        if len(self.grasp_offset_m) != 3:
            bad.append(f"grasp_offset_m must be 'dx,dy,dz' (metres, base frame), got {self.grasp_offset_m!r}")
        elif np.linalg.norm(self.grasp_offset_m) > GRASP_OFFSET_MAX_M:
            bad.append(f"grasp_offset_m must be within {GRASP_OFFSET_MAX_M:g} m of the default grasp point, "
                       f"got {np.linalg.norm(self.grasp_offset_m):.3f} m")
        try:
            self.observed_keypoints
        except ValueError as e:
            bad.append(str(e))
        bad += self._layout_problems()
        if self.label_from not in LABEL_FROM:
            bad.append(f"label_from must be one of {', '.join(LABEL_FROM)}, got {self.label_from!r}")
        if bad:
            raise ValueError("; ".join(bad))

    def _layout_problems(self):
        if self.layout not in LAYOUTS:
            return [f"layout must be one of {', '.join(LAYOUTS)}, got {self.layout!r}"]
        if self.points_m and self.layout != "points":
            return [f"points_m applies to layout=points only, got layout={self.layout}"]
        if self.layout == "points":
            return self._points_problems()
        if self.layout == "paper":
            if self.n_objects != len(SCENE_OBJECTS):
                return [f"n_objects applies to layout=row|grid only (layout=paper has its "
                        f"{len(SCENE_OBJECTS)} objects), got n_objects={self.n_objects}"]
            return []
        if not 2 <= self.n_objects <= MAX_OBJECTS:
            return [f"n_objects must be in 2..{MAX_OBJECTS} for layout={self.layout}, got {self.n_objects}"]
        if self.spacing_m < MIN_SPACING_M:
            return [f"spacing_m must be >= {MIN_SPACING_M:g} m for layout={self.layout} "
                    f"(objects need room), got {self.spacing_m:g}"]
        return _reach_problems(self)

    def _points_problems(self):
        pts = np.asarray(self.points_m, float)
        if len(pts) < 4 or len(pts) % 2:
            return [f"points_m must be x0,y0,x1,y1,... (at least two objects), got {len(pts)} numbers"]
        pts = pts.reshape(-1, 2)
        if len(pts) != self.n_objects:
            return [f"layout=points: n_objects={self.n_objects} but points_m holds {len(pts)} points"]
        if len(pts) > MAX_OBJECTS:
            return [f"layout=points holds at most {MAX_OBJECTS} objects, got {len(pts)}"]
        gap = min(float(np.linalg.norm(a - b)) for i, a in enumerate(pts) for b in pts[i + 1:])
        if gap < MIN_SPACING_M:
            return [f"points_m: two objects are {gap:.3f} m apart, closer than {MIN_SPACING_M:g} m "
                    f"(objects need room)"]
        d, name = _farthest_goal_of(target_objects(self), self)
        if d > REACH_MAX_M:
            return [f"points_m: the wrist goal at {name} is {d:.2f} m from the shoulder "
                    f"(limit {REACH_MAX_M:g} m): move the points closer to x=0, y=0"]
        return []

    @property
    def observed_keypoints(self):
        """The keypoint names the camera reports (KEYPOINT_NAMES order); ValueError if bad."""
        if self.observed.strip() == "all":
            return KEYPOINT_NAMES
        names = [x.strip() for x in self.observed.split(",") if x.strip()]
        unknown = [x for x in names if x not in KEYPOINT_NAMES]
        if not names or unknown:
            raise ValueError(f"observed must be 'all' or a comma list of keypoint names "
                             f"({', '.join(KEYPOINT_NAMES)}), got {self.observed!r}")
        return tuple(n for n in KEYPOINT_NAMES if n in names)

    @classmethod
    def knob_names(cls):
        return [f.name for f in fields(cls)]

    def with_overrides(self, pairs, flag="--set"):
        """Apply 'name=value' strings (CLI --set; `flag` names the option in errors)."""
        kw = {}
        types = {f.name: f.type for f in fields(self)}
        for item in pairs:
            if "=" not in item:
                raise ValueError(f"{flag} {item!r}: expected NAME=VALUE")
            k, v = item.split("=", 1)
            k = k.strip()
            if k not in types:
                raise ValueError(f"{flag}: unknown knob {k!r}; knobs: {', '.join(types)}")
            cur = getattr(self, k)
            try:
                if isinstance(cur, str):
                    kw[k] = v.strip()
                elif isinstance(cur, tuple):
                    kw[k] = tuple(float(x) for x in v.split(","))
                elif isinstance(cur, int):
                    kw[k] = int(v)
                else:
                    kw[k] = float(v)
            except ValueError:
                raise ValueError(f"{flag} {k}: malformed value {v!r}") from None
        try:
            return replace(self, **kw)
        except ValueError as e:
            raise ValueError(f"{flag}: {e}") from None


# ---------------------------------------------------------------------------- the scene

SCENE_OBJECTS = ("milk", "banana", "cereal")   # the targets, in the order trajectories are drawn
DISTRACTOR_SIZE = (0.08, 0.08, 0.10)
ROW_GRID_AFFORDANCES = ("flexion", "neutral", "both")   # cycled over obj_00, obj_01, ...
ROW_GRID_FOOTPRINT_M = 0.07        # a row / grid target's width (at most 0.8 x the spacing)
ROW_GRID_HEIGHT_M = 0.10


def _layout_object(name, spacing):
    """A target from the shared layout (bi_tabletop); the spacing_m knob scales the row's y."""
    x, y, z = layout.OBJECT_POSITIONS[name]
    return SceneObject(name, np.array([x, (y / layout.OBJECT_SPACING) * spacing, z]),
                       layout.OBJECT_AFFORDANCES[name], np.array(layout.OBJECT_SIZES[name], float))


def _row_grid_objects(layout_name, n, spacing):
    """n targets obj_00.. centred on the paper row's centre, standing on the table top.
    row: a line along y, centre to centre `spacing`. grid: ceil(sqrt(n)) columns along y, rows
    along x (row 0 nearest the robot), pitch `spacing`; a short last row keeps the grid's columns."""
    centre = np.mean([layout.OBJECT_POSITIONS[name][:2] for name in SCENE_OBJECTS], axis=0)
    cols = n if layout_name == "row" else int(math.ceil(math.sqrt(n)))
    rows = int(math.ceil(n / cols))
    w = min(ROW_GRID_FOOTPRINT_M, 0.8 * spacing)
    size = np.array([w, w, ROW_GRID_HEIGHT_M])
    z = layout.TABLE_TOP_Z + ROW_GRID_HEIGHT_M / 2
    out = []
    for i in range(n):
        r, c = divmod(i, cols)
        x = centre[0] + (r - (rows - 1) / 2) * spacing
        y = centre[1] + (c - (cols - 1) / 2) * spacing
        out.append(SceneObject(f"obj_{i:02d}", np.array([x, y, z]),
                               ROW_GRID_AFFORDANCES[i % len(ROW_GRID_AFFORDANCES)], size.copy()))
    return out


def _point_objects(points_m):
    """layout=points: obj_00.. at the (x, y) offsets from the paper row's centre, boxes like a
    row's (ROW_GRID_FOOTPRINT_M wide at most 0.8 x the closest pair's distance)."""
    centre = np.mean([layout.OBJECT_POSITIONS[name][:2] for name in SCENE_OBJECTS], axis=0)
    pts = np.asarray(points_m, float).reshape(-1, 2)
    gap = min(float(np.linalg.norm(a - b)) for i, a in enumerate(pts) for b in pts[i + 1:])
    w = min(ROW_GRID_FOOTPRINT_M, 0.8 * gap)
    size = np.array([w, w, ROW_GRID_HEIGHT_M])
    z = layout.TABLE_TOP_Z + ROW_GRID_HEIGHT_M / 2
    return [SceneObject(f"obj_{i:02d}", np.array([centre[0] + x, centre[1] + y, z]),
                        ROW_GRID_AFFORDANCES[i % len(ROW_GRID_AFFORDANCES)], size.copy())
            for i, (x, y) in enumerate(pts)]


def target_objects(cfg):
    """The targets of cfg's layout, in the order trajectories are drawn."""
    if cfg.layout == "paper":
        return [_layout_object(n, cfg.spacing_m) for n in SCENE_OBJECTS]
    if cfg.layout == "points":
        return _point_objects(cfg.points_m)
    return _row_grid_objects(cfg.layout, cfg.n_objects, cfg.spacing_m)


def _farthest_goal(layout_name, n, spacing, cfg):
    """(distance from the shoulder, object name) of the farthest wrist goal of a row / grid."""
    return _farthest_goal_of(_row_grid_objects(layout_name, n, spacing), cfg)


def _farthest_goal_of(objects, cfg):
    """(distance from the shoulder, object name) of the farthest wrist goal of `objects`."""
    worst = (0.0, "")
    for o in objects:
        rolls = {"flexion": [cfg.flexion_roll_deg], "neutral": [cfg.neutral_roll_deg],
                 "both": [cfg.flexion_roll_deg, cfg.neutral_roll_deg]}[o.affordance]
        for r in rolls:
            d = float(np.linalg.norm(_goal(o, r, cfg) - SHOULDER))
            worst = max(worst, (d, o.name))
    return worst


def _reach_problems(cfg):
    """[] when every wrist goal of the row / grid is within REACH_MAX_M of the shoulder, else
    one message with the largest spacing that fits (found by bisection)."""
    d, name = _farthest_goal(cfg.layout, cfg.n_objects, cfg.spacing_m, cfg)
    if d <= REACH_MAX_M:
        return []
    msg = (f"layout={cfg.layout} with n_objects={cfg.n_objects} and spacing_m={cfg.spacing_m:g} "
           f"does not fit the person's reach: the wrist goal at {name} is {d:.2f} m from the "
           f"shoulder (limit {REACH_MAX_M:g} m); ")
    if _farthest_goal(cfg.layout, cfg.n_objects, MIN_SPACING_M, cfg)[0] > REACH_MAX_M:
        return [msg + f"it does not fit even at spacing_m={MIN_SPACING_M:g}"
                + ("; use layout=grid or fewer objects" if cfg.layout == "row" else "; use fewer objects")]
    lo, hi = MIN_SPACING_M, cfg.spacing_m
    for _ in range(30):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if _farthest_goal(cfg.layout, cfg.n_objects, mid, cfg)[0] <= REACH_MAX_M else (lo, mid)
    return [msg + f"spacing_m <= {math.floor(lo * 1000) / 1000:.3f} fits"]


def default_scene(cfg=GeneratorConfig(), seed=0):
    """Base frame: origin at the UR5 base on the table top, x toward the person, y to the
    person's right, z up. The paper layout's objects are the shared layout's (bi_tabletop, also
    the planner's and the simulator's); row and grid layouts are centred on the same row.
    Camera beyond the robot, facing the person, pitched 10 deg down."""
    objects = target_objects(cfg)
    if cfg.n_distractors:
        rng = np.random.default_rng([seed, 7])          # own stream: the rest stays unchanged
        affs = ("flexion", "neutral", "both")
        row_x = layout.OBJECT_ROW_X
        z = layout.TABLE_TOP_Z + DISTRACTOR_SIZE[2] / 2
        k = tries = 0
        while k < cfg.n_distractors:
            tries += 1
            if tries > 100000:
                raise ValueError(f"n_distractors={cfg.n_distractors}: no room for distractor {k} "
                                 f"0.12 m clear of the {len(objects)} objects; use fewer")
            p = np.array([rng.uniform(row_x - 0.15, row_x + 0.15), rng.uniform(-0.65, 0.65), z])
            if all(np.linalg.norm(p[:2] - o.position[:2]) > 0.12 for o in objects):
                objects.append(SceneObject(f"distractor_{k}", p, affs[int(rng.integers(3))],
                                           np.array(DISTRACTOR_SIZE)))
                k += 1
    pitch = math.radians(10.0)
    z_c = np.array([math.cos(pitch), 0.0, -math.sin(pitch)])
    x_c = np.array([0.0, -1.0, 0.0])
    y_c = np.cross(z_c, x_c)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x_c, y_c, z_c])
    T[:3, 3] = [-0.35, 0.0, 0.65]
    camera = {"width": 1280, "height": 800, "fx": 640.0, "fy": 640.0, "cx": 640.0, "cy": 400.0}
    return Scene(fps=cfg.fps, frame="camera_color_optical_frame", base_frame="base_link",
                 base_T_camera=T, camera=camera, objects=objects)


# the person's head pivot, right shoulder and resting wrist: the shared layout's
PERSON_NECK = np.array(layout.PERSON_NECK, float)
NOSE_FROM_PIVOT = 0.10
SHOULDER = np.array(layout.PERSON_SHOULDER, float)
REST_WRIST = np.array(layout.PERSON_WRIST_REST, float)
ROBOT_GLANCE = np.array([0.0, 0.0, 0.35])


def _mj(s):
    """Minimum-jerk position profile on [0, 1] (clipped outside)."""
    s = np.clip(s, 0.0, 1.0)
    return s ** 3 * (10 - 15 * s + 6 * s * s)


def _unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _grasp(obj, roll_deg):
    """Wrist goal for grasping obj: short of it toward the shoulder, above it when from above."""
    toward = SHOULDER - obj.position
    toward[2] = 0.0
    toward = _unit(toward)
    top = obj.position[2] + obj.size[2] / 2
    if roll_deg < 50:
        return obj.position + 0.06 * toward + np.array([0, 0, top - obj.position[2] + 0.06])
    return obj.position + 0.09 * toward + np.array([0, 0, 0.02])


def _goal(obj, roll_deg, cfg):
    """This person's wrist goal: the grasp point plus the person's own grasp_offset_m."""
    g = _grasp(obj, roll_deg)
    return g + np.array(cfg.grasp_offset_m) if any(cfg.grasp_offset_m) else g


def _reach_duration(rng, cfg):
    """One reach's duration: clipped normal(reach_s, reach_sd_s), divided by speed_scale."""
    return float(np.clip(rng.normal(cfg.reach_s, cfg.reach_sd_s), 0.5, 1.4)) / cfg.speed_scale


def _roll_for(obj, rng, cfg):
    if obj.affordance == "flexion" or (obj.affordance == "both" and rng.random() < cfg.p_both_flexion):
        base = cfg.flexion_roll_deg
    else:
        base = cfg.neutral_roll_deg
    return float(np.clip(base + rng.normal(0, cfg.roll_sd_deg), 0.0, 175.0))


class _Plan:
    """Events of one trajectory: head fixations, hand movements, label changes."""

    def __init__(self):
        self.head = []      # (t_start, duration, aim point)
        self.hand = []      # (t_start, duration, wrist goal, roll goal deg, bow vector)
        self.labels = []    # (t_from, target)


def _bow(rng, cfg, p0, p1):
    d = p1 - p0
    horiz = np.array([d[0], d[1], 0.0])
    L = float(np.linalg.norm(d))
    if np.linalg.norm(horiz) < 1e-6:
        return np.zeros(3)
    # a clockwise arc seen from above (z up) bulges to the left of the chord's direction
    left = _unit(np.cross([0.0, 0.0, 1.0], horiz))
    if rng.random() < cfg.p_arc:
        ratio = cfg.arc_ratio
    else:
        ratio = rng.normal(0.0, cfg.bow_sd)
    return ratio * L * left + np.array([0.0, 0.0, cfg.lift_m])


def _plan_reach(plan, rng, cfg, t_intent, obj, roll, lead=None):
    lead = max(0.15, rng.normal(cfg.head_lead_s, cfg.head_lead_sd_s)) if lead is None else lead
    plan.labels.append((t_intent, obj.name))
    plan.head.append((t_intent, rng.uniform(*cfg.head_turn_s), obj.position))
    dur = _reach_duration(rng, cfg)
    t_hand = t_intent + lead
    plan.hand.append([t_hand, dur, _goal(obj, roll, cfg), roll, None])
    return t_hand + dur


def make_plan(rng, cfg, scene, target, switch):
    objs = {o.name: o for o in scene.objects}
    others = [o for o in scene.objects[:cfg.n_objects] if o.name != target]   # the other targets
    lookable = [o for o in scene.objects if o.name != target]
    plan = _Plan()
    start_obj = None
    if others and rng.random() < cfg.p_from_object:
        start_obj = others[int(rng.integers(len(others)))]
    if start_obj is not None:
        r0 = _roll_for(start_obj, rng, cfg)
        p0, aim0 = _goal(start_obj, r0, cfg), start_obj.position
    else:
        r0 = rng.uniform(*cfg.rest_roll_deg)
        p0, aim0 = REST_WRIST + rng.normal(0, 0.02, 3) * [1, 1, 0.3], REST_WRIST + [-0.1, 0, -0.06]
    t0 = rng.uniform(*cfg.idle_s)
    t_end = _plan_reach(plan, rng, cfg, t0, objs[target], _roll_for(objs[target], rng, cfg))
    if switch and others:
        second = others[int(rng.integers(len(others)))]
        while start_obj is not None and second.name == start_obj.name and len(others) > 1:
            second = others[int(rng.integers(len(others)))]
        roll2 = _roll_for(second, rng, cfg)
        h0 = plan.hand[0]
        if rng.random() < 0.5:        # change of mind mid-reach: superposed redirection
            ts = h0[0] + rng.uniform(0.3, 0.6) * h0[1]
            plan.labels.append((ts, second.name))
            plan.head.append((ts, rng.uniform(*cfg.head_turn_s), second.position))
            dur = _reach_duration(rng, cfg)
            plan.hand.append([ts + cfg.correction_latency_s, dur, _goal(second, roll2, cfg), roll2, None])
            t_end = ts + cfg.correction_latency_s + dur
        else:                         # two grasps in a row
            t2 = t_end + rng.uniform(*cfg.hold_s)
            t_end = _plan_reach(plan, rng, cfg, t2, second, roll2)
    t_end += rng.uniform(*cfg.hold_s)
    if rng.random() < cfg.p_glance:
        tg = rng.uniform(t0, max(t0 + 0.1, t_end - 0.6))
        look = ROBOT_GLANCE if rng.random() < 0.5 or not lookable else lookable[int(rng.integers(len(lookable)))].position
        stay = rng.uniform(*cfg.glance_s)
        plan.head.append((tg, 0.2, look))
        plan.head.append((tg + 0.2 + stay, 0.25, None))     # None = back to the current target
    plan.head.sort(key=lambda e: e[0])
    # bows from each hand movement's own start (superposition: relative to the previous goal)
    prev = p0
    for h in plan.hand:
        h[4] = _bow(rng, cfg, prev, h[2])
        prev = h[2]
    return plan, p0, r0, aim0, t_end


def _slerp(a, b, s):
    c = float(np.clip(np.dot(a, b), -1.0, 1.0))
    om = math.acos(c)
    if om < 1e-6:
        return b
    return (math.sin((1 - s) * om) * a + math.sin(s * om) * b) / math.sin(om)


def render(plan, p0, r0, aim0, t_end, rng, cfg, scene):
    """Noise-free base-frame keypoints on the frame grid: t, labels, dict name -> (N,3)."""
    dt = 1.0 / cfg.fps
    N = int(math.floor(t_end / dt)) + 1
    t = np.arange(N) * dt
    # labels
    labels = [""] * N
    for j, (t_from, name) in enumerate(plan.labels):
        if j == 0 and cfg.label_from == "start":
            t_from = -math.inf
        for k in range(N):
            if t[k] >= t_from - 1e-9:
                labels[k] = name
    # wrist: superposition of min-jerk displacement steps plus bows
    wrist = np.tile(p0, (N, 1))
    roll = np.full(N, r0)
    prev_goal, prev_roll = p0, r0
    for ts, dur, goal, rgoal, bow in plan.hand:
        s = (t - ts) / dur
        wrist += np.outer(_mj(s), goal - prev_goal)
        bump = np.where((s > 0) & (s < 1), np.sin(np.pi * np.clip(s, 0, 1)), 0.0)
        wrist += np.outer(bump, bow)
        roll += _mj(s / cfg.preshape_end) * (rgoal - prev_roll)
        prev_goal, prev_roll = goal, rgoal
    # head direction: sequential moves from wherever it is toward the aim (partial gain)
    neck = PERSON_NECK + rng.normal(0, [0.03, 0.03, 0.02])
    d = _unit(aim0 - (neck + [-NOSE_FROM_PIVOT, 0, 0]))
    dirs = np.zeros((N, 3))
    events = list(plan.head)
    active = None
    ei = 0
    for k in range(N):
        while ei < len(events) and t[k] >= events[ei][0]:
            ts, dur, aim = events[ei]
            if aim is None:
                cur = [name for tf, name in plan.labels if tf <= ts]
                aim = scene.object(cur[-1]).position if cur else aim0
            want = _unit(aim - (neck + d * NOSE_FROM_PIVOT))
            want = _slerp(d, want, cfg.head_gain)
            jit = rng.normal(0, math.radians(cfg.head_aim_sd_deg), 3)
            want = _unit(want + jit - np.dot(jit, want) * want)
            active = (ts, dur, d.copy(), want)
            ei += 1
        if active is not None:
            ts, dur, a, b = active
            d = _unit(_slerp(a, b, float(_mj((t[k] - ts) / dur))))
        dirs[k] = d
    # face points: frame with z = head direction, y = up (orthogonalised), x = y cross z (left)
    scale = 1.0 + rng.normal(0, cfg.face_scale_sd)
    shape = FACE_MODEL_ARRAY * scale + rng.normal(0, cfg.face_shape_sd_m, FACE_MODEL_ARRAY.shape)
    up = np.array([0.0, 0.0, 1.0])
    pts = {}
    y_ax = _unit(up - (dirs @ up)[:, None] * dirs)
    x_ax = np.cross(y_ax, dirs)
    nose = neck + NOSE_FROM_PIVOT * dirs
    for j, name in enumerate(FACE_POINTS):
        m = shape[j]
        pts[name] = nose + m[0] * x_ax + m[1] * y_ax + m[2] * dirs
    # hand points: fingers along shoulder->wrist (horizontal), dorsal normal rolled from +z
    a = wrist - SHOULDER
    a[:, 2] = 0.0
    a = _unit(a)
    side0 = np.cross(a, up)                      # the person's right of the finger direction
    rr = np.radians(roll)[:, None]
    n = np.cos(rr) * up + np.sin(rr) * side0     # back-of-hand normal
    thumb = np.cross(n, a)                       # right hand: thumb side
    pts["wrist"] = wrist
    pts["index_mcp"] = wrist + 0.085 * a + 0.025 * thumb
    pts["pinky_mcp"] = wrist + 0.075 * a - 0.035 * thumb
    return t, labels, pts


def _dropouts(rng, N, cfg):
    """Boolean mask of dropped frames: bursts starting with p_drop, mean length drop_len_frames."""
    out = np.zeros(N, bool)
    stay = 1.0 - 1.0 / max(cfg.drop_len_frames, 1.0)
    on = False
    for k in range(N):
        on = (rng.random() < stay) if on else (rng.random() < cfg.p_drop)
        out[k] = on
    return out


def sense(pts_base, rng, cfg, scene):
    """Camera-frame keypoints with pixel jitter, depth noise ~ z^2 (both times noise_scale) and
    dropped detections; a keypoint not in cfg.observed is NaN throughout (its noise is still
    drawn, so the observed ones are exactly those of the all-observed dataset)."""
    cTb = invert_transform(scene.base_T_camera)
    fx = scene.camera["fx"]
    N = len(next(iter(pts_base.values())))
    face_drop = _dropouts(rng, N, cfg)
    hand_drop = _dropouts(rng, N, cfg)
    sd_coef = cfg.depth_rms_frac_4m * 4.0 / 16.0 * cfg.noise_scale   # sigma_z = coef * z^2
    observed = cfg.observed_keypoints
    out = {}
    for name in KEYPOINT_NAMES:
        pc = apply_transform(cTb, pts_base[name])
        z = pc[:, 2]
        # lateral: pixel jitter back-projected at depth z; depth: stereo error ~ z^2
        lat = rng.normal(0, cfg.pixel_sd * cfg.noise_scale, (N, 2)) * (z / fx)[:, None]
        dz = rng.normal(0, 1.0, N) * sd_coef * z * z
        zn = z + dz
        p = np.empty_like(pc)
        p[:, 0] = (pc[:, 0] / z) * zn + lat[:, 0]
        p[:, 1] = (pc[:, 1] / z) * zn + lat[:, 1]
        p[:, 2] = zn
        drop = face_drop if name in FACE_POINTS else hand_drop
        p[drop] = np.nan
        if name not in observed:
            p[:] = np.nan
        out[name] = p
    return out


TRAIN_PERSON, TEST_PERSON = "train_person", "test_person"


def _split_ids(ids_by_object):
    """2/3 of all trajectories for training (the paper's 20 of 30), spread evenly over the
    objects in sorted name order; within an object, the first ids (sorted) train."""
    n_train = int(round(2 * sum(len(v) for v in ids_by_object.values()) / 3))
    names = sorted(ids_by_object)
    base, extra = divmod(n_train, len(names))
    train, test = [], []
    for i, nm in enumerate(names):
        ids = sorted(ids_by_object[nm])
        k = base + (1 if i < extra else 0)
        train += ids[:k]
        test += ids[k:]
    return {"train": sorted(train), "test": sorted(test)}


def person_names(splits):
    """The `people` mapping of a two-person dataset: train ids -> train_person, test ids ->
    test_person (what generate_dataset writes to splits.yaml when given a test person)."""
    out = {i: TRAIN_PERSON for i in splits["train"]}
    out.update({i: TEST_PERSON for i in splits["test"]})
    return dict(sorted(out.items()))


def _check_test_person(cfg, test_cfg):
    diff = [k for k in SCENE_KNOBS if getattr(cfg, k) != getattr(test_cfg, k)]
    if diff:
        raise ValueError(f"test person: knob(s) {', '.join(diff)} describe the scene or the dataset, "
                         f"not the person, and cannot differ from the train person's "
                         f"(scene knobs: {', '.join(SCENE_KNOBS)})")


def generate(seed=0, cfg=GeneratorConfig(), switches=None, test_cfg=None):
    """(scene, trajectories, splits) for a seed; switches=True forces p_switch=1.
    test_cfg: the test split's trajectories are generated with this config (a test person unlike
    the train person; only person and sensor-noise knobs may differ from cfg, see SCENE_KNOBS).
    Each trajectory keeps its own random stream, so the train split is the same either way."""
    if switches:
        cfg = replace(cfg, p_switch=1.0)
        test_cfg = replace(test_cfg, p_switch=1.0) if test_cfg is not None else None
    if test_cfg is not None:
        _check_test_person(cfg, test_cfg)
    scene = default_scene(cfg, seed)
    targets = scene.objects[:cfg.n_objects]
    splits = _split_ids({o.name: [f"{o.name}_{k:02d}" for k in range(cfg.per_object)] for o in targets})
    test_ids = set(splits["test"]) if test_cfg is not None else set()
    rng = np.random.default_rng(seed)
    trajs = []
    for obj in targets:
        for k in range(cfg.per_object):
            tid = f"{obj.name}_{k:02d}"
            c = test_cfg if tid in test_ids else cfg
            tr = np.random.default_rng(rng.integers(2 ** 63))
            switch = tr.random() < c.p_switch
            plan, p0, r0, aim0, t_end = make_plan(tr, c, scene, obj.name, switch)
            t, labels, pts = render(plan, p0, r0, aim0, t_end, tr, c, scene)
            cam = sense(pts, tr, c, scene)
            trajs.append(Trajectory(id=tid, t=t, target=labels, points=cam))
    return scene, trajs, splits


def generate_dataset(out, seed=0, cfg=GeneratorConfig(), switches=None, test_cfg=None):
    """Write generate(...)'s dataset to `out`: only cfg.observed's keypoint columns, and with a
    test person the `people` mapping (person_names) in splits.yaml."""
    scene, trajs, splits = generate(seed, cfg, switches, test_cfg)
    people = person_names(splits) if test_cfg is not None else None
    keypoints = None if cfg.observed_keypoints == KEYPOINT_NAMES else cfg.observed_keypoints
    return write_dataset(out, scene, trajs, splits, people=people, keypoints=keypoints)
