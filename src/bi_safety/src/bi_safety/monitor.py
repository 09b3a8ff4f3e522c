"""The speed and separation monitor's cycle: keypoints and joint state in, speed scale out.

    mon = SsmMonitor(SsmParams())
    mon.observe(stamp, points)          # each keypoints frame (base frame, name -> xyz/None/NaN)
    out = mon.step(t, q, dq)            # each cycle: out.scale in [0, 1], out.stop, out.reason
                                        # (state_age=: how old q, dq are, adds to S_r)

Every arm capsule is checked with its own S, directed speed v_r and S_p (bi_safety.separation);
the output's S, S_p and terms are those of the capsule that limits (the smallest S - S_p less
its closing below), the scale the smallest over the capsules.

What means stop (scale 0, a protective stop held until it is clear again):

- S - S_p <= (2 v_h + v_r) dt + 2 max(0, R - R_prev): the gap could close below S_p before the
  next cycle (dt: the time since the previous cycle). The person's part is twice v_h dt: in one
  cycle the hand may come v_h dt closer while the face keypoints miss a frame, and that age
  adds another v_h dt to S_h. R = S_r + S_s + v_h T_s is the part of S_p
  that grows with the arm's speed; while the arm speeds up (after a resume, say) it grows from
  cycle to cycle, and its last rise, doubled, is what it may add by the next one (R grows about
  with the square of the speed). At S_p + slow_zone and beyond the scale is 1, in between
  linear;
- NaN or infinite joint positions or velocities, NaN in the person's capsules;
- an input fault reported upstream within the last `stale_after` s (`fault()`: a keypoints frame
  that arrived but could not be used, e.g. no transform into the base frame: the person may be
  anywhere);
- the person lost (no keypoint of the face or wrist for `stale_after` s: stale keypoints, a
  missing transform upstream, a detector that stopped) while last seen within `reach_radius`
  of the arm's base; after `lost_hold` s unseen the person is taken to have left.

A NaN keypoint in a frame is an unobserved keypoint: the body keeps its last value
(bi_person.body) and the age of the oldest keypoint in use lengthens the person's term
S_h = v_h (T_r + T_s + age), so old data costs distance instead of being trusted.

Resume: S - S_p(at rest) >= resume_margin without interruption for hold_time.
"""
from collections import deque
from dataclasses import dataclass, field

import numpy as np
from bi_person.body import FACE, PersonModel

from bi_safety.params import SsmParams
from bi_safety.separation import (ArmModel, SafetyInputError, protective_distance, speed_scale,
                                  stop_time)

MOVING_JOINT_SPEED = 0.01     # rad/s: below this on every joint the arm is at rest


@dataclass
class MonitorOutput:
    t: float
    scale: float                 # 0..1, the speed scale to apply
    stop: bool                   # a protective stop is in force
    state: str                   # "clear" | "reduced" | "stop"
    reason: str                  # why (empty when clear)
    S: float = float("inf")      # separation distance, m
    S_p: float = float("nan")    # protective separation distance at the current speeds, m
    margin: float = float("inf")  # S - S_p, m
    moving: bool = False         # the arm moved this cycle (the margin is checked while it does)
    first_sight: bool = False    # the first cycle with this person after none was tracked
    terms: dict = field(default_factory=dict)
    arm_link: str = ""
    person_part: str = ""
    arm_point: tuple = None
    person_point: tuple = None


class SsmMonitor:
    def __init__(self, params=None, arm=None, hand="right", facing=(-1.0, 0.0, 0.0)):
        self.p = params or SsmParams()
        self.arm = arm or ArmModel()
        self.body = PersonModel(hand, facing)
        self.reset()

    def reset(self):
        self.body.reset()
        self._seen = {}                  # keypoint -> stamp last observed
        self._caps = None
        self._history = deque()          # (stamp, capsule end points (2K, 3))
        self._tracked_speed = 0.0
        self._last_seen_in_reach = False
        self._last_seen = None
        self._stopped = False
        self._clear_since = None
        self._last_t = None
        self._last_R = None              # per arm capsule, S_r + S_s + v_h T_s of the last cycle
        self._fresh = False              # a person appeared since the last cycle
        self._fault = None               # (stamp, reason) of the last input fault
        self.stops = 0

    # ------------------------------------------------------------------ inputs
    def observe(self, stamp, points):
        """A keypoints frame measured at `stamp` (s), base frame; NaN/None: not observed."""
        stamp = float(stamp)
        was_tracked = self._caps is not None and self._age(stamp) <= self.p.stale_after
        valid = {}
        for name, p in (points or {}).items():
            if p is None:
                continue
            p = np.asarray(p, float)
            if p.shape == (3,) and np.all(np.isfinite(p)):
                valid[name] = p
                self._seen[name] = max(stamp, self._seen.get(name, -np.inf))
        if not valid:
            return
        caps = self.body.update(valid)
        if caps is None:
            return
        self._fresh = self._fresh or not was_tracked
        self._caps = caps
        ends = np.array([x for c in caps for x in (c.a, c.b)])
        self._history.append((stamp, ends))
        while len(self._history) > 2 and self._history[1][0] <= stamp - self.p.tracked_speed_window:
            self._history.popleft()
        s0, e0 = self._history[0]
        if stamp - s0 > 1e-6 and e0.shape == ends.shape:
            self._tracked_speed = float(np.max(np.linalg.norm(ends - e0, axis=1)) / (stamp - s0))
        self._last_seen = stamp
        self._last_seen_in_reach = self._within_reach(caps)

    def fault(self, stamp, reason):
        """A keypoints frame arrived at `stamp` but could not be used (`reason`): stop until
        `stale_after` s have passed without another fault."""
        self._fault = (float(stamp), str(reason))

    def _within_reach(self, caps):
        return min(float(min(np.linalg.norm(c.a), np.linalg.norm(c.b))) - c.radius
                   for c in caps) <= self.p.reach_radius

    def _age(self, t):
        """Age (s) of the oldest keypoint the body is built from (the newest face point, the
        wrist), or inf when one of them was never seen."""
        face = max((self._seen[n] for n in FACE if n in self._seen), default=-np.inf)
        wrist = self._seen.get("wrist", -np.inf)
        return t - min(face, wrist)

    def person_speed(self):
        v = self.p.human_speed
        if self.p.use_tracked_speed:
            v = max(v, self._tracked_speed)
        return v

    # ------------------------------------------------------------------ cycle
    def step(self, t, q, dq, state_age=0.0):
        """One cycle at time t with the arm's joint positions q and velocities dq, measured
        state_age s before t."""
        t = float(t)
        dt = 0.0 if self._last_t is None else max(0.0, t - self._last_t)
        self._last_t = t
        try:
            q = np.asarray(q, float)
            dq = np.asarray(dq, float)
            moving = bool(np.all(np.isfinite(dq)) and np.max(np.abs(dq)) > MOVING_JOINT_SPEED)
            if self._fault is not None and t - self._fault[0] <= self.p.stale_after:
                self.arm.capsules(q)               # a bad joint state is named first
                stop_time(dq, self.p)
                return self._stop(t, moving, f"bad input: {self._fault[1]}")
            age = self._age(t)
            if self._caps is None or age > self.p.stale_after:
                # no usable person: stop when they were last seen within reach, not long ago
                self._last_R = None
                self.arm.capsules(q)               # still validates the joint state
                protective_distance(0.0, 0.0, dq, self.p)
                unseen = np.inf if self._last_seen is None else t - self._last_seen
                if self._last_seen_in_reach and unseen <= self.p.lost_hold + self.p.stale_after:
                    return self._stop(t, moving, f"person lost {unseen:.2f} s ago, last seen "
                                      f"within {self.p.reach_radius:g} m of the arm")
                return self._clear(t, MonitorOutput(t, 1.0, False, "clear", "", moving=moving))
            sep = self.arm.separation(q, dq, self._caps)
            v_h = self.person_speed()
            age = max(age, 0.0)
            rest = protective_distance(v_h, 0.0, dq, self.p, age=age, state_age=state_age)
        except SafetyInputError as exc:
            return self._stop(t, False, f"bad input: {exc}")
        # per arm capsule: S_p = the at-rest part (S_h with the common T_s, C, Z_d, Z_r) plus
        # its own v_r x (T_r + state age + f T_s); R: the part that grows with the arm's speed
        per_v = self.p.reaction_time + state_age + self.p.stop_distance_factor * rest.T_s
        S_p_all = rest.S_p + sep.speeds * per_v
        margins = sep.gaps - S_p_all
        R = sep.speeds * per_v + v_h * rest.T_s
        rise = (np.zeros_like(R) if self._last_R is None or self._last_R.shape != R.shape
                else np.maximum(0.0, R - self._last_R))
        self._last_R = R
        closing = (2.0 * v_h + sep.speeds) * dt + 2.0 * rise
        i = int(np.argmin(margins - closing))        # the arm part that limits
        lim = sep.pair(i)
        terms = protective_distance(v_h, lim.robot_speed, dq, self.p, age=age,
                                    state_age=state_age)
        S_p, margin = terms.S_p, lim.distance - terms.S_p
        out = MonitorOutput(t, 0.0, False, "", "", S=lim.distance, S_p=S_p, margin=margin,
                            moving=moving, first_sight=self._fresh, terms=terms.as_dict(),
                            arm_link=lim.arm_link, person_part=lim.person_part,
                            arm_point=tuple(lim.arm_point), person_point=tuple(lim.person_point))
        self._fresh = False
        if margin <= closing[i]:
            return self._stop(t, moving, f"S - S_p = {margin:.3f} m <= {closing[i]:.3f} m "
                              f"({lim.arm_link} / {lim.person_part})", out)
        if self._stopped:
            at_rest = protective_distance(v_h, 0.0, np.zeros(6), self.p, age=age).S_p
            if sep.distance - at_rest < self.p.resume_margin:
                self._clear_since = None
                return self._stop(t, moving, f"holding: S - S_p(at rest) = "
                                  f"{sep.distance - at_rest:.3f} m < {self.p.resume_margin:g} m",
                                  out, new=False)
            if self._clear_since is None:
                self._clear_since = t
            if t - self._clear_since < self.p.hold_time:
                return self._stop(t, moving, f"holding: clear for {t - self._clear_since:.2f} s "
                                  f"of {self.p.hold_time:g} s", out, new=False)
            self._stopped = False
        out.scale = min(speed_scale(g, sp, self.p.slow_zone) for g, sp in zip(sep.gaps, S_p_all))
        out.state = "clear" if out.scale >= 1.0 else "reduced"
        out.reason = "" if out.scale >= 1.0 else f"S - S_p = {margin:.3f} m within the slow zone"
        return out

    def _stop(self, t, moving, reason, out=None, new=True):
        if not self._stopped and new:
            self.stops += 1
        if new or not self._stopped:
            self._clear_since = None
        self._stopped = True
        out = out or MonitorOutput(t, 0.0, True, "stop", reason, moving=moving)
        out.scale, out.stop, out.state, out.reason = 0.0, True, "stop", reason
        return out

    def _clear(self, t, out):
        """No person to keep away from: a held stop still needs its hold time."""
        if self._stopped:
            if self._clear_since is None:
                self._clear_since = t
            if t - self._clear_since < self.p.hold_time:
                return self._stop(t, out.moving, f"holding: clear for {t - self._clear_since:.2f} s "
                                  f"of {self.p.hold_time:g} s", out, new=False)
            self._stopped = False
        return out
