"""The mrl-1 dataset format (DESIGN.md): scene.yaml, optional splits.yaml, trajectories/ID.csv.

Reading validates everything and raises DatasetError naming the file, line and field; writing
is deterministic (fixed number formatting, sorted order) so a seeded generator gives identical
bytes.
"""
import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np
import yaml
from bi_geometry import make_transform, matrix_to_quaternion_xyzw

FORMAT = "mrl-1"
FACE_POINTS = ("nose", "chin", "left_eye", "right_eye", "left_mouth", "right_mouth")
HAND_POINTS = ("wrist", "index_mcp", "pinky_mcp")
KEYPOINT_NAMES = FACE_POINTS + HAND_POINTS
AFFORDANCES = ("flexion", "neutral", "both")
# the keypoints each modality reads (features.py): where one is never observed, neither is it
MODALITY_KEYPOINTS = {"head": FACE_POINTS, "hand orientation": HAND_POINTS,
                      "hand velocity": ("wrist",)}
CAMERA_KEYS = ("width", "height", "fx", "fy", "cx", "cy")
DEFAULT_OBJECT_SIZE = (0.1, 0.1, 0.1)


class DatasetError(ValueError):
    """Bad dataset content; the message names the file, line and/or field."""


@dataclass
class SceneObject:
    name: str
    position: np.ndarray          # (3,) base frame, metres
    affordance: str               # flexion | neutral | both
    size: np.ndarray = field(default_factory=lambda: np.array(DEFAULT_OBJECT_SIZE))


@dataclass
class Scene:
    fps: float
    frame: str
    base_frame: str
    base_T_camera: np.ndarray     # (4, 4): camera pose in the base frame
    camera: Optional[dict]        # width, height, fx, fy, cx, cy or None
    objects: List[SceneObject]

    def object(self, name):
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)


@dataclass
class Trajectory:
    id: str
    t: np.ndarray                 # (N,) seconds, strictly increasing
    target: List[str]             # per frame, "" = no target
    points: Dict[str, np.ndarray]  # name -> (N, 3) camera frame; NaN rows = unobserved

    def __len__(self):
        return len(self.t)

    def frame(self, k):
        """Frame k's keypoints: {name: (3,) camera frame, NaN = unobserved}."""
        return {n: self.points[n][k] for n in self.points}

    def frames(self):
        """Every frame's keypoints, in order (what a keypoints publisher would send)."""
        return [self.frame(k) for k in range(len(self))]

    @property
    def main_target(self):
        """The first non-empty target (the trajectory's class for the default split)."""
        for x in self.target:
            if x:
                return x
        return ""


@dataclass
class Dataset:
    root: Path
    scene: Scene
    trajectories: Dict[str, Trajectory]
    splits: Dict[str, List[str]]
    people: Dict[str, str] = field(default_factory=dict)   # id -> person (splits.yaml `people`)

    def split(self, name):
        return [self.trajectories[i] for i in self.splits[name]]


# ----------------------------------------------------------------------------- scene.yaml

def _vec(value, n, where):
    try:
        arr = np.array([float(v) for v in value], dtype=float)
    except (TypeError, ValueError):
        raise DatasetError(f"{where}: expected a list of {n} numbers, got {value!r}") from None
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise DatasetError(f"{where}: expected a list of {n} finite numbers, got {value!r}")
    return arr


def _number(value, where, positive=False):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise DatasetError(f"{where}: expected a number, got {value!r}") from None
    if not math.isfinite(x) or (positive and x <= 0):
        raise DatasetError(f"{where}: expected a {'positive ' if positive else ''}finite number, got {value!r}")
    return x


def parse_scene(doc, path="scene.yaml"):
    """Scene from a parsed scene.yaml mapping; errors name `path` and the field."""
    if not isinstance(doc, dict):
        raise DatasetError(f"{path}: expected a mapping at the top level")
    fmt = doc.get("format")
    if fmt != FORMAT:
        raise DatasetError(f"{path}: field 'format' is {fmt!r}, this reader supports {FORMAT!r} only")
    for key in ("fps", "frame", "base_frame", "base_T_camera", "objects"):
        if key not in doc:
            raise DatasetError(f"{path}: missing required field '{key}'")
    fps = _number(doc["fps"], f"{path}: field 'fps'", positive=True)
    btc = doc["base_T_camera"]
    if not isinstance(btc, dict) or "translation" not in btc or "rotation_xyzw" not in btc:
        raise DatasetError(f"{path}: field 'base_T_camera' needs 'translation' and 'rotation_xyzw'")
    tr = _vec(btc["translation"], 3, f"{path}: field 'base_T_camera.translation'")
    q = _vec(btc["rotation_xyzw"], 4, f"{path}: field 'base_T_camera.rotation_xyzw'")
    if np.linalg.norm(q) < 1e-9:
        raise DatasetError(f"{path}: field 'base_T_camera.rotation_xyzw' has zero norm")
    camera = doc.get("camera")
    if camera is not None:
        if not isinstance(camera, dict):
            raise DatasetError(f"{path}: field 'camera' must be a mapping of {', '.join(CAMERA_KEYS)}")
        missing = [k for k in CAMERA_KEYS if k not in camera]
        if missing:
            raise DatasetError(f"{path}: field 'camera' lacks {', '.join(missing)}")
        camera = {k: _number(camera[k], f"{path}: field 'camera.{k}'", positive=True) for k in CAMERA_KEYS}
    objs = doc["objects"]
    if not isinstance(objs, list) or not objs:
        raise DatasetError(f"{path}: field 'objects' must be a non-empty list")
    objects, seen = [], set()
    for i, o in enumerate(objs):
        where = f"{path}: objects[{i}]"
        if not isinstance(o, dict) or "name" not in o or "position" not in o or "affordance" not in o:
            raise DatasetError(f"{where}: needs 'name', 'position' and 'affordance'")
        name = str(o["name"])
        if not name or name in seen:
            raise DatasetError(f"{where}: field 'name' {name!r} is empty or repeated")
        seen.add(name)
        aff = o["affordance"]
        if aff not in AFFORDANCES:
            raise DatasetError(f"{where}: field 'affordance' is {aff!r}, expected one of {', '.join(AFFORDANCES)}")
        size = _vec(o.get("size", DEFAULT_OBJECT_SIZE), 3, f"{where}.size")
        objects.append(SceneObject(name, _vec(o["position"], 3, f"{where}.position"), aff, size))
    return Scene(fps=fps, frame=str(doc["frame"]), base_frame=str(doc["base_frame"]),
                 base_T_camera=make_transform(tr, q), camera=camera, objects=objects)


def load_scene(path):
    """Read and validate a scene.yaml."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text())
    except OSError as e:
        raise DatasetError(f"{path}: cannot read ({e.strerror})") from None
    except yaml.YAMLError as e:
        raise DatasetError(f"{path}: not valid YAML ({e})") from None
    return parse_scene(doc, path)


def scene_to_dict(scene):
    q = matrix_to_quaternion_xyzw(scene.base_T_camera[:3, :3])
    doc = {
        "format": FORMAT,
        "fps": _clean(scene.fps),
        "frame": scene.frame,
        "base_frame": scene.base_frame,
        "base_T_camera": {"translation": [_clean(v) for v in scene.base_T_camera[:3, 3]],
                          "rotation_xyzw": [_clean(v) for v in q]},
    }
    if scene.camera is not None:
        doc["camera"] = {k: _clean(scene.camera[k]) for k in CAMERA_KEYS}
    doc["objects"] = [{"name": o.name, "position": [_clean(v) for v in o.position],
                       "affordance": o.affordance, "size": [_clean(v) for v in o.size]}
                      for o in scene.objects]
    return doc


def _clean(v, digits=6):
    x = round(float(v), digits)
    return int(x) if x == int(x) and abs(x) < 1e9 else x


# ----------------------------------------------------------------------------- trajectories

def _columns(keypoints=KEYPOINT_NAMES):
    cols = ["t", "target"]
    for n in keypoints:
        cols += [f"{n}_x", f"{n}_y", f"{n}_z"]
    return cols


def parse_trajectory_csv(text, path, object_names, traj_id=None):
    """Trajectory from CSV text; errors name `path`, the line and the column."""
    traj_id = traj_id or Path(path).stem
    reader = csv.reader(io.StringIO(text))
    try:
        header = next(reader)
    except StopIteration:
        raise DatasetError(f"{path}: empty file, expected a header row") from None
    header = [h.strip() for h in header]
    index = {h: i for i, h in enumerate(header)}
    for req in ("t", "target"):
        if req not in index:
            raise DatasetError(f"{path}: line 1: missing required column '{req}'")
    present = []
    for n in KEYPOINT_NAMES:
        have = [f"{n}_{a}" in index for a in "xyz"]
        if all(have):
            present.append(n)
        elif any(have):
            lacking = [f"{n}_{a}" for a, h in zip("xyz", have) if not h]
            raise DatasetError(f"{path}: line 1: keypoint '{n}' lacks column(s) {', '.join(lacking)}")
    names = set(object_names)
    ts, targets, rows = [], [], {n: [] for n in KEYPOINT_NAMES}
    it, ix = index["t"], index["target"]
    for lineno, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) < len(header):
            row = row + [""] * (len(header) - len(row))
        cell = row[it].strip()
        try:
            t = float(cell)
        except ValueError:
            raise DatasetError(f"{path}: line {lineno}: column 't': malformed number {cell!r}") from None
        if not math.isfinite(t):
            raise DatasetError(f"{path}: line {lineno}: column 't': not finite ({cell!r})")
        if ts and not t > ts[-1]:
            raise DatasetError(f"{path}: line {lineno}: column 't': {t} does not increase (previous {ts[-1]})")
        target = row[ix].strip()
        if target and target not in names:
            raise DatasetError(f"{path}: line {lineno}: column 'target': unknown target {target!r} "
                               f"(scene objects: {', '.join(sorted(names))})")
        ts.append(t)
        targets.append(target)
        for n in KEYPOINT_NAMES:
            if n not in present:
                rows[n].append((math.nan,) * 3)
                continue
            xyz = []
            for a in "xyz":
                c = row[index[f"{n}_{a}"]].strip()
                if c == "" or c.lower() == "nan":
                    xyz.append(math.nan)
                    continue
                try:
                    xyz.append(float(c))
                except ValueError:
                    raise DatasetError(f"{path}: line {lineno}: column '{n}_{a}': malformed number {c!r}") from None
            if not all(math.isfinite(v) for v in xyz):
                xyz = [math.nan] * 3          # a partly missing point is unobserved
            rows[n].append(tuple(xyz))
    if not ts:
        raise DatasetError(f"{path}: no data rows")
    points = {n: np.array(rows[n], dtype=float).reshape(-1, 3) for n in KEYPOINT_NAMES}
    return Trajectory(id=traj_id, t=np.array(ts), target=targets, points=points)


def trajectory_to_csv(traj, keypoints=KEYPOINT_NAMES):
    """CSV text with the columns of `keypoints` only (the reader: a missing column is unobserved)."""
    out = io.StringIO()
    out.write(",".join(_columns(keypoints)) + "\n")
    for k in range(len(traj.t)):
        cells = [f"{traj.t[k]:.6f}", traj.target[k]]
        for n in keypoints:
            p = traj.points.get(n)
            if p is None or not np.all(np.isfinite(p[k])):
                cells += ["", "", ""]
            else:
                cells += [f"{v:.4f}" for v in p[k]]
        out.write(",".join(cells) + "\n")
    return out.getvalue()


# ----------------------------------------------------------------------------- dataset

def default_splits(trajectories, train_fraction=2.0 / 3.0):
    """Per target (first non-empty label), the first round(2/3) by sorted ID train, the rest test."""
    by_target = {}
    for tid in sorted(trajectories):
        by_target.setdefault(trajectories[tid].main_target, []).append(tid)
    train, test = [], []
    for target in sorted(by_target):
        ids = by_target[target]
        k = int(round(train_fraction * len(ids)))
        train += ids[:k]
        test += ids[k:]
    return {"train": sorted(train), "test": sorted(test)}


FPS_TOLERANCE = 0.1     # relative: the timestamps' rate may differ this much from scene.yaml's fps


def check_frame_rate(scene, trajectories, path):
    """The median frame interval of the CSVs must match scene.yaml's fps (within 10 %): the
    velocity window and the replay's timing depend on it."""
    dts = [np.diff(tr.t) for tr in trajectories.values() if len(tr.t) > 1]
    if not dts:
        return
    dt = float(np.median(np.concatenate(dts)))
    if not dt > 0:
        return
    rate = 1.0 / dt
    if abs(rate - scene.fps) > FPS_TOLERANCE * scene.fps:
        raise DatasetError(f"{path}: field 'fps' is {scene.fps:g}, but the trajectories' timestamps "
                           f"advance at {rate:.2f} frames per second (median interval {dt * 1000:.1f} ms); "
                           f"fix 'fps' or the 't' columns")


def load_dataset(root):
    """Read and validate a whole mrl-1 dataset directory."""
    root = Path(root)
    if not root.is_dir():
        raise DatasetError(f"{root}: not a dataset directory")
    scene = load_scene(root / "scene.yaml")
    names = [o.name for o in scene.objects]
    tdir = root / "trajectories"
    files = sorted(tdir.glob("*.csv")) if tdir.is_dir() else []
    if not files:
        raise DatasetError(f"{tdir}: no trajectory CSV files")
    trajs = {}
    for f in files:
        trajs[f.stem] = parse_trajectory_csv(f.read_text(), f, names)
    check_frame_rate(scene, trajs, root / "scene.yaml")
    spath = root / "splits.yaml"
    if spath.exists():
        try:
            doc = yaml.safe_load(spath.read_text())
        except yaml.YAMLError as e:
            raise DatasetError(f"{spath}: not valid YAML ({e})") from None
        if not isinstance(doc, dict):
            raise DatasetError(f"{spath}: expected a mapping with 'train' and 'test'")
        splits = {}
        for key in ("train", "test"):
            ids = doc.get(key)
            if not isinstance(ids, list):
                raise DatasetError(f"{spath}: field '{key}' must be a list of trajectory ids")
            ids = [str(i) for i in ids]
            unknown = [i for i in ids if i not in trajs]
            if unknown:
                raise DatasetError(f"{spath}: field '{key}' names unknown trajectories {', '.join(unknown)}")
            splits[key] = ids
        people = _parse_people(doc.get("people"), spath, trajs)
    else:
        splits, people = default_splits(trajs), {}
    return Dataset(root=root, scene=scene, trajectories=trajs, splits=splits, people=people)


def never_observed(ds):
    """Keypoint names with no finite value in any trajectory of the dataset."""
    return [n for n in KEYPOINT_NAMES
            if not any(np.isfinite(tr.points[n]).all(axis=1).any() for tr in ds.trajectories.values())]


def coverage_warnings(ds):
    """One line per problem a dataset loads with but should not pass silently: keypoints that
    no trajectory ever observes (their columns dropped or empty in every CSV), and the
    modalities that are then unobserved at every frame."""
    missing = never_observed(ds)
    if not missing:
        return []
    blind = [m for m, pts in MODALITY_KEYPOINTS.items() if any(p in missing for p in pts)]
    return [f"{ds.root}: keypoint(s) {', '.join(missing)} never observed in any of the "
            f"{len(ds.trajectories)} trajectories (columns missing or empty in every CSV): "
            f"{', '.join(blind)} unobserved at every frame, so what uses them scores by guessing"]


def _parse_people(value, spath, trajs):
    """splits.yaml's optional `people: {ID: name}`: known ids, non-empty string names."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise DatasetError(f"{spath}: field 'people' must be a mapping of trajectory id to person name")
    people = {}
    for tid, name in value.items():
        tid = str(tid)
        if tid not in trajs:
            raise DatasetError(f"{spath}: field 'people' names unknown trajectory {tid!r}")
        if not isinstance(name, str) or not name.strip():
            raise DatasetError(f"{spath}: field 'people.{tid}': person name must be a non-empty string, got {name!r}")
        people[tid] = name
    return people


def write_dataset(root, scene, trajectories, splits=None, people=None, keypoints=None):
    """Write an mrl-1 dataset. `trajectories` is a dict id -> Trajectory or a list of them.
    people: optional {id: person name}, written to splits.yaml (with the default splits when
    `splits` is None). keypoints: the keypoint names to write columns for (default all); the
    others' columns are left out, which the reader takes as never observed."""
    root = Path(root)
    if isinstance(trajectories, dict):
        trajectories = list(trajectories.values())
    keypoints = KEYPOINT_NAMES if keypoints is None else tuple(keypoints)
    unknown = [n for n in keypoints if n not in KEYPOINT_NAMES]
    if unknown:
        raise ValueError(f"write_dataset: unknown keypoint(s) {', '.join(unknown)} "
                         f"(known: {', '.join(KEYPOINT_NAMES)})")
    keypoints = tuple(n for n in KEYPOINT_NAMES if n in keypoints)
    if people:
        ids = {t.id for t in trajectories}
        bad = [i for i, name in people.items() if i not in ids or not isinstance(name, str) or not name.strip()]
        if bad:
            raise ValueError(f"write_dataset: people: unknown trajectory id or empty name for {', '.join(map(str, bad))}")
        if splits is None:
            splits = default_splits({t.id: t for t in trajectories})
    (root / "trajectories").mkdir(parents=True, exist_ok=True)
    (root / "scene.yaml").write_text(yaml.safe_dump(scene_to_dict(scene), sort_keys=False,
                                                    default_flow_style=None, width=120))
    for traj in sorted(trajectories, key=lambda x: x.id):
        (root / "trajectories" / f"{traj.id}.csv").write_text(trajectory_to_csv(traj, keypoints))
    if splits is not None:
        doc = {"train": list(splits["train"]), "test": list(splits["test"])}
        people = people or splits.get("people")     # optional {ID: person name}
        if people:
            doc["people"] = {str(i): str(people[i]) for i in sorted(people)}
        (root / "splits.yaml").write_text(yaml.safe_dump(doc, default_flow_style=None, width=120))
    return root
