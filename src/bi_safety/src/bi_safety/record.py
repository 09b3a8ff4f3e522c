"""The monitor's figures over an episode or a demo run (one home for the benchmark and the report).

- ssm_min_margin_m: the smallest S - S_p over the cycles in which the arm moved (the check: it
  must not be negative with the monitor on). With the arm at rest under a protective stop the
  robot cannot close the gap, and a person may come as close as they like; those cycles are
  counted apart (min_separation_at_rest_m). Nor does the check count a person who appears
  already inside S_p (the replayed person of hrc-bench pops up at the start of their reach, with
  no approach the monitor could see): from that first sight until the stop it causes is lifted
  the margins go to first_sight_margin_m instead;
- protective_stops: stops begun (a stop held through several causes counts once);
- reduced_speed_time_s: time with a scale below 1 (stops included); stopped_time_s: scale 0;
  of the stopped time, lost_person_stop_time_s was for a person lost within reach (the replayed
  person vanishes when they leave: `lost_hold` + `hold_time` each time) and
  first_sight_stop_time_s for a first-sight transient.

`combine` sums the summaries of several episodes or demo cases into one.
"""
import math
import statistics


class SsmRecord:
    def __init__(self):
        self.min_margin = math.inf
        self.min_margin_any = math.inf
        self.min_separation_at_rest = math.inf
        self.min_first_sight = math.inf
        self.first_sight_stops = 0
        self._transient = False
        self.stops = 0
        self.reduced = 0.0
        self.stopped = 0.0
        self.cycles = 0
        self.lost_stopped = 0.0
        self.first_sight_stopped = 0.0
        self._was_stopped = False

    def add(self, out, dt):
        """One monitor output (bi_safety.monitor.MonitorOutput) that held for dt s."""
        self.cycles += 1
        if out.first_sight and out.stop:
            self._transient = True
            self.first_sight_stops += 1
        elif not out.stop:
            self._transient = False
        if math.isfinite(out.margin):
            self.min_margin_any = min(self.min_margin_any, out.margin)
            if not out.moving:
                self.min_separation_at_rest = min(self.min_separation_at_rest, out.S)
            if self._transient:
                self.min_first_sight = min(self.min_first_sight, out.margin)
            elif out.moving:
                self.min_margin = min(self.min_margin, out.margin)
        if out.stop and not self._was_stopped:
            self.stops += 1
        self._was_stopped = out.stop
        if out.scale < 1.0:
            self.reduced += dt
        if out.scale <= 0.0:
            self.stopped += dt
            if out.reason.startswith("person lost"):
                self.lost_stopped += dt
            elif self._transient:
                self.first_sight_stopped += dt

    def summary(self):
        def num(x):
            return float(x) if math.isfinite(x) else None
        return {"ssm_min_margin_m": num(self.min_margin),
                "ssm_min_margin_any_m": num(self.min_margin_any),
                "min_separation_at_rest_m": num(self.min_separation_at_rest),
                "first_sight_margin_m": num(self.min_first_sight),
                "first_sight_stops": int(self.first_sight_stops),
                "protective_stops": int(self.stops),
                "reduced_speed_time_s": float(self.reduced),
                "stopped_time_s": float(self.stopped),
                "lost_person_stop_time_s": float(self.lost_stopped),
                "first_sight_stop_time_s": float(self.first_sight_stopped)}


def combine(summaries):
    """One summary over several SsmRecord summaries (episodes, cases): the smallest margins,
    the summed counts and times, the median reduced-speed time; {} for none."""
    summaries = list(summaries)
    if not summaries:
        return {}

    def smallest(key):
        vals = [s[key] for s in summaries if s[key] is not None]
        return float(min(vals)) if vals else None

    def total(key):
        return sum(s[key] for s in summaries)

    return {"ssm_min_margin_m": smallest("ssm_min_margin_m"),
            "ssm_min_margin_any_m": smallest("ssm_min_margin_any_m"),
            "min_separation_at_rest_m": smallest("min_separation_at_rest_m"),
            "first_sight_margin_m": smallest("first_sight_margin_m"),
            "first_sight_stops": int(total("first_sight_stops")),
            "protective_stops": int(total("protective_stops")),
            "reduced_speed_time_s": float(total("reduced_speed_time_s")),
            "reduced_speed_time_median_s": float(statistics.median(
                s["reduced_speed_time_s"] for s in summaries)),
            "stopped_time_s": float(total("stopped_time_s")),
            "lost_person_stop_time_s": float(total("lost_person_stop_time_s")),
            "first_sight_stop_time_s": float(total("first_sight_stop_time_s"))}
