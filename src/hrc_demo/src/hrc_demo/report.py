"""The episode's record and its report (out/demo/report.json, report.md, posterior plot).

`EpisodeRecord` collects, per case of the scenario, what the recorder saw; no ROS here, so the
ROS episode node and tests feed it the same way. Definitions:

- robot_person_collisions: number of contact onsets, i.e. times the simulator's contact count
  (pybullet getClosestPoints <= 0 between the arm, or the object it holds, and the person's
  capsules) went from 0 to > 0; contact_samples counts the status samples with contact.
- min_clearance_m: smallest simulator clearance seen while the person was present.
- intent_accuracy_pct: per posterior message, predicted target == the ground truth of that
  frame, over frames whose ground truth is not empty; `null` with `intent_accuracy_reason`
  when there is no such frame.
- every figure of a case comes from that case alone: a posterior whose keypoints are stamped
  before the case started, or a replan whose cause is, belongs to an earlier case (a message
  still in flight at the switch) and is left out of the case's accuracy, replans and reaction
  times; they are counted in `posteriors_from_previous_case` and
  `replans_caused_by_previous_case`.
- replans: the executive's new motions caused by the person: a new obstacle cut the motion in
  progress (the stamp of its keypoints message is the cause), or the task sequence dropped the
  subtask being executed (task adaptation: the cause is the keypoints stamp of the last
  posterior the recorder saw before task_node's state change, the posterior that made it).
- reaction time: per replan, the ROS time the simulator started following the new trajectory
  minus its cause stamp (`reaction_time_*`). `reaction_time_prediction_change_*` keeps the replans whose keypoints
  message is one that changed the predicted target. Retries after a planner failure are not
  reactions and are left out.
- reaction stages: per replan, when each stage of the chain had the cause (ROS times given by
  the recorder, see REACTION_STAGES), as ms since the cause stamp (`reaction_stages_ms`), and
  over all replans the median / p99 / max of each stage's own share, the time from the stage
  before it (`reaction_stage_breakdown_ms`): where the reaction time goes. `executive_cpu_ms`
  beside them is not a stage: the executive thread's CPU time from `executive_start` to the
  sending (against the `sent` share: its own work, the rest waiting for a CPU).
- the speed and separation monitor's figures when it ran (safety/status, bi_safety.record):
  ssm_min_margin_m (smallest S - S_p while the arm moved), protective_stops,
  reduced_speed_time_s; None without a monitor.
"""
import json
import math
import pathlib
from dataclasses import dataclass, field

import numpy as np

REPORT_KEYS = ("task_completed", "objects_moved_by_robot", "objects_moved_by_person",
               "robot_person_collisions", "min_clearance_m", "replans",
               "planning_time_median_ms", "intent_accuracy_pct", "reaction_time_median_ms",
               "reaction_time_p99_ms", "wall_time_s", "ssm_min_margin_m", "protective_stops",
               "reduced_speed_time_s")
SSM_KEYS = ("ssm_min_margin_m", "protective_stops", "reduced_speed_time_s", "stopped_time_s",
            "first_sight_stops", "min_separation_at_rest_m")
MAX_STATUS_GAP = 0.1    # s: a longer gap between monitor statuses counts as this long


# the chain from the keypoints message to the simulator, in order; a replan carries the stages
# its trigger passes through (an obstacle replan has no posterior nor task state)
REACTION_STAGES = (
    "posterior",       # the recorder got the intent posterior of the cause keypoints
    "task_state",      # task_node published the state change (TaskState.header.stamp)
    "obstacle",        # ... or the executive got the virtual obstacle of the cause keypoints
    "executive_rx",    # the executive node got the TaskState
    "executive_start", # the executive's state machine began on it
    "sent",            # the executive published the new trajectory (its header.stamp)
    "sim",             # the simulator started following it (SimStatus.trajectory_received)
)


def _pct(values, q):
    return float(np.percentile(values, q)) if len(values) else None


@dataclass
class CaseRecord:
    name: str
    person_target: str
    sequence: list
    t_start: float = 0.0
    t_end: float = 0.0
    posterior_t: list = field(default_factory=list)
    posterior_p: list = field(default_factory=list)     # rows aligned with names
    names: list = field(default_factory=list)
    predicted: list = field(default_factory=list)
    truth: list = field(default_factory=list)
    change_stamps: list = field(default_factory=list)   # keypoint stamps that changed the prediction
    clearances: list = field(default_factory=list)
    contact_samples: int = 0
    contact_onsets: int = 0
    contact_parts: set = field(default_factory=set)
    _in_contact: bool = False
    replans: list = field(default_factory=list)         # (t, cause stamp, traj stamp)
    replan_triggers: list = field(default_factory=list)  # "obstacle" or "task" per replan
    replan_stages: list = field(default_factory=list)    # {stage: ROS time} per replan
    planning_times: list = field(default_factory=list)
    plan_failures: int = 0
    received: dict = field(default_factory=dict)        # traj stamp -> received time
    moved_by_robot: list = field(default_factory=list)
    moved_by_person: list = field(default_factory=list)
    taken_by_person: list = field(default_factory=list)
    done_by_robot: list = field(default_factory=list)
    finished: bool = False
    snapshots: list = field(default_factory=list)
    events: list = field(default_factory=list)          # the executive's, compact strings
    posteriors_before_start: int = 0                    # stamped before t_start: not this case's
    replans_before_start: list = field(default_factory=list)  # (t, cause, traj) caused before t_start
    ssm: object = None                                  # bi_safety.record.SsmRecord, if it ran
    ssm_last: object = None                             # the last monitor output, not added yet


class EpisodeRecord:
    def __init__(self, scenario="", seed=0):
        self.scenario, self.seed = scenario, seed
        self.cases = []
        self.wall_start = None
        self.wall_end = None
        self.notes = []

    @property
    def case(self):
        return self.cases[-1] if self.cases else None

    def start_case(self, name, person_target, sequence, t):
        self.cases.append(CaseRecord(name, person_target, list(sequence), t_start=t))

    def end_case(self, t, finished):
        if self.case:
            self.case.t_end, self.case.finished = t, bool(finished)
            c = self.case
            if c.ssm_last is not None:           # the last monitor cycle, up to the case's end
                c.ssm.add(c.ssm_last, min(MAX_STATUS_GAP, max(0.0, t - c.ssm_last.t)))
                c.ssm_last = None

    # -- inputs -------------------------------------------------------------------------
    def posterior(self, stamp, names, probs, predicted, truth):
        c = self.case
        if c is None:
            return
        if stamp < c.t_start:          # in flight when the case began: an earlier case's
            c.posteriors_before_start += 1
            return
        if c.names and list(names) != c.names:
            c.names = list(names)      # object set changed: restart the series' columns
            c.posterior_t, c.posterior_p = [], []
        c.names = list(names)
        if c.predicted and predicted != c.predicted[-1]:
            c.change_stamps.append(stamp)
        c.posterior_t.append(stamp)
        c.posterior_p.append([float(p) for p in probs])
        c.predicted.append(predicted)
        c.truth.append(truth or "")

    def status(self, t, person_present, clearance, contacts, parts, moved_by_robot,
               moved_by_person, traj_stamp=None, traj_received=None):
        c = self.case
        if c is None:
            return
        if person_present and math.isfinite(clearance):
            c.clearances.append(float(clearance))
        if contacts > 0:
            c.contact_samples += 1
            c.contact_parts.update(parts)
            if not c._in_contact:
                c.contact_onsets += 1
        c._in_contact = contacts > 0
        c.moved_by_robot, c.moved_by_person = list(moved_by_robot), list(moved_by_person)
        if traj_stamp:
            c.received.setdefault(traj_stamp, traj_received)

    def safety(self, out):
        """One monitor cycle (bi_safety.monitor.MonitorOutput, e.g. read back from
        safety/status); it holds until the next one."""
        c = self.case
        if c is None:
            return
        if c.ssm is None:
            from bi_safety.record import SsmRecord
            c.ssm = SsmRecord()
        if c.ssm_last is not None:
            c.ssm.add(c.ssm_last, min(MAX_STATUS_GAP, max(0.0, out.t - c.ssm_last.t)))
        c.ssm_last = out

    def replan(self, t, cause_stamp, traj_stamp, planning_time, trigger="obstacle", stages=None):
        """stages: {REACTION_STAGES name: ROS time} of what the recorder knows of the chain
        (the simulator's start is added from the statuses)."""
        if self.case is not None and cause_stamp is not None and cause_stamp < self.case.t_start:
            self.case.replans_before_start.append((t, cause_stamp, traj_stamp))
            self.case.planning_times.append(planning_time)
        elif self.case is not None:
            self.case.replans.append((t, cause_stamp, traj_stamp))
            self.case.replan_triggers.append(trigger)
            self.case.replan_stages.append(dict(stages or {}))
            self.case.planning_times.append(planning_time)

    def event(self, t, text):
        if self.case is not None:
            self.case.events.append(f"{t - self.case.t_start:6.2f} s {text}")

    def plan(self, planning_time):
        if self.case is not None:
            self.case.planning_times.append(planning_time)

    def plan_failed(self):
        if self.case is not None:
            self.case.plan_failures += 1

    def task(self, done, taken, finished):
        if self.case is not None:
            self.case.done_by_robot, self.case.taken_by_person = list(done), list(taken)
            self.case.finished = self.case.finished or finished

    # -- report ---------------------------------------------------------------------------
    def case_summary(self, c):
        acc_frames = [(p, t) for p, t in zip(c.predicted, c.truth) if t]
        accuracy = 100.0 * sum(p == t for p, t in acc_frames) / len(acc_frames) if acc_frames else None
        reactions, reactions_change, stages = [], [], []
        changes = set(round(s, 6) for s in c.change_stamps)
        for k, (_, cause, traj) in enumerate(c.replans):
            got = c.received.get(traj)
            if cause is None or got is None:
                continue
            r = 1000.0 * (got - cause)
            reactions.append(r)
            if round(cause, 6) in changes:
                reactions_change.append(r)
            known = dict(c.replan_stages[k]) if k < len(c.replan_stages) else {}
            known["sim"] = got
            st = {n: round(1000.0 * (known[n] - cause), 2) for n in REACTION_STAGES
                  if known.get(n) is not None}
            if known.get("executive_cpu_ms") is not None:
                # not a stage: the executive thread's CPU time from its start to the sending
                st["executive_cpu_ms"] = round(float(known["executive_cpu_ms"]), 2)
            stages.append(st)
        objects = set(c.sequence)
        handled = set(c.moved_by_robot) | set(c.moved_by_person)
        return {
            "case": c.name,
            "person_target": c.person_target,
            "task_completed": bool(objects and objects <= handled),
            "objects_moved_by_robot": c.moved_by_robot,
            "objects_moved_by_person": c.moved_by_person,
            "subtasks_done_by_robot": c.done_by_robot,
            "subtasks_taken_by_person": c.taken_by_person,
            "robot_person_collisions": c.contact_onsets,
            "contact_samples": c.contact_samples,
            "contact_parts": sorted(c.contact_parts),
            "min_clearance_m": min(c.clearances) if c.clearances else None,
            "replans": len(c.replans),
            "replans_for_obstacle": c.replan_triggers.count("obstacle"),
            "replans_for_task_adaptation": c.replan_triggers.count("task"),
            "plan_failures": c.plan_failures,
            "planning_time_median_ms": (1000 * float(np.median(c.planning_times))
                                        if c.planning_times else None),
            "intent_accuracy_pct": accuracy,
            **({} if acc_frames else {"intent_accuracy_reason": no_intent_reason(c)}),
            "intent_frames": len(acc_frames),
            "posteriors_from_previous_case": c.posteriors_before_start,
            "replans_caused_by_previous_case": len(c.replans_before_start),
            "reaction_times_ms": [round(r, 2) for r in reactions],
            "reaction_times_prediction_change_ms": [round(r, 2) for r in reactions_change],
            "reaction_stages_ms": stages,
            "duration_s": c.t_end - c.t_start,
            "executive_events": c.events,
            "ssm": c.ssm.summary() if c.ssm is not None else None,
        }

    def summary(self):
        cases = [self.case_summary(c) for c in self.cases]
        allc = self.cases
        clear = [x for c in allc for x in c.clearances]
        plans = [x for c in allc for x in c.planning_times]
        react = [r for s in cases for r in s["reaction_times_ms"]]
        react_change = [r for s in cases for r in s["reaction_times_prediction_change_ms"]]
        frames = [(p, t) for c in allc for p, t in zip(c.predicted, c.truth) if t]
        out = {
            "scenario": self.scenario,
            "seed": self.seed,
            "task_completed": bool(cases) and all(s["task_completed"] for s in cases),
            "objects_moved_by_robot": {s["case"]: s["objects_moved_by_robot"] for s in cases},
            "objects_moved_by_person": {s["case"]: s["objects_moved_by_person"] for s in cases},
            "robot_person_collisions": sum(s["robot_person_collisions"] for s in cases),
            "min_clearance_m": min(clear) if clear else None,
            "replans": sum(s["replans"] for s in cases),
            "plan_failures": sum(s["plan_failures"] for s in cases),
            "planning_time_median_ms": 1000 * float(np.median(plans)) if plans else None,
            "intent_accuracy_pct": (100.0 * sum(p == t for p, t in frames) / len(frames)
                                    if frames else None),
            **({} if frames else {"intent_accuracy_reason": "no case has a posterior frame with "
                                                            "a ground truth"}),
            "replans_caused_by_previous_case": sum(s["replans_caused_by_previous_case"] for s in cases),
            "reaction_time_median_ms": _pct(react, 50),
            "reaction_time_p99_ms": _pct(react, 99),
            "reaction_time_samples": len(react),
            "reaction_time_prediction_change_median_ms": _pct(react_change, 50),
            "reaction_stage_breakdown_ms": stage_breakdown(
                [st for s in cases for st in s["reaction_stages_ms"]]),
            "reaction_time_prediction_change_samples": len(react_change),
            "wall_time_s": ((self.wall_end or 0) - (self.wall_start or 0)
                            if self.wall_start is not None else None),
            "cases": cases,
            "notes": self.notes,
        }
        from bi_safety.record import combine
        ssm = combine(s["ssm"] for s in cases if s["ssm"] is not None)
        out["ssm"] = bool(ssm)
        out.update({k: ssm.get(k) for k in SSM_KEYS})
        return out


def no_intent_reason(c):
    """Why a case has no accuracy to give."""
    if not c.predicted:
        return "no posterior of this case's keypoints was received"
    return (f"none of the case's {len(c.predicted)} posteriors has a ground truth target (the "
            f"person did not reach during the case)")


def stage_breakdown(stage_lists):
    """Per stage, its own share of the reaction (ms from the stage before it in the chain, the
    first one from the cause stamp): median, p99, max and the number of reactions that passed
    through it. stage_lists: per reaction, {stage: ms since the cause}."""
    shares = {}
    for st in stage_lists:
        before = 0.0
        for n in REACTION_STAGES:
            if n in st:
                shares.setdefault(n, []).append(st[n] - before)
                before = st[n]
    cpu = [st["executive_cpu_ms"] for st in stage_lists if "executive_cpu_ms" in st]
    if cpu:
        shares["executive_cpu_ms"] = cpu
    return {n: {"median": round(_pct(v, 50), 2), "p99": round(_pct(v, 99), 2),
                "max": round(max(v), 2), "samples": len(v)}
            for n, v in ((n, shares[n]) for n in REACTION_STAGES + ("executive_cpu_ms",)
                         if n in shares)}


def _fmt(v, digits=3):
    if v is None:
        return "n/a"
    if isinstance(v, float):
        return f"{v:.{digits}g}" if abs(v) < 1000 else f"{v:.0f}"
    if isinstance(v, (list, tuple)):
        return ", ".join(str(x) for x in v) or "none"
    if isinstance(v, dict):
        return "; ".join(f"{k}: {_fmt(x)}" for k, x in v.items())
    return str(v)


def write_report(summary, outdir, images=()):
    """report.json and report.md in outdir; returns their paths."""
    outdir = pathlib.Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    js = outdir / "report.json"
    js.write_text(json.dumps(summary, indent=2, default=str) + "\n")
    lines = ["# Demo episode report", "",
             f"Scenario `{summary.get('scenario')}`, seed {summary.get('seed')}.", "",
             "| key | value |", "| --- | --- |"]
    for k in REPORT_KEYS + ("plan_failures", "reaction_time_samples",
                            "reaction_time_prediction_change_median_ms",
                            "reaction_time_prediction_change_samples"):
        lines.append(f"| {k} | {_fmt(summary.get(k))} |")
    breakdown = summary.get("reaction_stage_breakdown_ms") or {}
    if breakdown:
        lines += ["", "Reaction time by stage (ms, each stage's share: from the stage before it; "
                  "hrc_demo.report.REACTION_STAGES):", "",
                  "| stage | median | p99 | max | samples |", "| --- | --- | --- | --- | --- |"]
        lines += [f"| {n} | {b['median']:.1f} | {b['p99']:.1f} | {b['max']:.1f} | {b['samples']} |"
                  for n, b in breakdown.items()]
    for c in summary.get("cases", []):
        lines += ["", f"## Case `{c['case']}` (person reaches for {c['person_target']})", "",
                  "| key | value |", "| --- | --- |"]
        for k, v in c.items():
            if k not in ("case", "executive_events"):
                lines.append(f"| {k} | {_fmt(v)} |")
        if c.get("executive_events"):
            lines += ["", "Executive events:", "", "```"] + c["executive_events"] + ["```"]
    if summary.get("notes"):
        lines += ["", "## Notes", ""] + [f"- {n}" for n in summary["notes"]]
    if images:
        lines += ["", "## Images", ""] + [f"![{pathlib.Path(i).stem}]({pathlib.Path(i).name})"
                                          for i in images]
    md = outdir / "report.md"
    md.write_text("\n".join(lines) + "\n")
    return js, md


def reaction_marks(c):
    """[(replan time, cause stamp or None, simulator start or None, trigger)] of a case, in case
    time (seconds since its start)."""
    out = []
    for k, (t, cause, traj) in enumerate(c.replans):
        got = c.received.get(traj)
        trig = c.replan_triggers[k] if k < len(c.replan_triggers) else ""
        out.append((t - c.t_start, None if cause is None else cause - c.t_start,
                    None if got is None or cause is None else got - c.t_start, trig))
    return out


def plot_posterior(record, path):
    """posterior_figure(record) saved as a PNG at `path`; returns `path`."""
    import matplotlib.pyplot as plt
    fig = posterior_figure(record)
    fig.savefig(path)
    plt.close(fig)
    return path


def posterior_figure(record):
    """Posterior over time, one panel per case on its own time axis (the span of the person's
    frames and the replans), the true target as a band at the top, each replan a dashed line
    and its reaction (keypoints of the cause -> simulator following the new trajectory) a
    shaded span with its time in ms; one legend, outside the panels."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.lines as mlines
    import matplotlib.patches as mpatches
    import matplotlib.pyplot as plt
    from bi_intent.plots import fit_time_axis, legend_outside, object_colours, posterior_panel
    cases = [c for c in record.cases if c.posterior_t]
    names = []
    for c in cases:
        names += [n for n in c.names if n not in names]
    colours = object_colours(names)
    fig, axes = plt.subplots(max(len(cases), 1), 1, figsize=(9, 2.6 * max(len(cases), 1) + 0.4),
                             squeeze=False, dpi=100)
    for ax, c in zip(axes[:, 0], cases):
        t = np.asarray(c.posterior_t) - c.t_start
        lo, hi = posterior_panel(ax, t, c.posterior_p, c.names, c.truth, colours,
                                 f"{c.name}: the person reaches for {c.person_target}")
        marks = reaction_marks(c)
        # the axis spans the person's frames, the replans and the reactions' ends; a reaction
        # whose cause lies before that is cut at the axis' left end (its ms are in the text)
        for tr, _, got, _ in marks:
            lo, hi = min(lo, tr), max(hi, tr, got if got is not None else tr)
        for k, (tr, cause, got, trig) in enumerate(marks):
            ax.axvline(tr, color="k", ls="--", lw=0.9)
            text = f"{trig} replan" if trig else "replan"
            if cause is not None and got is not None:
                ax.axvspan(max(cause, lo), got, color="0.3", alpha=0.25, lw=0)
                text += f"\nreaction {1000 * (got - cause):.0f} ms"
            ax.annotate(text, (tr, 0.62 - 0.22 * (k % 3)), xytext=(4, 0), textcoords="offset points",
                        fontsize=7, va="center", bbox=dict(fc="white", ec="none", alpha=0.8, pad=1))
        fit_time_axis(ax, lo, hi)
        ax.set_xlabel("time since the case started (s)", fontsize=8)
    if not cases:
        axes[0, 0].text(0.5, 0.5, "no posterior recorded", ha="center", transform=axes[0, 0].transAxes)
    extra = [(mlines.Line2D([], [], color="k", ls="--", lw=0.9), "replan (new motion sent)"),
             (mpatches.Patch(color="0.3", alpha=0.25), "reaction: cause keypoints\nto the simulator following")]
    legend_outside(fig, axes[:, 0], extra)
    return fig
