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
