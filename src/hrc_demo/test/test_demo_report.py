"""The episode report: its keys, and figures computed from what the recorder saw."""
import json

import pytest

from hrc_demo.report import REPORT_KEYS, EpisodeRecord, plot_posterior, write_report


def recorded_episode():
    r = EpisodeRecord("paper", 3)
    r.wall_start = 100.0
    r.start_case("1_banana", "banana", ["milk", "banana", "cereal"], 10.0)
    names = ["milk", "banana", "cereal"]
    # prediction changes to banana at 10.2 (truth banana from 10.1)
    for t, pred, truth in ((10.0, "milk", ""), (10.1, "milk", "banana"), (10.2, "banana", "banana"),
                           (10.3, "banana", "banana")):
        p = [0.8, 0.1, 0.1] if pred == "milk" else [0.1, 0.8, 0.1]
        r.posterior(t, names, p, pred, truth)
    # status: clearances, one contact that lasts two samples, then another one
    for t, clr, contacts in ((10.0, 0.30, 0), (10.1, 0.02, 0), (10.2, -0.01, 1), (10.3, -0.02, 2),
                             (10.4, 0.05, 0), (10.5, -0.001, 1)):
        r.status(t, True, clr, contacts, ["wrist_3_link/hand"] if contacts else [],
                 ["milk", "cereal"], ["banana"], 10.25, 10.25 + 0.012)
    r.status(10.6, False, float("inf"), 0, [], ["milk", "cereal"], ["banana"])
    r.replan(10.25, 10.2, 10.25, 0.008)      # caused by the keypoints of the change at 10.2
    r.plan(0.02)
    r.plan_failed()
    r.end_case(20.0, True)
    r.wall_end = 130.0
    return r


def test_summary_has_the_issue_keys_and_the_right_figures():
    s = recorded_episode().summary()
    for k in REPORT_KEYS:
        assert k in s, k
    assert s["task_completed"] is True       # milk, cereal by the robot, banana by the person
    assert s["objects_moved_by_robot"] == {"1_banana": ["milk", "cereal"]}
    assert s["objects_moved_by_person"] == {"1_banana": ["banana"]}
    assert s["robot_person_collisions"] == 2  # two onsets, not three contact samples
    assert s["cases"][0]["contact_samples"] == 3
    assert s["min_clearance_m"] == pytest.approx(-0.02)
    assert s["replans"] == 1 and s["plan_failures"] == 1
    assert s["planning_time_median_ms"] == pytest.approx(14.0)
    assert s["intent_accuracy_pct"] == pytest.approx(100 * 2 / 3)
    # sim received the replanned trajectory 12 ms after it started, 62 ms after the keypoints
    assert s["reaction_time_median_ms"] == pytest.approx(62.0, abs=0.01)
    assert s["reaction_time_prediction_change_samples"] == 1
    assert s["wall_time_s"] == pytest.approx(30.0)


def test_task_not_completed_when_an_object_is_left():
    r = recorded_episode()
    r.status(10.7, False, float("inf"), 0, [], ["milk"], ["banana"])
    assert r.summary()["task_completed"] is False


def test_report_files_and_plot(tmp_path):
    r = recorded_episode()
    s = r.summary()
    js, md = write_report(s, tmp_path, [plot_posterior(r, tmp_path / "posterior.png")])
    loaded = json.loads(js.read_text())
    assert set(REPORT_KEYS) <= set(loaded)
    text = md.read_text()
    for k in REPORT_KEYS:
        assert f"| {k} |" in text
    assert (tmp_path / "posterior.png").stat().st_size > 5000
    assert "![posterior](posterior.png)" in text


def test_reaction_stages_and_their_breakdown():
    r = EpisodeRecord("milk", 0)
    r.start_case("2_milk", "milk", ["milk", "banana", "cereal"], 0.0)
    # two task-adaptation reactions: the cause keypoints at 1.0 and 2.0, each stage's ROS time
    for cause, shares in ((1.0, (0.002, 0.003, 0.001, 0.004, 0.020, 0.002)),
                          (2.0, (0.001, 0.002, 0.002, 0.010, 0.030, 0.001))):
        t, known = cause, {}
        for name, dt in zip(("posterior", "task_state", "executive_rx", "executive_start", "sent"),
                            shares):
            t += dt
            known[name] = t
        sent = known["sent"]
        r.status(sent + shares[5], True, 0.3, 0, [], [], [], sent, sent + shares[5])
        r.replan(sent, cause, sent, 0.02, trigger="task", stages=known)
    # an obstacle replan passes through fewer stages
    r.status(3.05, True, 0.3, 0, [], [], [], 3.04, 3.05)
    r.replan(3.04, 3.0, 3.04, 0.01, stages={"obstacle": 3.003, "executive_start": 3.004,
                                            "sent": 3.04, "executive_cpu_ms": 21.5})
    r.end_case(5.0, True)
    s = r.summary()
    st = s["cases"][0]["reaction_stages_ms"]
    assert st[0] == pytest.approx({"posterior": 2.0, "task_state": 5.0, "executive_rx": 6.0,
                                   "executive_start": 10.0, "sent": 30.0, "sim": 32.0})
    assert st[2] == pytest.approx({"obstacle": 3.0, "executive_start": 4.0, "sent": 40.0,
                                   "sim": 50.0, "executive_cpu_ms": 21.5})
    assert s["cases"][0]["reaction_times_ms"] == pytest.approx([32.0, 46.0, 50.0])
    b = s["reaction_stage_breakdown_ms"]
    assert list(b) == ["posterior", "task_state", "obstacle", "executive_rx", "executive_start",
                       "sent", "sim", "executive_cpu_ms"]
    assert b["executive_cpu_ms"]["samples"] == 1 and b["executive_cpu_ms"]["max"] == 21.5
    assert b["sent"]["samples"] == 3 and b["posterior"]["samples"] == 2
    assert b["sent"]["median"] == pytest.approx(30.0)      # shares 20, 30 and 36 ms
    assert b["sent"]["max"] == pytest.approx(36.0)
    assert b["sim"]["max"] == pytest.approx(10.0)
    # every reaction's shares add up to its reaction time
    for stages, total in zip(st, s["cases"][0]["reaction_times_ms"]):
        assert stages["sim"] == pytest.approx(total)


def test_posterior_figure_one_time_axis_per_case_and_marks():
    import matplotlib.pyplot as plt
    from hrc_demo.report import posterior_figure
    r = recorded_episode()                      # case 1: posterior 0.0-0.3 s, replan at 0.25 s
    r.start_case("2_milk", "milk", ["milk", "banana", "cereal"], 30.0)
    for k in range(40):                         # case 2: posterior 3.0-6.9 s of a 60 s case
        r.posterior(33.0 + 0.1 * k, ["milk", "banana", "cereal"], [0.7, 0.2, 0.1], "milk", "milk")
    r.end_case(90.0, True)
    fig = posterior_figure(r)
    try:
        a1, a2 = fig.axes
        lo1, hi1 = a1.get_xlim()
        lo2, hi2 = a2.get_xlim()
        assert lo1 <= 0.0 and 0.3 <= hi1 < 0.5            # case 1 is not stretched to case 2
        assert 2.5 < lo2 <= 3.0 and 6.9 <= hi2 < 7.5       # nor to its own 60 s
        # the replan line at 0.25 s and its reaction span 0.20 -> 0.262 s in case 1
        assert any(list(line.get_xdata()) == [0.25, 0.25] for line in a1.lines)
        def x_range(p):     # axvspan gives a Polygon or a Rectangle (matplotlib >= 3.9)
            if hasattr(p, "get_width"):
                return p.get_x(), p.get_x() + p.get_width()
            return p.get_xy()[:, 0].min(), p.get_xy()[:, 0].max()
        spans = [x_range(p) for p in a1.patches]
        assert any(abs(a - 0.2) < 1e-6 and abs(b - 0.262) < 1e-6 for a, b in spans), spans
        assert any("reaction 62 ms" in t.get_text() for t in a1.texts)
        fig.canvas.draw()
        rend = fig.canvas.get_renderer()
        box = fig.legends[0].get_window_extent(rend)
        assert not any(box.overlaps(ax.get_window_extent(rend)) for ax in fig.axes)
    finally:
        plt.close(fig)


def two_cases_with_a_posterior_in_flight_at_the_switch():
    """Case 1 ends; its last posterior (stamped 19.9) and the replan it causes arrive after case
    2 began at 20.0 (the report of issue 17: an 11.6 s 'reaction' in case 2)."""
    r = EpisodeRecord("paper", 0)
    names = ["milk", "banana", "cereal"]
    r.start_case("1_banana", "banana", names, 10.0)
    r.posterior(19.8, names, [0.1, 0.8, 0.1], "banana", "banana")
    r.end_case(19.95, True)
    r.start_case("2_milk", "milk", names, 20.0)
    r.posterior(19.9, names, [0.8, 0.1, 0.1], "milk", "banana")     # case 1's, late
    r.status(31.5, True, 0.3, 0, [], [], [], 31.5, 31.5)
    r.replan(31.5, 19.9, 31.5, 0.01, trigger="task")                 # caused by case 1's posterior
    for t in (20.5, 20.6):
        r.posterior(t, names, [0.4, 0.3, 0.3], "milk", "")         # case 2: no reach yet
    r.end_case(40.0, True)
    return r


def test_a_case_takes_nothing_from_the_previous_case():
    s = two_cases_with_a_posterior_in_flight_at_the_switch().summary()
    c1, c2 = s["cases"]
    assert c1["intent_accuracy_pct"] == 100.0 and c1["intent_frames"] == 1
    assert c2["replans"] == 0 and c2["reaction_times_ms"] == []
    assert c2["replans_caused_by_previous_case"] == 1
    assert c2["posteriors_from_previous_case"] == 1
    assert s["reaction_time_median_ms"] is None and s["replans"] == 0
    assert s["replans_caused_by_previous_case"] == 1
    assert s["intent_accuracy_pct"] == 100.0                          # case 1's frame only


def test_a_case_without_intent_frames_has_null_accuracy_and_a_reason():
    s = two_cases_with_a_posterior_in_flight_at_the_switch().summary()
    c2 = s["cases"][1]
    assert c2["intent_accuracy_pct"] is None and c2["intent_frames"] == 0
    assert "ground truth" in c2["intent_accuracy_reason"]
    r = EpisodeRecord("milk", 0)
    r.start_case("2_milk", "milk", ["milk"], 0.0)
    r.end_case(1.0, True)
    s = r.summary()
    assert s["intent_accuracy_pct"] is None and "no case" in s["intent_accuracy_reason"]
    assert "no posterior" in s["cases"][0]["intent_accuracy_reason"]


def test_the_monitor_figures_per_case_and_over_the_episode():
    from bi_safety.monitor import MonitorOutput
    r = recorded_episode()
    s = r.summary()
    assert s["ssm"] is False and s["ssm_min_margin_m"] is None     # no monitor: n/a
    r.start_case("2_milk", "milk", ["milk", "banana", "cereal"], 30.0)
    # a status every 0.02 s: full speed, slowed (arm moving), stopped (at rest), full again
    for k, (scale, stop, margin, moving) in enumerate(
            [(1.0, False, 0.5, True)] * 5 + [(0.4, False, 0.12, True)] * 10 +
            [(0.0, True, 0.03, True)] + [(0.0, True, -0.2, False)] * 24 + [(1.0, False, 0.6, True)] * 5):
        r.safety(MonitorOutput(30.0 + 0.02 * k, scale, stop, "", "", S=margin + 0.4, S_p=0.4,
                               margin=margin, moving=moving))
    r.end_case(30.0 + 0.02 * 45, True)
    s = r.summary()
    assert s["ssm"] is True
    assert s["cases"][0]["ssm"] is None
    assert s["ssm_min_margin_m"] == pytest.approx(0.03)           # at rest not in the check
    assert s["min_separation_at_rest_m"] == pytest.approx(0.2)
    assert s["protective_stops"] == 1
    assert s["reduced_speed_time_s"] == pytest.approx(35 * 0.02)
    assert s["stopped_time_s"] == pytest.approx(25 * 0.02)
