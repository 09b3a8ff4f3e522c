"""Per-frame features of paper section III-A, in the robot base frame.

- head: the face's forward axis from the six face points, by cv2.solvePnP against FACE_MODEL
  (camera-frame points projected to pixels with the scene intrinsics), or, without intrinsics or
  without base_T_camera, by a least-squares rigid fit (Kabsch) of FACE_MODEL to the 3-D points;
  theta_i = angle(head direction, nose -> object i).
- hand orientation: palm normal n from wrist, index MCP and pinky MCP by a cross product (the
  back-of-hand normal, so a palm-down hand has n ~ +z), gamma = angle(n, base z); state flexion if
  gamma < gamma_h, neutral if gamma_h <= gamma < gamma_v, otherwise other.
- hand velocity: the least-squares slope of the observed wrist positions over the last
  `velocity_window_s` seconds (a time, not a frame count: datasets come at 15-120 Hz). A frame's
  velocity is observed only when its samples span a full window (at least 90 % of it, at most
  twice it): right after a dropped detection or at the start there is no velocity, rather than
  a one-frame difference, the noisiest estimate there is. Under `min_speed` the hand counts as
  not moving and velocity is unobserved; beta_i = angle(v, wrist -> object i).
- the head's turn (for the continuous models): the least-squares rate of change of the head
  direction over the last HEAD_TURN_WINDOW_S (rad/s, `turn_speed`) and, per object, the cosine
  between that turn and the way from the head direction toward the object (`turn`): a head that
  sweeps over an object on its way to another is not looking at it, which its angle theta alone
  cannot tell.
- the reach so far (for the continuous models): the wrist's displacement over the last
  `long_window_s` seconds and the largest distance the wrist has been from the reach's start:
  where it last rested (REST_TIME_S within STILL_RADIUS_M) before it left, or its first sample
  since the reset. A live stream holds reach after reach with no reset between them, so the
  start moves to each rest the hand leaves, as each recorded trajectory starts at a rest
  (`reaches_ended` counts the rests left after a reach of at least REACH_MIN_M).
A missing or NaN keypoint makes its modality unobserved for that frame.
"""
import math
from collections import deque

import cv2
import numpy as np

from .dataset import FACE_POINTS

# Face frame: origin at the nose tip, x toward the person's left, y up, z out of the face
# (the head direction). Rounded adult means (outer eye corners ~90 mm apart, mouth ~52 mm wide,
# nose tip to chin ~80 mm, nose tip ~35 mm in front of the eye corners); metres.
FACE_MODEL = {
    "nose": (0.0, 0.0, 0.0),
    "chin": (0.0, -0.075, -0.025),
    "left_eye": (0.045, 0.035, -0.035),
    "right_eye": (-0.045, 0.035, -0.035),
    "left_mouth": (0.026, -0.032, -0.022),
    "right_mouth": (-0.026, -0.032, -0.022),
}
FACE_MODEL_ARRAY = np.array([FACE_MODEL[n] for n in FACE_POINTS], dtype=np.float64)

HAND_STATES = ("flexion", "neutral", "other")
DEFAULT_FEATURE_PARAMS = {
    "gamma_h": math.radians(50.0),   # flexion below, see LIBRARY.md
    "gamma_v": math.radians(130.0),  # neutral below, other above
    "velocity_window_s": 4.0 / 30.0,  # s of wrist samples per velocity (4 frames at 30 FPS)
    "min_speed": 0.25,               # m/s; ~3 sd of the at-rest speed noise at 1.2 m (LIBRARY.md)
    "long_window_s": 0.4,            # s, displacement window of the reach-so-far features
    "hand": "right",                 # working hand (sign of the palm-normal cross product)
    "head_method": "auto",           # auto (pnp with intrinsics, else fit), pnp, fit
}


STILL_RADIUS_M = 0.02   # wrist samples within this of each other count as still
REST_TIME_S = 0.2       # still this long: the hand rests there (a reach starts where it leaves)
LEAVE_RADIUS_M = 2 * STILL_RADIUS_M   # ... and it has left when this far from the rest (not one noisy sample)
REACH_MIN_M = 0.1       # a rest the hand came to from at least this far ended a reach

LEGACY_FPS = 30.0   # model files of version 1 give velocity_window in frames of the 30 FPS camera


def check_feature_params(params):
    """Validated copy of `params` over the defaults. The legacy `velocity_window` (frames, as
    written by earlier versions for the 30 FPS synthetic camera) becomes velocity_window_s."""
    p = dict(DEFAULT_FEATURE_PARAMS)
    params = dict(params)
    if "velocity_window" in params:
        frames = params.pop("velocity_window")
        try:
            frames = int(frames)
        except (TypeError, ValueError):
            raise ValueError(f"velocity_window must be a whole number of frames, got {frames!r}") from None
        if frames < 1:
            raise ValueError("velocity_window must be >= 1 frame")
        params.setdefault("velocity_window_s", frames / LEGACY_FPS)
    for k, v in params.items():
        if k not in p:
            raise ValueError(f"unknown feature parameter {k!r} (known: {', '.join(p)})")
        p[k] = v
    p["gamma_h"], p["gamma_v"] = float(p["gamma_h"]), float(p["gamma_v"])
    if not 0 < p["gamma_h"] < p["gamma_v"] < math.pi:
        raise ValueError(f"need 0 < gamma_h < gamma_v < pi, got {p['gamma_h']}, {p['gamma_v']}")
    for key, lo, hi in (("velocity_window_s", 1e-3, 2.0), ("long_window_s", 1e-3, 5.0), ("min_speed", 0.0, 10.0)):
        try:
            p[key] = float(p[key])
        except (TypeError, ValueError):
            raise ValueError(f"{key} must be a number, got {p[key]!r}") from None
        if not lo <= p[key] <= hi:
            raise ValueError(f"{key} must be in [{lo}, {hi}], got {p[key]}")
    if p["hand"] not in ("right", "left"):
        raise ValueError(f"hand must be 'right' or 'left', got {p['hand']!r}")
    if p["head_method"] not in ("auto", "pnp", "fit"):
        raise ValueError(f"head_method must be auto, pnp or fit, got {p['head_method']!r}")
    return p


def _valid(p):
    """A keypoint as a 3-tuple of floats, or None when missing/NaN."""
    if p is None:
        return None
    try:
        x, y, z = float(p[0]), float(p[1]), float(p[2])
    except (TypeError, IndexError, ValueError):
        return None
    if x - x == 0.0 and y - y == 0.0 and z - z == 0.0:    # False for NaN and +-inf
        return (x, y, z)
    return None


_ROWS = [None, None]   # the last read-only 4 x 4 given to _rows and its rows


def _rows(T):
    """The first three rows of a 4 x 4 as nested float lists. The node passes the same
    read-only array every frame (conversions.MatrixCache): its rows are kept."""
    if T is _ROWS[0]:
        return _ROWS[1]
    rows = np.asarray(T, dtype=float)[:3].tolist()
    if isinstance(T, np.ndarray) and not T.flags.writeable:
        _ROWS[0], _ROWS[1] = T, rows
    return rows


def _move(p, rows):
    """A valid keypoint (a 3-tuple of floats) moved by the 3 x 4 `rows`."""
    (a, b, c, tx), (d, e, f, ty), (g, h, i, tz) = rows
    x, y, z = p
    return (a * x + b * y + c * z + tx, d * x + e * y + f * z + ty, g * x + h * y + i * z + tz)


def _moved(p, rows):
    """A keypoint (as _valid) moved by the 3 x 4 `rows`, or None when missing/NaN."""
    p = _valid(p)
    if p is None or rows is None:
        return p
    return _move(p, rows)


def kabsch_rotation(model, points):
    """Rotation R minimising |R model_c - points_c| (both (k,3), centred internally)."""
    a = model - model.mean(axis=0)
    b = points - points.mean(axis=0)
    u, _, vt = np.linalg.svd(a.T @ b)
    d = np.sign(np.linalg.det(vt.T @ u.T)) or 1.0
    return vt.T @ np.diag([1.0, 1.0, d]) @ u.T


class HeadPose:
    """Head direction (unit, base frame) from the six face points."""

    def __init__(self, camera=None, method="auto"):
        self.camera = camera
        self.method = method
        if camera is not None:
            self.K = np.array([[camera["fx"], 0, camera["cx"]], [0, camera["fy"], camera["cy"]], [0, 0, 1.0]])
            self._intrinsics = (float(camera["fx"]), float(camera["cx"]), float(camera["fy"]), float(camera["cy"]))
        elif method == "pnp":
            raise ValueError("head_method 'pnp' needs camera intrinsics (scene.yaml 'camera')")
        self._img = np.zeros((len(FACE_POINTS), 2))
        self._pts = np.zeros((len(FACE_POINTS), 3))

    def uses_pnp(self, base_T_camera):
        return self.method != "fit" and self.camera is not None and base_T_camera is not None

    def direction(self, face, base_T_camera=None, face_camera=None):
        """face: list of 6 (x,y,z) base-frame tuples in FACE_POINTS order -> unit 3-tuple or None.
        `face_camera`: the same points in the camera frame when the caller has them (the node
        receives them so), which saves moving them back for solvePnP. The solvePnP path is
        written in plain floats around the call (six points: numpy's per-call overhead cost
        more than the arithmetic); test_bi_features checks it against the matrix form."""
        (ax, ay, az), (bx, by, bz) = face[0], face[1]
        # nose and chin 1 cm apart or more: the box is at least that large, no need to build it
        if (ax - bx) ** 2 + (ay - by) ** 2 + (az - bz) ** 2 < 1e-4:
            xs, ys, zs = [p[0] for p in face], [p[1] for p in face], [p[2] for p in face]
            sx, sy, sz = max(xs) - min(xs), max(ys) - min(ys), max(zs) - min(zs)
            if sx * sx + sy * sy + sz * sz < 1e-4:       # < 1 cm: not a face
                return None
        if self.uses_pnp(base_T_camera):
            (r00, r01, r02, tx), (r10, r11, r12, ty), (r20, r21, r22, tz) = _rows(base_T_camera)
            fx, cx, fy, cy = self._intrinsics
            img = self._img
            if face_camera is None:       # camera frame: p_c = R^T (p_b - t)
                face_camera = [(r00 * (x - tx) + r10 * (y - ty) + r20 * (z - tz),
                                r01 * (x - tx) + r11 * (y - ty) + r21 * (z - tz),
                                r02 * (x - tx) + r12 * (y - ty) + r22 * (z - tz)) for x, y, z in face]
            for k, (xc, yc, zc) in enumerate(face_camera):
                if zc <= 1e-6:
                    return None
                img[k, 0] = fx * xc / zc + cx
                img[k, 1] = fy * yc / zc + cy
            try:
                ok, rvec, _ = cv2.solvePnP(FACE_MODEL_ARRAY, img, self.K, None, flags=cv2.SOLVEPNP_SQPNP)
            except cv2.error:
                return None
            if not ok:
                return None
            # the model's z axis in the camera frame (Rodrigues' formula applied to e_z), then
            # in the base frame
            ax, ay, az = rvec.ravel().tolist()
            th = math.sqrt(ax * ax + ay * ay + az * az)
            if th < 1e-12:
                cz = (0.0, 0.0, 1.0)
            else:
                kx, ky, kz = ax / th, ay / th, az / th
                c, sn = math.cos(th), math.sin(th)
                cz = ((1 - c) * kz * kx + sn * ky, (1 - c) * kz * ky - sn * kx, c + (1 - c) * kz * kz)
            d = (r00 * cz[0] + r01 * cz[1] + r02 * cz[2], r10 * cz[0] + r11 * cz[1] + r12 * cz[2],
                 r20 * cz[0] + r21 * cz[1] + r22 * cz[2])
        else:
            pts = self._pts
            pts[:] = face
            d = kabsch_rotation(FACE_MODEL_ARRAY, pts)[:, 2]
        n = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        if not n > 0 or n != n:
            return None
        return (float(d[0] / n), float(d[1] / n), float(d[2] / n))


def angles_to(origin, vec, positions, positions_np=None):
    """Angles (rad) between vec and origin->position for every object position: a list for up
    to 16 objects (plain floats are faster there), an ndarray above."""
    ox, oy, oz = origin
    vx, vy, vz = vec
    vn = math.sqrt(vx * vx + vy * vy + vz * vz)
    if positions_np is not None and len(positions) > 16:
        d = positions_np - np.array(origin)
        c = (d @ np.array(vec)) / (np.sqrt(np.einsum("ij,ij->i", d, d)) * vn + 1e-300)
        return np.arccos(np.clip(c, -1.0, 1.0))
    out = []
    for px, py, pz in positions:
        dx, dy, dz = px - ox, py - oy, pz - oz
        dn = math.sqrt(dx * dx + dy * dy + dz * dz) * vn
        c = (dx * vx + dy * vy + dz * vz) / dn if dn > 0 else 1.0
        out.append(math.acos(-1.0 if c < -1.0 else (1.0 if c > 1.0 else c)))
    return out


class Frame:
    """The features of one frame (plain attributes, cheap to build)."""
    __slots__ = ("t", "head_ok", "head_reason", "head_dir", "nose", "theta", "turn", "turn_speed",
                 "hand_ok", "hand_reason", "gamma", "state", "normal", "wrist",
                 "vel_ok", "vel_reason", "velocity", "speed", "beta", "displacement", "moved")

    def __init__(self, t):
        self.t = t
        self.head_ok = self.hand_ok = self.vel_ok = False
        self.head_reason = self.hand_reason = self.vel_reason = ""
        self.head_dir = self.nose = self.normal = self.wrist = self.velocity = None
        self.theta = self.beta = None
        self.turn = None                # per object, cos(head turn, the way toward it); None: no turn
        self.turn_speed = math.nan      # rad/s, the head direction's rate of change
        self.displacement = None        # wrist motion over the long window (m, base frame)
        self.moved = 0.0                # m, farthest the wrist has been from the reach's start
        self.gamma = math.nan
        self.state = -1
        self.speed = math.nan


class FeatureExtractor:
    """Stateful (velocity history) per-frame feature computation for a fixed object list."""

    def __init__(self, objects, camera=None, **params):
        self.params = check_feature_params(params)
        p = self.params
        self.gamma_h, self.gamma_v = p["gamma_h"], p["gamma_v"]
        self.window, self.min_speed = p["velocity_window_s"], p["min_speed"]
        self.long_window = p["long_window_s"]
        self.palm_sign = 1.0 if p["hand"] == "right" else -1.0
        self.head = HeadPose(camera, p["head_method"])
        # the head's turn (Frame.turn) costs a few us a frame; IntentFilter turns it off for a
        # model that does not read it (ContinuousModel.uses_head_turn)
        self.head_turn = True
        self.set_objects(objects)
        self.reset()

    def set_objects(self, objects):
        self.positions = [tuple(float(v) for v in o.position) for o in objects]
        self.positions_np = np.array(self.positions, dtype=float).reshape(-1, 3)

    def reset(self):
        self._hist = deque()           # (t, wrist) observed samples, the newest span >= window
        self._long = deque()           # the same for the long window
        self._first = None             # the reach's start: the last rest left, or the first sample
        self._moved = 0.0
        self._head = deque()           # (t, head direction) of the last HEAD_TURN_WINDOW_S
        self._still = deque()          # (t, wrist) of the last REST_TIME_S
        self._rest = None              # where the hand rests now (mean of _still), until it leaves
        self.reaches_ended = 0         # rests left after a reach since the reset (IntentFilter watches it)

    def hand_state(self, gamma):
        return 0 if gamma < self.gamma_h else (1 if gamma < self.gamma_v else 2)

    def extract(self, t, points_base, base_T_camera=None, base_T_points=None):
        """One frame's features from {name: xyz or None} keypoints in the base frame, or, with
        `base_T_points` (4 x 4), in the frame it moves to the base (the node's camera frame: only
        the keypoints read here are moved, in plain floats)."""
        f = Frame(t)
        get = points_base.get
        rows = None if base_T_points is None else _rows(base_T_points)
        # head
        face = []
        for name in FACE_POINTS:
            p = _valid(get(name))
            if p is None:
                f.head_reason = f"{name} missing"
                break
            face.append(p)
        if not f.head_reason and self.head.method == "pnp" and base_T_camera is None:
            f.head_reason = "no base_T_camera for solvePnP"
        if not f.head_reason:
            face_camera = None
            if rows is not None:
                if base_T_points is base_T_camera:
                    face_camera = face
                face = [_move(p, rows) for p in face]
            d = self.head.direction(face, base_T_camera, face_camera)
            if d is None:
                f.head_reason = "head pose failed"
            else:
                f.head_ok, f.head_dir, f.nose = True, d, face[0]
                f.theta = angles_to(face[0], d, self.positions, self.positions_np)
                if self.head_turn:
                    self._head_turn(f, t, d)
        # hand orientation
        w = _moved(get("wrist"), rows)
        i = _moved(get("index_mcp"), rows)
        k = _moved(get("pinky_mcp"), rows)
        f.wrist = w
        if w is None or i is None or k is None:
            f.hand_reason = "wrist missing" if w is None else ("index_mcp missing" if i is None else "pinky_mcp missing")
        else:
            ax, ay, az = k[0] - w[0], k[1] - w[1], k[2] - w[2]
            bx, by, bz = i[0] - w[0], i[1] - w[1], i[2] - w[2]
            s = self.palm_sign
            nx, ny, nz = s * (ay * bz - az * by), s * (az * bx - ax * bz), s * (ax * by - ay * bx)
            nn = math.sqrt(nx * nx + ny * ny + nz * nz)
            if nn < 1e-9:
                f.hand_reason = "hand points collinear"
            else:
                f.hand_ok = True
                f.normal = (nx / nn, ny / nn, nz / nn)
                c = nz / nn
                f.gamma = math.acos(-1.0 if c < -1.0 else (1.0 if c > 1.0 else c))
                f.state = self.hand_state(f.gamma)
        # hand velocity and the reach so far
        if w is None:
            f.vel_reason = "wrist missing"
        else:
            self._velocity(f, t, w)
        f.moved = self._moved
        return f

    def _head_turn(self, f, t, d):
        """f.turn_speed and f.turn from the head directions of the last HEAD_TURN_WINDOW_S
        (only over a full window of samples, as the velocity)."""
        hist = self._head
        if hist and (not t > hist[-1][0] or t - hist[-1][0] > 2.0 * HEAD_TURN_WINDOW_S):
            hist.clear()                  # time went back, or a long gap: the old samples are stale
        hist.append((t, d))
        _trim(hist, t, HEAD_TURN_WINDOW_S)
        span = t - hist[0][0]
        if len(hist) < 2 or span < FULL_WINDOW * HEAD_TURN_WINDOW_S or span > 2.0 * HEAD_TURN_WINDOW_S:
            return
        wx, wy, wz = _slope(hist)
        dx, dy, dz = d
        wd = wx * dx + wy * dy + wz * dz          # the part along d (a unit vector's rate is normal to it)
        wx, wy, wz = wx - wd * dx, wy - wd * dy, wz - wd * dz
        sp = math.sqrt(wx * wx + wy * wy + wz * wz)
        f.turn_speed = sp
        if not sp > 0:
            return
        nx, ny, nz = f.nose
        out = []
        for (px, py, pz), th in zip(self.positions, f.theta):
            ux, uy, uz = px - nx, py - ny, pz - nz
            un = math.sqrt(ux * ux + uy * uy + uz * uz)
            sn = math.sin(th)
            c = (wx * ux + wy * uy + wz * uz) / (un * sp * sn) if un > 0 and sn > 1e-6 else 0.0
            out.append(-1.0 if c < -1.0 else (1.0 if c > 1.0 else c))
        f.turn = out

    def _velocity(self, f, t, w):
        hist, long = self._hist, self._long
        if hist and not t > hist[-1][0]:
            f.vel_reason = "time did not advance"
            hist.clear()
            long.clear()
            self._still.clear()
        elif hist and t - hist[-1][0] > max(2.0 * self.window, self.long_window):
            hist.clear()                  # a long gap: the old samples are stale
            long.clear()
            self._still.clear()
        hist.append((t, w))
        long.append((t, w))
        _trim(hist, t, self.window)
        _trim(long, t, self.long_window)
        self._track_rest(t, w)
        fx, fy, fz = self._first
        d = math.sqrt((w[0] - fx) ** 2 + (w[1] - fy) ** 2 + (w[2] - fz) ** 2)
        if d > self._moved:
            self._moved = d
        if len(long) >= 2:
            t0, w0 = long[0]
            f.displacement = (w[0] - w0[0], w[1] - w0[1], w[2] - w0[2])
        if f.vel_reason:
            return
        span = t - hist[0][0]
        if len(hist) < 2:
            f.vel_reason = "no wrist history"
            return
        if span < FULL_WINDOW * self.window:
            f.vel_reason = "window not full"
            return
        if span > 2.0 * self.window:
            f.vel_reason = "wrist history gap"
            return
        vx, vy, vz = _slope(hist)
        sp = math.sqrt(vx * vx + vy * vy + vz * vz)
        f.speed, f.velocity = sp, (vx, vy, vz)
        if sp < self.min_speed:
            f.vel_reason = "hand not moving"
        else:
            f.vel_ok = True
            f.beta = angles_to(w, f.velocity, self.positions, self.positions_np)

    def _track_rest(self, t, w):
        """Keep the reach's start: the rest the wrist has just left (see the module docstring)."""
        still = self._still
        still.append((t, w))
        _trim(still, t, REST_TIME_S)
        r2 = STILL_RADIUS_M * STILL_RADIUS_M
        wx, wy, wz = w
        if self._first is None:
            self._first = w
        if t - still[0][0] >= FULL_WINDOW * REST_TIME_S:
            sx = sy = sz = 0                # every sample within r of the newest: at rest there
            for _, (px, py, pz) in still:
                if (px - wx) ** 2 + (py - wy) ** 2 + (pz - wz) ** 2 > r2:
                    break
                sx += px
                sy += py
                sz += pz
            else:
                n = len(still)
                self._rest = (sx / n, sy / n, sz / n)
                return
        if self._rest is not None:
            rx, ry, rz = self._rest
            if (wx - rx) ** 2 + (wy - ry) ** 2 + (wz - rz) ** 2 > LEAVE_RADIUS_M * LEAVE_RADIUS_M:
                if self._moved >= REACH_MIN_M:
                    self.reaches_ended += 1
                self._first, self._moved, self._rest = self._rest, 0.0, None   # the hand left its rest


HEAD_TURN_WINDOW_S = 0.2   # s of head directions per turn rate (a head turn takes 0.3-0.5 s)
FULL_WINDOW = 0.9   # a window counts as full at 90 % of its span (timestamps jitter)


def _trim(hist, t, window):
    """Drop the oldest samples while the next one still spans a full `window` back from t."""
    while len(hist) > 2 and t - hist[1][0] >= FULL_WINDOW * window:
        hist.popleft()


def _slope(hist):
    """Least-squares velocity (m/s) of the (t, point) samples."""
    n = len(hist)
    if n == 2:
        (t0, a), (t1, b) = hist
        dt = t1 - t0
        return (b[0] - a[0]) / dt, (b[1] - a[1]) / dt, (b[2] - a[2]) / dt
    tm = sum(s[0] for s in hist) / n
    sxx = sx = sy = sz = 0.0
    for ts, p in hist:
        d = ts - tm
        sxx += d * d
        sx += d * p[0]
        sy += d * p[1]
        sz += d * p[2]
    return sx / sxx, sy / sxx, sz / sxx
