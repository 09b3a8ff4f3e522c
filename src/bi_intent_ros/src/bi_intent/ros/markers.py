"""rviz markers of the intent posterior: the objects coloured by their probability, a text with
each probability above its object, and arrows for the head ray, the palm normal and the hand
velocity. Everything is in the base frame.

Namespaces and ids are fixed (object markers use the object's index in the current list), so a
new array replaces the previous one in rviz. When the object set changes, or the node clears
its display, the array starts with a DELETEALL marker (empty ns, valid frame_id: rviz 1 clears
the whole display with it). An arrow whose modality was unobserved this frame is DELETEd, so no
stale arrow lingers.

A large scene (more than `MarkerStyle.detail_max_objects` objects) is drawn compactly: all
objects as one CUBE_LIST (id 0 of `objects`, a colour per object, the median object size) and
texts for the `top_texts` most probable objects only. Two thousand single markers cost the node
tens of milliseconds per frame to build and serialise (measured by bench_node_cost.py), more
than a camera frame, and a thousand labels are unreadable anyway.
"""
from dataclasses import dataclass

import numpy as np
from geometry_msgs.msg import Point, Quaternion, Vector3
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

NS_OBJECTS = "objects"
NS_PROBABILITY = "probability"
ARROW_NS = {"head": "head_ray", "hand_orientation": "palm_normal", "hand_velocity": "velocity"}
ARROW_COLOURS = {"head": (0.9, 0.2, 0.2), "hand_orientation": (0.9, 0.2, 0.9),
                 "hand_velocity": (0.1, 0.8, 0.9)}


@dataclass
class MarkerStyle:
    head_ray_length: float = 0.8        # m
    palm_normal_length: float = 0.15    # m
    velocity_length: float = 0.3        # m, the arrow shows the direction only
    text_height: float = 0.05           # m
    default_object_size: float = 0.08   # m, used where an object's size is zero or missing
    detail_max_objects: int = 50        # above this, one CUBE_LIST and the top texts only
    top_texts: int = 5                  # texts drawn in the compact form


def _set_xyz(v, xyz):
    v.x, v.y, v.z = float(xyz[0]), float(xyz[1]), float(xyz[2])


def _colour(rgb, a=1.0):
    return ColorRGBA(float(rgb[0]), float(rgb[1]), float(rgb[2]), float(a))


def probability_colour(p, predicted):
    """Grey (p=0) to green (p=1); the predicted object is opaque, others half transparent."""
    p = float(np.clip(p, 0.0, 1.0)) if np.isfinite(p) else 0.0
    return _colour((0.6 * (1 - p), 0.6 + 0.4 * p, 0.6 * (1 - p)), 0.95 if predicted else 0.5)


class MarkerBuilder:
    """Builds the MarkerArray of one posterior; remembers the last object set to clear stale
    object markers when it changes."""

    def __init__(self, frame_id, style=None):
        if not frame_id:
            raise ValueError("MarkerBuilder needs a non-empty frame_id (rviz drops markers without one)")
        self.frame_id = frame_id
        self.style = style or MarkerStyle()
        self._last_names = None
        self._cache = {}

    def _marker(self, ns, mid, mtype, stamp, action=Marker.ADD):
        """A Marker with the given identity, reused from the previous array (rospy serialises
        on publish, so reusing the objects is safe and saves most of the building time)."""
        key = (ns, mid, mtype, action)
        m = self._cache.get(key)
        if m is None:
            m = Marker()
            m.header.frame_id = self.frame_id
            m.ns, m.id, m.type, m.action = ns, mid, mtype, action
            m.pose.orientation = Quaternion(0.0, 0.0, 0.0, 1.0)
            m.scale = Vector3(1.0, 1.0, 1.0)
            m.color = _colour((1, 1, 1))
            self._cache[key] = m
        m.header.stamp = stamp
        return m

    def delete_all(self, stamp):
        return self._marker("", 0, Marker.ARROW, stamp, Marker.DELETEALL)

    def clear(self, stamp):
        """A MarkerArray that removes everything this builder drew."""
        self._last_names = None
        return MarkerArray(markers=[self.delete_all(stamp)])

    def objects(self, objects, stamp, probabilities=None, predicted=""):
        """Object bodies and probability texts (probabilities None: names only, grey)."""
        out = []
        names = [o.name for o in objects]
        if names != self._last_names:
            out.append(self.delete_all(stamp))
            self._last_names = names
        s = self.style
        if len(objects) > s.detail_max_objects:
            return out + self._compact(objects, stamp, probabilities, predicted)
        for i, o in enumerate(objects):
            p = None if probabilities is None else float(probabilities[i])
            size = np.asarray(o.size if o.size is not None else np.zeros(3), dtype=float)
            size = np.where((size > 0) & np.isfinite(size), size, s.default_object_size)
            body = self._marker(NS_OBJECTS, i, Marker.CUBE, stamp)
            _set_xyz(body.pose.position, o.position)
            _set_xyz(body.scale, size)
            body.color = probability_colour(0.0 if p is None else p, o.name == predicted)
            out.append(body)
            text = self._marker(NS_PROBABILITY, i, Marker.TEXT_VIEW_FACING, stamp)
            top = np.asarray(o.position, dtype=float) + (0, 0, size[2] / 2 + 1.5 * s.text_height)
            _set_xyz(text.pose.position, top)
            # rviz reads only scale.z of a text; x, y non-zero keep its zero-scale check quiet
            _set_xyz(text.scale, (s.text_height,) * 3)
            text.text = o.name if p is None else f"{o.name} {p:.2f}"
            out.append(text)
        return out

    def _sizes(self, objects):
        size = np.array([o.size if o.size is not None else np.zeros(3) for o in objects], float)
        return np.where((size > 0) & np.isfinite(size), size, self.style.default_object_size)

    def _compact(self, objects, stamp, probabilities, predicted):
        """The large-scene form: one CUBE_LIST for every object, texts for the most probable."""
        s = self.style
        cubes = self._marker(NS_OBJECTS, 0, Marker.CUBE_LIST, stamp)
        if getattr(self, "_compact_for", None) is not objects:   # a new object list
            self._compact_for = objects
            sizes = self._sizes(objects)
            self._compact_tops = [np.asarray(o.position, float) + (0, 0, sz[2] / 2 + 1.5 * s.text_height)
                                  for o, sz in zip(objects, sizes)]
            cubes.points = [Point(*(float(v) for v in o.position)) for o in objects]
            _set_xyz(cubes.scale, np.median(sizes, axis=0))
        p = np.zeros(len(objects)) if probabilities is None else np.asarray(probabilities, float)
        p = np.where(np.isfinite(p), np.clip(p, 0.0, 1.0), 0.0)
        names = [o.name for o in objects]
        cubes.colors = [ColorRGBA(0.6 * (1 - x), 0.6 + 0.4 * x, 0.6 * (1 - x), 0.5) for x in p.tolist()]
        if predicted in names:
            cubes.colors[names.index(predicted)].a = 0.95
        out = [cubes]
        top = np.argsort(-p, kind="stable")[:s.top_texts] if probabilities is not None else []
        for rank, i in enumerate(top):
            text = self._marker(NS_PROBABILITY, rank, Marker.TEXT_VIEW_FACING, stamp)
            _set_xyz(text.pose.position, self._compact_tops[i])
            _set_xyz(text.scale, (s.text_height,) * 3)
            text.text = f"{names[i]} {p[i]:.2f}"
            out.append(text)
        return out

    def arrow(self, modality, origin, vector, stamp):
        """An arrow from origin along vector's direction, or a DELETE when either is missing."""
        ns = ARROW_NS[modality]
        ok = (origin is not None and vector is not None and np.all(np.isfinite(origin))
              and np.all(np.isfinite(vector)) and np.linalg.norm(vector) > 1e-12)
        if not ok:
            return self._marker(ns, 0, Marker.ARROW, stamp, Marker.DELETE)
        length = {"head": self.style.head_ray_length,
                  "hand_orientation": self.style.palm_normal_length,
                  "hand_velocity": self.style.velocity_length}[modality]
        o = np.asarray(origin, dtype=float)
        d = np.asarray(vector, dtype=float)
        tip = o + length * d / np.linalg.norm(d)
        m = self._marker(ns, 0, Marker.ARROW, stamp)
        if len(m.points) != 2:
            m.points = [Point(), Point()]
            _set_xyz(m.scale, (0.015, 0.03, 0.04))  # shaft diameter, head diameter, head length
            m.color = _colour(ARROW_COLOURS[modality])
        _set_xyz(m.points[0], o)
        _set_xyz(m.points[1], tip)
        return m

    def build(self, posterior, objects, stamp):
        """MarkerArray for one posterior over `objects` (same order as posterior.names)."""
        markers = self.objects(objects, stamp, posterior.probabilities, posterior.predicted)
        by_modality = {ev.modality: ev for ev in posterior.evidence}
        for modality in ARROW_NS:
            ev = by_modality.get(modality)
            if ev is None or not ev.observed:
                markers.append(self.arrow(modality, None, None, stamp))
            else:
                markers.append(self.arrow(modality, ev.origin, ev.vector, stamp))
        return MarkerArray(markers=markers)


class MarkerThrottle:
    """Whether a frame's marker array is due: at most `rate` arrays per second of stamps
    (0 = every frame). rviz redraws at its own pace, and an array of 2n + 3 markers costs the
    node milliseconds at hundreds of objects, so the posterior goes out every frame and the
    markers at this rate. A stamp going back (a new replay, a restarted clock) is due at once."""

    def __init__(self, rate):
        self.period = 1.0 / rate if rate > 0 else 0.0
        self.last = None

    def due(self, stamp):
        if self.period <= 0 or self.last is None or stamp < self.last \
                or stamp - self.last >= self.period * 0.999:
            self.last = stamp
            return True
        return False

    def reset(self):
        self.last = None
