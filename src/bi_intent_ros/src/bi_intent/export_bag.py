"""`bi-intent export-bag BAG OUT [--labels CSV] [--force]`: a recording (rosbag) -> an mrl-1
dataset, labelled by where the hand comes to rest, so that recorded reaches train a model
without labelling by hand.

What is read from the bag:
- the keypoints topic (bi_msgs/PersonKeypoints, default /person/keypoints as the intent node
  subscribes it): every frame, its stamp, person_id and points, kept in the message's
  header.frame_id (the camera frame), which becomes scene.yaml's `frame`;
- the scene objects topic (bi_msgs/SceneObjects, default /scene/objects, latched), moved to the
  base frame; or the objects of `--scene scene.yaml` instead;
- /tf_static and /tf (tf2_msgs/TFMessage): base_T_camera, the chain of transforms from the base
  frame (`--base-frame`, default base_link) to the keypoints' frame. mrl-1 has one camera pose:
  a camera that moves during the recording is an error. When the bag's tf has no chain to the
  keypoints' frame, the base_T_camera of `--scene` is used if that scene's frame is theirs.

How the stream becomes reaches (plain functions below, no ROS needed):
1. frames are ordered by stamp; a change of person_id starts a new run (frames of one run are
   never in two people's trajectories);
2. wrist speed per frame: the least-squares slope of the wrist position over the observed frames
   within +-speed_window_s/2 of it (at least 3 of them; otherwise unknown), in the same run;
3. the hand is still where the speed is below rest_speed; not-still spells shorter than
   min_move_s next to still ones (noise) count as still, and so do longer ones of mostly
   unknown speed (a dropped detection) across which the wrist, seen on both sides, moved
   slower than rest_speed; a rest is a still spell lasting at least min_rest_s, or any still
   spell that lasts to the end of its run (the recording stopped with the hand still);
4. where the hand rests: the median observed wrist position over the rest, against the
   bounding box (axis-aligned in the base frame) of every object: "at" the nearest one when
   within max_distance_m;
5. a rest inside a run at an object is cut in its middle: the first half ends the reach that
   came to rest there (the hold), the second half starts the next one (the hand waiting before
   it moves). A rest away from every object (the hand back at its home position) goes wholly to
   the next reach. A run's first rest belongs to its first reach, its last rest to its last;
   each reach is labelled by the object it comes to rest at; a reach that rests away from the
   objects (a return home) or ends its run still moving is unlabelled, left out of the
   dataset and reported;
6. every frame of a reach carries its label, the frames before the hand starts moving included.
   The generator leaves the frames before its intent onset (the head's turn) unlabelled; a
   recording shows no intent onset to start a label from, so the whole reach carries it.
7. `--labels CSV` overrides the automatic labels: a header row with `target` and either `id`
   (the reach ids the export prints and writes to OUT/reaches.csv) or `start` and `end`
   (seconds since the bag's first keypoints message, the times OUT/reaches.csv gives; a row
   labels every reach whose middle lies in [start, end]). An empty target or `-` drops a reach.
   OUT/reaches.csv, edited, is such a file.

Written: scene.yaml (fps = 1 / the median frame interval), trajectories/reach_NNN.csv (t in
seconds since the bag's first keypoints message, points in the camera frame), splits.yaml (per
target, the first 2/3 of its reaches in time order train, the rest test; `people: {ID: person}`
when the recording holds more than one person_id) and reaches.csv (every reach found, labelled
or not, with its times, rest distance and why it is unlabelled).
"""
import csv
import io
import shutil
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np

from .cli import _refuse_existing, register
from .dataset import (KEYPOINT_NAMES, DatasetError, Scene, Trajectory, default_splits,
                      load_scene, write_dataset)

KEYPOINTS_TOPIC = "/person/keypoints"     # intent_node subscribes person/keypoints
OBJECTS_TOPIC = "/scene/objects"          # the replay latches it
TF_TOPICS = ("/tf_static", "/tf")
KEYPOINTS_TYPE = "bi_msgs/PersonKeypoints"
OBJECTS_TYPE = "bi_msgs/SceneObjects"
TF_TYPE = "tf2_msgs/TFMessage"
CAMERA_MOVE_M = 0.005                      # base_T_camera may vary this much over a recording
CAMERA_MOVE_RAD = 0.01
REST_JITTER_M = 0.03                       # keypoint noise allowed across a dropped detection


class ExportBagError(ValueError):
    """A bag that cannot be exported; the message names the bag, topic and what is wrong."""


@dataclass(frozen=True)
class SegmentConfig:
    """Reach detection knobs (module docstring, steps 2-5); the CLI's options of the same name."""
    speed_window_s: float = 0.3    # wrist velocity fit window (depth noise ~1 cm per frame)
    rest_speed: float = 0.15       # m/s: the wrist is still below this
    min_rest_s: float = 0.1        # a rest lasts at least this long
    min_move_s: float = 0.2        # moving spells shorter than this between still ones are noise
    max_distance_m: float = 0.12   # wrist at rest to the object's box, for a label

    def __post_init__(self):
        for name in ("speed_window_s", "rest_speed", "min_rest_s", "max_distance_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")
        if self.min_move_s < 0:
            raise ValueError(f"min_move_s must be >= 0, got {self.min_move_s}")


@dataclass
class Recording:
    """What export needs from a bag, in plain types (tests build one without a bag too)."""
    bag: str
    frame: str                             # keypoints' header.frame_id
    t: np.ndarray                          # (N,) stamps, s, increasing
    person: List[str]                      # (N,) person_id
    points: Dict[str, np.ndarray]          # name -> (N, 3) in `frame`, NaN = unobserved
    objects_msgs: list = field(default_factory=list)   # [(stamp, frame_id, msg)]
    transforms: list = field(default_factory=list)     # [(parent, child, stamp, 4x4)]
    dropped_stamps: int = 0                # messages dropped: stamp not after the previous one
    keypoints_topic: str = KEYPOINTS_TOPIC
    objects_topic: str = OBJECTS_TOPIC


@dataclass
class Reach:
    id: str
    person: str
    start: int                             # frame indices into the recording, end exclusive
    end: int
    rest: Optional[tuple] = None           # (first, last) frame of the rest that ends it
    auto_target: str = ""
    distance_m: float = float("nan")       # wrist at rest to the nearest object's box
    nearest: str = ""
    target: str = ""
    note: str = ""


# ----------------------------------------------------------------------------- bag reading

def read_bag(path, keypoints_topic=KEYPOINTS_TOPIC, objects_topic=OBJECTS_TOPIC):
    """Recording of a bag file; ExportBagError for a missing/unreadable bag, a missing keypoints
    topic, a topic of the wrong type, keypoints without (or with two) frame ids."""
    import rosbag  # ROS import kept here: the rest of the CLI runs without ROS
    from .ros.conversions import keypoints_from_msg, transform_to_matrix
    path = Path(path)
    if not path.is_file():
        raise ExportBagError(f"{path}: no such bag file")
    stamps, people, rows, frames = [], [], [], {}
    rec = Recording(bag=str(path), frame="", t=np.zeros(0), person=[], points={},
                    keypoints_topic=keypoints_topic, objects_topic=objects_topic)
    try:
        with rosbag.Bag(str(path)) as bag:
            topics = bag.get_type_and_topic_info().topics
            if keypoints_topic not in topics:
                raise ExportBagError(f"{path}: topic {keypoints_topic} is not in the bag (topics: "
                                     f"{', '.join(sorted(topics)) or 'none'}); pass "
                                     "--keypoints-topic")
            wanted = {keypoints_topic: KEYPOINTS_TYPE, objects_topic: OBJECTS_TYPE,
                      **{t: TF_TYPE for t in TF_TOPICS}}
            for topic, want in wanted.items():
                if topic in topics and topics[topic].msg_type != want:
                    raise ExportBagError(f"{path}: topic {topic} is {topics[topic].msg_type}, "
                                         f"expected {want}")
            for topic, msg, _t in bag.read_messages(topics=[t for t in wanted if t in topics]):
                if topic == keypoints_topic:
                    pts, _problems = keypoints_from_msg(msg)   # invalid/NaN points: unobserved
                    stamps.append(msg.header.stamp.to_sec())
                    people.append(msg.person_id)
                    rows.append([pts[n] if pts[n] is not None else (np.nan,) * 3
                                 for n in KEYPOINT_NAMES])
                    frames.setdefault(msg.header.frame_id, len(stamps))
                elif topic == objects_topic:
                    rec.objects_msgs.append((msg.header.stamp.to_sec(), msg.header.frame_id, msg))
                else:
                    for tf in msg.transforms:
                        rec.transforms.append((tf.header.frame_id.lstrip("/"),
                                               tf.child_frame_id.lstrip("/"),
                                               tf.header.stamp.to_sec(), transform_to_matrix(tf.transform)))
    except rosbag.ROSBagException as e:
        raise ExportBagError(f"{path}: not a readable bag ({e})") from None
    if not stamps:
        raise ExportBagError(f"{path}: topic {keypoints_topic} has no messages")
    if "" in frames:
        raise ExportBagError(f"{path}: topic {keypoints_topic}: message {frames['']} has an empty "
                             "header.frame_id (the camera frame is needed)")
    if len(frames) > 1:
        raise ExportBagError(f"{path}: topic {keypoints_topic} mixes frames "
                             f"{', '.join(sorted(frames))}; mrl-1 has one camera frame")
    rec.frame = next(iter(frames)).lstrip("/")
    order = np.argsort(np.array(stamps), kind="stable")
    t = np.array(stamps)[order]
    keep = np.concatenate([[True], np.diff(t) > 0])
    order = order[keep]
    rec.dropped_stamps = int((~keep).sum())
    rec.t = np.array(stamps)[order]
    rec.person = [people[i] for i in order]
    arr = np.array(rows, dtype=float)[order]                 # (N, names, 3)
    rec.points = {n: arr[:, j, :] for j, n in enumerate(KEYPOINT_NAMES)}
    return rec


# ----------------------------------------------------------------------------- transforms

def lookup(transforms, target, source, stamp):
    """target_T_source (4x4) at `stamp` by chaining the transforms [(parent, child, stamp, T)]
    in either direction (each edge's latest sample at or before `stamp`, else its earliest);
    None when no chain joins the two frames."""
    if target == source:
        return np.eye(4)
    edges = {}
    for parent, child, t, T in transforms:
        edges.setdefault((parent, child), []).append((t, T))
    picked = {}
    for key, samples in edges.items():
        samples.sort(key=lambda s: s[0])
        before = [s for s in samples if s[0] <= stamp]
        picked[key] = (before[-1] if before else samples[0])[1]
    graph = {}
    for (parent, child), T in picked.items():
        graph.setdefault(parent, []).append((child, T))                 # parent_T_child
        graph.setdefault(child, []).append((parent, np.linalg.inv(T)))  # child_T_parent
    # breadth-first from target: target_T_frame for every frame reached
    found, queue = {target: np.eye(4)}, [target]
    while queue:
        frame = queue.pop(0)
        for nxt, T in graph.get(frame, ()):
            if nxt not in found:
                found[nxt] = found[frame] @ T
                queue.append(nxt)
    return found.get(source)


def camera_pose(rec, base_frame, fallback=None):
    """base_T_camera for the recording's keypoints frame: from the bag's tf (checked constant
    between the first and the last frame), else `fallback` (a 4x4 or None)."""
    T0 = lookup(rec.transforms, base_frame, rec.frame, rec.t[0])
    if T0 is None:
        if fallback is not None:
            return fallback, "scene.yaml"
        have = sorted({f for p, c, _t, _T in rec.transforms for f in (p, c)})
        raise ExportBagError(
            f"{rec.bag}: no transform from {base_frame} to {rec.frame} (the frame of "
            f"{rec.keypoints_topic}) in /tf_static or /tf (frames there: "
            f"{', '.join(have) or 'none'}); record /tf_static, or pass --base-frame or --scene")
    T1 = lookup(rec.transforms, base_frame, rec.frame, rec.t[-1])
    dpos = float(np.linalg.norm(T1[:3, 3] - T0[:3, 3]))
    dang = float(np.arccos(np.clip((np.trace(T0[:3, :3].T @ T1[:3, :3]) - 1) / 2, -1, 1)))
    if dpos > CAMERA_MOVE_M or dang > CAMERA_MOVE_RAD:
        raise ExportBagError(f"{rec.bag}: the camera {rec.frame} moves in {base_frame} during the "
                             f"recording ({dpos:.3f} m, {np.degrees(dang):.1f} deg); mrl-1 needs "
                             "a fixed camera")
    return T0, "tf"


def scene_objects(rec, base_frame):
    """SceneObjects of the bag's objects topic in the base frame; ExportBagError when absent,
    empty, invalid, not transformable or changing during the recording."""
    from .ros.conversions import scene_objects_from_msg
    where = f"{rec.bag}: topic {rec.objects_topic}"
    if not rec.objects_msgs:
        raise ExportBagError(f"{where} is not in the bag or has no messages: no scene objects; "
                             "pass --scene scene.yaml")
    found = []
    for stamp, frame, msg in rec.objects_msgs:
        frame = frame.lstrip("/")
        T = None
        if frame and frame != base_frame:
            T = lookup(rec.transforms, base_frame, frame, stamp)
            if T is None:
                raise ExportBagError(f"{where}: objects in frame {frame}, no transform to "
                                     f"{base_frame} in the bag; pass --scene scene.yaml")
        try:
            objs = scene_objects_from_msg(msg, T)
        except ValueError as e:
            raise ExportBagError(f"{where}: {e}") from None
        if objs:
            found.append((stamp, objs))
    if not found:
        raise ExportBagError(f"{where}: every message has an empty object list; pass --scene")
    first = found[0][1]
    for stamp, objs in found[1:]:
        same = ([o.name for o in objs] == [o.name for o in first] and all(
            np.linalg.norm(a.position - b.position) < 0.01 for a, b in zip(objs, first)))
        if not same:
            raise ExportBagError(f"{where}: the objects change during the recording (at stamp "
                                 f"{stamp:.3f}); export one part at a time or pass --scene")
    return first


# ----------------------------------------------------------------------------- reaches

def person_runs(person):
    """[(start, end)] index ranges of consecutive frames with one person_id."""
    runs, start = [], 0
    for k in range(1, len(person) + 1):
        if k == len(person) or person[k] != person[start]:
            runs.append((start, k))
            start = k
    return runs


def wrist_speed(t, wrist, window_s):
    """(N,) speed in m/s: least-squares slope of the observed wrist positions within
    +-window_s/2 of each frame (>= 3 of them), NaN where fewer."""
    ok = np.all(np.isfinite(wrist), axis=1)
    speed = np.full(len(t), np.nan)
    lo = np.searchsorted(t, t - window_s / 2 - 1e-9, side="left")
    hi = np.searchsorted(t, t + window_s / 2 + 1e-9, side="right")
    for k in range(len(t)):
        idx = np.arange(lo[k], hi[k])[ok[lo[k]:hi[k]]]
        if len(idx) < 3:
            continue
        tt = t[idx] - t[idx].mean()
        den = float(tt @ tt)
        if den <= 0:
            continue
        v = tt @ (wrist[idx] - wrist[idx].mean(axis=0)) / den
        speed[k] = float(np.linalg.norm(v))
    return speed


def _slow_across(t, wrist, lo, hi, rest_speed):
    """Whether the wrist moved slower than rest_speed from frame lo to frame hi: between the
    last observation at or before lo and the first at or after hi (the last before hi when
    none comes after), with REST_JITTER_M of slack for the sensor's noise. True when the wrist
    is observed on one side only (nothing says it moved)."""
    ok = np.flatnonzero(np.all(np.isfinite(wrist), axis=1))
    before, after = ok[ok <= lo], ok[ok >= hi]
    if not len(after):
        after = ok[(ok > lo) & (ok < hi)][-1:]
    if not len(before) or not len(after):
        return True
    i, j = before[-1], after[0]
    return bool(np.linalg.norm(wrist[j] - wrist[i]) < rest_speed * (t[j] - t[i]) + REST_JITTER_M)


def rests(t, speed, cfg, wrist=None):
    """[(first, last)] frame indices of the rests (module docstring, step 3). With `wrist`
    (N, 3), a not-still spell whose speed is mostly unknown (a dropped detection) next to a
    still frame counts as still when the wrist observed across it moved slower than rest_speed.
    A still spell that lasts to the end of the run is a rest whatever its length (the recording
    or the person's run ended with the hand still)."""
    still = speed < cfg.rest_speed            # NaN (unknown) counts as not still
    idx = np.flatnonzero(still)
    # short not-still spells between still frames, or between one and the run's edge, are noise
    n = len(t)
    if len(idx):
        for a, b in zip(np.concatenate([[-1], idx]), np.concatenate([idx, [n]])):
            if b - a <= 1:
                continue
            if t[b - 1] - t[a + 1] < cfg.min_move_s - 1e-6:
                still[a + 1:b] = True
            elif (wrist is not None and np.isnan(speed[a + 1:b]).mean() >= 0.5
                  and _slow_across(t, wrist, max(a, 0), min(b, n - 1), cfg.rest_speed)):
                still[a + 1:b] = True
    out, k = [], 0
    while k < n:
        if not still[k]:
            k += 1
            continue
        j = k
        while j + 1 < n and still[j + 1]:
            j += 1
        if t[j] - t[k] >= cfg.min_rest_s - 1e-6 or (j == n - 1 and j > k):
            out.append((k, j))
        k = j + 1
    return out


def box_distance(p, obj):
    """Distance from point p to the object's axis-aligned bounding box (0 inside)."""
    d = np.abs(np.asarray(p) - obj.position) - np.asarray(obj.size) / 2
    return float(np.linalg.norm(np.maximum(d, 0.0)))


@dataclass
class RestPlace:
    target: str = ""                       # the object within max_distance_m, "" = none
    nearest: str = ""
    distance_m: float = float("nan")
    note: str = ""


def rest_place(rest, start, t, wrist_base, objects, cfg):
    """Where the wrist rests during frames rest = (first, last): the median observed position
    (unobserved all along: the last position within speed_window_s before, not before frame
    `start`) against every object's box (step 5)."""
    p = wrist_base[rest[0]:rest[1] + 1]
    p = p[np.all(np.isfinite(p), axis=1)]
    if not len(p):
        lo = int(np.searchsorted(t, t[rest[0]] - cfg.speed_window_s))
        p = wrist_base[max(lo, start):rest[0]]
        p = p[np.all(np.isfinite(p), axis=1)][-1:]
    if not len(p):
        return RestPlace(note="wrist unobserved at rest")
    at = np.median(p, axis=0)
    d = [box_distance(at, o) for o in objects]
    k = int(np.argmin(d))
    if d[k] <= cfg.max_distance_m:
        return RestPlace(objects[k].name, objects[k].name, d[k])
    return RestPlace("", objects[k].name, d[k], f"rests {d[k]:.3f} m from the nearest object "
                     f"{objects[k].name} (max {cfg.max_distance_m} m)")


def find_reaches(rec, wrist_base, objects, cfg):
    """[Reach] of the recording in time order, auto-labelled (module docstring, steps 1-5).
    wrist_base: (N, 3) the wrist in the base frame."""
    reaches = []
    wrist = rec.points["wrist"]
    for a, b in person_runs(rec.person):
        t = rec.t[a:b]
        speed = wrist_speed(t, wrist[a:b], cfg.speed_window_s)
        stops = [(a + i, a + j) for i, j in rests(t, speed, cfg, wrist[a:b])]
        if len(stops) == 1 and stops[0] == (a, b - 1):
            continue                                      # the hand never moved
        # (first frame of a reach, the rest that ended the one before)
        starts, prev = [(a, None)], a
        for s, e in stops:
            if s == a or e == b - 1:
                continue              # a run's first and last rest: its first and last reach's
            place = rest_place((s, e), prev, rec.t, wrist_base, objects, cfg)
            prev = (s + e) // 2 + 1 if place.target else s   # away from objects: all the next's
            starts.append((prev, ((s, e), place)))
        last = stops[-1] if stops and stops[-1][1] == b - 1 else None
        ends = starts[1:] + [(b, (last, rest_place(last, prev, rec.t, wrist_base, objects, cfg))
                                  if last else None)]
        for (s0, _), (s1, end) in zip(starts, ends):
            r = Reach(id="", person=rec.person[a], start=s0, end=s1)
            if end is None:
                r.note = "the hand did not come to rest"
            else:
                r.rest, place = end
                r.auto_target = r.target = place.target
                r.nearest, r.distance_m, r.note = place.nearest, place.distance_m, place.note
            reaches.append(r)
    width = max(3, len(str(max(len(reaches) - 1, 0))))
    for i, r in enumerate(reaches):
        r.id = f"reach_{i:0{width}d}"
    return reaches


def read_labels(path, object_names):
    """Rows of a labels CSV: [(line, key, target)], key = id str or (start, end) floats."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise ExportBagError(f"{path}: cannot read ({e.strerror})") from None
    reader = csv.reader(io.StringIO(text))
    header = [h.strip() for h in next(reader, [])]
    col = {h: i for i, h in enumerate(header)}
    if "target" not in col or not ("id" in col or ("start" in col and "end" in col)):
        raise ExportBagError(f"{path}: line 1: need the columns 'target' and 'id', or 'target', "
                             f"'start' and 'end' (got {', '.join(header) or 'nothing'})")
    rows = []
    for line, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        row = row + [""] * (len(header) - len(row))
        target = row[col["target"]].strip()
        if target == "-":
            target = ""
        if target and target not in object_names:
            raise ExportBagError(f"{path}: line {line}: target {target!r} is not a scene object "
                                 f"({', '.join(object_names)})")
        if "id" in col and row[col["id"]].strip():
            rows.append((line, row[col["id"]].strip(), target))
            continue
        try:
            key = (float(row[col["start"]]), float(row[col["end"]]))
        except (KeyError, ValueError):
            raise ExportBagError(f"{path}: line {line}: needs an 'id' or numeric 'start' and "
                                 "'end'") from None
        rows.append((line, key, target))
    return rows


def apply_labels(reaches, rows, t0, t, path="labels CSV"):
    """Override reach targets with read_labels rows (times relative to t0)."""
    by_id = {r.id: r for r in reaches}
    done = {}
    for line, key, target in rows:
        if isinstance(key, str):
            if key not in by_id:
                raise ExportBagError(f"{path}: line {line}: no reach {key!r} (have "
                                     f"{reaches[0].id}..{reaches[-1].id})")
            hit = [by_id[key]]
        else:
            hit = [r for r in reaches
                   if key[0] <= (t[r.start] + t[r.end - 1]) / 2 - t0 <= key[1]]
            if not hit:
                raise ExportBagError(f"{path}: line {line}: no reach has its middle in "
                                     f"[{key[0]}, {key[1]}] s")
        for r in hit:
            if r.id in done:
                raise ExportBagError(f"{path}: line {line}: reach {r.id} is labelled already "
                                     f"on line {done[r.id]}")
            done[r.id] = line
            r.target = target
            r.note = "label from the labels CSV" if target else "dropped by the labels CSV"
    return reaches


# ----------------------------------------------------------------------------- the dataset

def median_fps(rec):
    dts = np.concatenate([np.diff(rec.t[a:b]) for a, b in person_runs(rec.person)])
    if not len(dts):
        raise ExportBagError(f"{rec.bag}: topic {rec.keypoints_topic}: too few frames for a frame rate")
    return round(1.0 / float(np.median(dts)), 3)


def build(rec, objects, base_T_camera, base_frame, cfg=SegmentConfig(), labels=None,
          camera=None, labels_path="labels CSV"):
    """(scene, trajectories, splits, reaches) of a recording; ExportBagError for no reach or
    no labelled reach."""
    wb = rec.points["wrist"] @ base_T_camera[:3, :3].T + base_T_camera[:3, 3]
    reaches = find_reaches(rec, wb, objects, cfg)
    if not reaches:
        raise ExportBagError(
            f"{rec.bag}: no reach found in {len(rec.t)} frames of {rec.keypoints_topic}: the "
            f"wrist never moved and came to rest (rest below {cfg.rest_speed} m/s for "
            f"{cfg.min_rest_s} s; see --rest-speed, --min-rest)")
    if labels:
        apply_labels(reaches, labels, rec.t[0], rec.t, labels_path)
    kept = [r for r in reaches if r.target]
    if not kept:
        raise ExportBagError(
            f"{rec.bag}: none of the {len(reaches)} reaches of {rec.keypoints_topic} is labelled: "
            + "; ".join(f"{r.id} {r.note}" for r in reaches[:5])
            + " (see --max-distance, --labels)")
    trajs = {}
    for r in kept:
        sl = slice(r.start, r.end)
        trajs[r.id] = Trajectory(id=r.id, t=rec.t[sl] - rec.t[0], target=[r.target] * (r.end - r.start),
                                 points={k: v[sl].copy() for k, v in rec.points.items()})
    splits = default_splits(trajs)
    if len({r.person for r in kept}) > 1:
        splits["people"] = {r.id: r.person for r in kept}
    scene = Scene(fps=median_fps(rec), frame=rec.frame, base_frame=base_frame,
                  base_T_camera=base_T_camera, camera=camera, objects=list(objects))
    return scene, trajs, splits, reaches


def reaches_csv(reaches, rec):
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["id", "person", "start", "end", "frames", "target", "auto_target", "nearest",
                "distance_m", "note"])
    for r in reaches:
        w.writerow([r.id, r.person, f"{rec.t[r.start] - rec.t[0]:.3f}",
                    f"{rec.t[r.end - 1] - rec.t[0]:.3f}", r.end - r.start, r.target, r.auto_target,
                    r.nearest, "" if np.isnan(r.distance_m) else f"{r.distance_m:.3f}", r.note])
    return out.getvalue()


def export_bag(bag, out, keypoints_topic=KEYPOINTS_TOPIC, objects_topic=OBJECTS_TOPIC,
               base_frame=None, scene_yaml=None, labels_csv=None, cfg=SegmentConfig()):
    """Read, segment, label and write; -> (scene, trajectories, splits, reaches, notes)."""
    given = None
    if scene_yaml:
        try:
            given = load_scene(scene_yaml)
        except DatasetError as e:
            raise ExportBagError(f"--scene: {e}") from None
    base_frame = base_frame or (given.base_frame if given else "base_link")
    rec = read_bag(bag, keypoints_topic, objects_topic)
    same_frame = given is not None and given.frame == rec.frame and given.base_frame == base_frame
    T, source = camera_pose(rec, base_frame, given.base_T_camera if same_frame else None)
    objects = given.objects if given else scene_objects(rec, base_frame)
    labels = read_labels(labels_csv, [o.name for o in objects]) if labels_csv else None
    scene, trajs, splits, reaches = build(rec, objects, T, base_frame, cfg, labels,
                                          given.camera if same_frame else None, labels_csv)
    out = Path(out)
    for old in [out / "splits.yaml", out / "reaches.csv"]:
        if old.is_file():
            old.unlink()
    if (out / "trajectories").is_dir():
        shutil.rmtree(out / "trajectories")
    write_dataset(out, scene, trajs, splits)
    (out / "reaches.csv").write_text(reaches_csv(reaches, rec))
    notes = [f"camera transform {base_frame} -> {rec.frame} from {source}",
             f"objects from {'--scene ' + str(scene_yaml) if given else objects_topic}"]
    if rec.dropped_stamps:
        notes.append(f"{rec.dropped_stamps} keypoints messages dropped (stamp not after the previous)")
    return scene, trajs, splits, reaches, notes


# ----------------------------------------------------------------------------- CLI

def _args(p):
    d = SegmentConfig()
    p.add_argument("bag", help="rosbag with the keypoints, scene objects and tf topics")
    p.add_argument("out", help="mrl-1 dataset directory to write")
    p.add_argument("--labels", default=None, metavar="CSV",
                   help="override labels: columns target and id, or target, start and end (s)")
    p.add_argument("--scene", default=None, metavar="SCENE_YAML",
                   help="take the objects (and the camera pose if the bag has no tf) from this scene.yaml")
    p.add_argument("--keypoints-topic", default=KEYPOINTS_TOPIC)
    p.add_argument("--objects-topic", default=OBJECTS_TOPIC)
    p.add_argument("--base-frame", default=None,
                   help="robot base frame (default: --scene's base_frame, else base_link)")
    p.add_argument("--speed-window", type=float, default=d.speed_window_s, metavar="S",
                   help=f"wrist velocity fit window, s (default {d.speed_window_s})")
    p.add_argument("--rest-speed", type=float, default=d.rest_speed, metavar="M_S",
                   help=f"the wrist is at rest below this speed, m/s (default {d.rest_speed})")
    p.add_argument("--min-rest", type=float, default=d.min_rest_s, metavar="S",
                   help=f"a rest lasts at least this long, s (default {d.min_rest_s})")
    p.add_argument("--min-move", type=float, default=d.min_move_s, metavar="S",
                   help=f"shorter motion between rests is noise, s (default {d.min_move_s})")
    p.add_argument("--max-distance", type=float, default=d.max_distance_m, metavar="M",
                   help=f"wrist at rest to the object's box for a label, m (default {d.max_distance_m})")
    p.add_argument("--force", action="store_true", help="write into a non-empty directory")


def _run(a):
    _refuse_existing(a.out, a.force, "output directory")
    try:
        cfg = SegmentConfig(a.speed_window, a.rest_speed, a.min_rest, a.min_move, a.max_distance)
    except ValueError as e:
        raise SystemExit(f"bi-intent export-bag: {e}")
    try:
        scene, trajs, splits, reaches, notes = export_bag(
            a.bag, a.out, a.keypoints_topic, a.objects_topic, a.base_frame, a.scene, a.labels, cfg)
    except ExportBagError as e:
        print(f"bi-intent export-bag: {e}", file=sys.stderr)
        return 2
    for note in notes:
        print(note)
    for r in reaches:
        mark = r.target or "(unlabelled, not written)"
        dist = "" if np.isnan(r.distance_m) else f", rest {r.distance_m:.3f} m from {r.nearest}"
        print(f"{r.id} person {r.person or '-'}: {r.end - r.start} frames -> {mark}{dist}"
              + (f"; {r.note}" if r.note else ""))
    skipped = [r.id for r in reaches if not r.target]
    print(f"wrote {a.out}: {len(trajs)} trajectories (train {len(splits['train'])}, test "
          f"{len(splits['test'])}), fps {scene.fps:g}, objects "
          f"{', '.join(o.name for o in scene.objects)}; {len(skipped)} reaches unlabelled"
          f"{' (' + ', '.join(skipped) + ')' if skipped else ''}; see {Path(a.out) / 'reaches.csv'}")
    return 0


register("export-bag", "turn a recording (rosbag) into a labelled mrl-1 dataset", _args, _run)
