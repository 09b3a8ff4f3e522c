"""The monitor's cycle: scale as the person approaches, the protective stop and its hold, and
the inputs that mean stop (NaN, stale keypoints, a person lost within reach)."""
import numpy as np
import pytest

from bi_safety.monitor import SsmMonitor
from bi_safety.params import SsmParams

Q = np.zeros(6)                       # the arm along +x, the tcp near (0.82, 0.3, 0)
DQ = np.array([0.3, 0, 0, 0, 0, 0])   # turning slowly about the base


@pytest.fixture(scope="module")
def arm():
    from bi_safety.separation import ArmModel
    return ArmModel()


def person(x, y=0.0):
    """Keypoints of a person whose wrist is at (x, y, 0.1) and face 0.4 m behind it."""
    return {"nose": np.array([x + 0.4, y, 0.45]), "chin": np.array([x + 0.4, y, 0.38]),
            "wrist": np.array([x, y, 0.1])}


def test_far_person_full_speed_then_slower_then_stop(arm):
    m = SsmMonitor(SsmParams(), arm)
    scales, t = [], 0.0
    for x in np.linspace(2.0, 0.5, 46):          # the wrist walks in along the arm's line
        m.observe(t, person(x))
        out = m.step(t + 0.01, Q, DQ)
        scales.append(out.scale)
        t += 1 / 30
    assert scales[0] == 1.0
    assert 0.0 < min(s for s in scales if s > 0) < 1.0          # a reduced-speed phase
    assert scales[-1] == 0.0 and out.stop and out.state == "stop"
    first_zero = scales.index(0.0)
    assert all(s == 0.0 for s in scales[first_zero:])          # latched
    assert all(a >= b for a, b in zip(scales[:first_zero], scales[1:first_zero]))
    assert m.stops == 1


def test_stop_triggers_before_s_reaches_s_p(arm):
    m = SsmMonitor(SsmParams(), arm)
    t, margins = 0.0, []
    for x in np.linspace(1.6, 0.6, 31):
        m.observe(t, person(x))
        out = m.step(t, Q, DQ)
        margins.append(out.margin)
        t += 1 / 30
        if out.stop:
            break
    assert out.stop
    assert margins[-1] > 0.0             # stopped while S - S_p was still positive
    # within one cycle's closing: twice the person's (motion + a frame's age), the arm's v_r
    assert margins[-1] <= (2 * m.person_speed() + out.terms["v_r"]) / 30 + 1e-9
    assert margins[-2] > (2 * m.person_speed() + out.terms["v_r"]) / 30    # not a cycle early


def test_an_arm_speeding_up_stops_while_the_margin_still_looks_ample(arm):
    """S_p grows with the arm's speed: an accelerating arm is stopped on the rise of S_p over
    the last cycle, before a steady arm's one-cycle closing would stop it."""
    m = SsmMonitor(SsmParams(), arm)
    dt, R = 1 / 30, []
    for k in range(60):
        t = k * dt
        dq = np.array([0.0, -2.0 * t, 0, 0, 0, 0])       # the shoulder at 2 rad/s^2
        m.observe(t, person(1.7))
        out = m.step(t, Q, dq)
        R.append(out.terms["S_r"] + out.terms["S_s"] + out.terms["v_h"] * out.terms["T_s"])
        if out.stop:
            break
    assert out.stop and out.margin > 0
    steady = (2 * m.person_speed() + out.terms["v_r"]) * dt
    assert out.margin > steady                            # the steady closing alone: no stop
    assert out.margin <= steady + 2 * (R[-1] - R[-2]) + 1e-9


def test_an_arm_part_moving_away_counts_less_than_one_coming_at_the_person(arm):
    """v_r is the speed toward the person (ISO/TS 15066 5.5.4): beside the arm at -y, the base
    turning +y takes the wrist away, turning -y brings it at them."""
    side = {"nose": np.array([0.8, -1.15, 0.45]), "chin": np.array([0.8, -1.15, 0.38]),
            "wrist": np.array([0.8, -0.75, 0.1])}
    outs = {}
    for sign in (1.0, -1.0):
        m = SsmMonitor(SsmParams(), arm)
        m.observe(0.0, side)
        outs[sign] = m.step(0.0, Q, np.array([sign * 0.5, 0, 0, 0, 0, 0]))
    away, toward = outs[1.0], outs[-1.0]
    assert away.terms["v_r"] < 0.1 < toward.terms["v_r"]
    assert away.S_p < toward.S_p
    assert away.scale > toward.scale


def test_resume_needs_the_hold_time(arm):
    p = SsmParams(hold_time=0.5)
    m = SsmMonitor(p, arm)
    m.observe(0.0, person(0.95))
    assert m.step(0.0, Q, DQ).stop
    t = 0.0
    outs = []
    while t < 1.5:                      # the person steps back out of range and stays
        t += 1 / 30
        m.observe(t, person(2.0))
        outs.append((t, m.step(t, Q, np.zeros(6))))
    first_go = next(t for t, o in outs if not o.stop)
    clear_at = next(t for t, o in outs if o.margin > p.resume_margin)
    assert first_go - clear_at >= p.hold_time - 1e-9
    assert first_go - clear_at <= p.hold_time + 2 / 30
    assert outs[-1][1].scale == 1.0
    assert m.stops == 1


def test_nan_joint_state_means_stop_and_names_it(arm):
    m = SsmMonitor(SsmParams(), arm)
    m.observe(0.0, person(2.0))
    assert m.step(0.0, Q, DQ).scale == 1.0
    out = m.step(0.02, [0, np.nan, 0, 0, 0, 0], DQ)
    assert out.stop and "joint positions" in out.reason
    out = m.step(0.04, Q, [np.nan] * 6)
    assert out.stop and "joint velocities" in out.reason


def test_nan_keypoints_are_not_observations_and_age_costs_distance(arm):
    m = SsmMonitor(SsmParams(stale_after=0.2, reach_radius=3.0), arm)
    m.observe(0.0, person(2.0))
    fresh = m.step(0.0, Q, DQ)
    nan_frame = {k: np.full(3, np.nan) for k in person(0.0)}
    m.observe(0.1, nan_frame)                     # a dropped detection: no new information
    old = m.step(0.1, Q, DQ)
    assert not old.stop
    assert old.S == pytest.approx(fresh.S)        # the body stayed where it was seen
    assert old.terms["S_h"] == pytest.approx(fresh.terms["S_h"] + m.person_speed() * 0.1)
    m.observe(0.25, nan_frame)
    out = m.step(0.25, Q, DQ)                     # 0.25 s without a face or wrist: stale
    assert out.stop and "person lost" in out.reason


def test_stale_keypoints_within_reach_stop_until_lost_hold(arm):
    p = SsmParams(stale_after=0.2, lost_hold=2.0, hold_time=0.5, reach_radius=2.0)
    m = SsmMonitor(p, arm)
    m.observe(0.0, person(1.6))                   # the hand within 2 m of the base: in reach
    assert not m.step(0.0, Q, DQ).stop
    assert m.step(0.3, Q, DQ).stop                # no keypoints since 0 s
    assert m.step(2.1, Q, DQ).stop                # lost 2.1 s < lost_hold + stale_after
    m.step(2.3, Q, np.zeros(6))                   # taken to have left: the hold starts
    assert m.step(2.6, Q, np.zeros(6)).stop
    assert m.step(2.9, Q, np.zeros(6)).scale == 1.0


def test_an_input_fault_stops_even_a_person_never_seen_until_it_stays_away(arm):
    p = SsmParams(stale_after=0.2, hold_time=0.5)
    m = SsmMonitor(p, arm)
    assert m.step(0.0, Q, DQ).scale == 1.0        # nobody seen: clear
    m.fault(0.05, "no transform camera -> base_link")
    out = m.step(0.1, Q, DQ)
    assert out.stop and "no transform camera" in out.reason
    assert m.step(0.25, Q, DQ).stop               # within stale_after of the fault
    assert m.step(0.3, Q, np.zeros(6)).stop       # fault over: the hold time runs
    assert m.step(0.9, Q, np.zeros(6)).scale == 1.0
    assert m.stops == 1


def test_a_person_lost_out_of_reach_does_not_stop(arm):
    m = SsmMonitor(SsmParams(), arm)
    m.observe(0.0, person(2.5))                   # every capsule beyond reach_radius
    m.step(0.0, Q, DQ)
    out = m.step(1.0, Q, DQ)
    assert not out.stop and out.scale == 1.0


def test_no_person_ever_seen_is_clear(arm):
    m = SsmMonitor(SsmParams(), arm)
    out = m.step(0.0, Q, DQ)
    assert out.scale == 1.0 and out.S == np.inf


def test_tracked_speed_above_the_default_is_used(arm):
    m = SsmMonitor(SsmParams(tracked_speed_window=0.1), arm)
    for k in range(6):                            # the whole body moving at 3 m/s along -x
        t = k / 30
        m.observe(t, person(2.5 - 3.0 * t))
    assert m.person_speed() == pytest.approx(3.0, rel=1e-6)
    slow = SsmMonitor(SsmParams(), arm)
    for k in range(6):
        t = k / 30
        slow.observe(t, person(2.5 - 0.5 * t))
    assert slow.person_speed() == 1.6             # the ISO 13855 default is the floor


def test_a_person_appearing_inside_s_p_is_a_first_sight_stop(arm):
    from bi_safety.record import SsmRecord
    m, rec = SsmMonitor(SsmParams(), arm), SsmRecord()
    m.observe(0.0, person(2.0))
    rec.add(m.step(0.0, Q, DQ), 1 / 30)
    assert rec.summary()["ssm_min_margin_m"] > 0        # seen far away while the arm turned
    m.reset()                                            # a new person, already close
    m.observe(1.0, person(1.0))
    out = m.step(1.0, Q, DQ)
    assert out.first_sight and out.stop and out.margin < 0
    rec.add(out, 1 / 30)
    m.observe(1.03, person(1.0))
    out2 = m.step(1.03, Q, DQ)
    assert not out2.first_sight and out2.stop
    rec.add(out2, 1 / 30)
    s = rec.summary()
    assert s["first_sight_stops"] == 1 and s["first_sight_margin_m"] == pytest.approx(
        min(out.margin, out2.margin))
    assert s["ssm_min_margin_m"] > 0                     # the transient is not in the check
    assert s["protective_stops"] == 1
    assert s["reduced_speed_time_s"] == pytest.approx(2 / 30)
    assert s["stopped_time_s"] == pytest.approx(2 / 30)


def test_record_counts_moving_margins_and_rest_separately(arm):
    from bi_safety.monitor import MonitorOutput
    from bi_safety.record import SsmRecord
    rec = SsmRecord()
    rec.add(MonitorOutput(0.0, 1.0, False, "clear", "", S=1.0, S_p=0.4, margin=0.6, moving=True), 0.1)
    rec.add(MonitorOutput(0.1, 0.5, False, "reduced", "", S=0.6, S_p=0.45, margin=0.15, moving=True), 0.1)
    rec.add(MonitorOutput(0.2, 0.0, True, "stop", "", S=0.4, S_p=0.42, margin=-0.02, moving=True), 0.1)
    rec.add(MonitorOutput(0.3, 0.0, True, "stop", "", S=0.1, S_p=0.3, margin=-0.2, moving=False), 0.1)
    rec.add(MonitorOutput(0.4, 1.0, False, "clear", "", moving=True), 0.1)
    s = rec.summary()
    assert s["ssm_min_margin_m"] == pytest.approx(-0.02)    # a violation while moving shows
    assert s["min_separation_at_rest_m"] == pytest.approx(0.1)
    assert s["protective_stops"] == 1
    assert s["reduced_speed_time_s"] == pytest.approx(0.3)
    assert s["stopped_time_s"] == pytest.approx(0.2)
    assert s["lost_person_stop_time_s"] == 0.0
    rec.add(MonitorOutput(0.5, 0.0, True, "stop", "person lost 0.30 s ago, last seen within 1 m "
                          "of the arm", moving=False), 0.25)
    s = rec.summary()
    assert s["lost_person_stop_time_s"] == pytest.approx(0.25)
    assert s["stopped_time_s"] == pytest.approx(0.45) and s["protective_stops"] == 2


def test_combine_takes_the_smallest_margins_and_sums_the_rest():
    from bi_safety.record import combine
    a = {"ssm_min_margin_m": 0.2, "ssm_min_margin_any_m": -0.1, "min_separation_at_rest_m": None,
         "first_sight_margin_m": -0.3, "first_sight_stops": 1, "protective_stops": 2,
         "reduced_speed_time_s": 1.5, "stopped_time_s": 0.5, "lost_person_stop_time_s": 0.25,
         "first_sight_stop_time_s": 0.1}
    b = dict(a, ssm_min_margin_m=0.05, first_sight_margin_m=None, min_separation_at_rest_m=0.4,
             protective_stops=1, reduced_speed_time_s=3.5, stopped_time_s=0.0)
    c = dict(a, reduced_speed_time_s=0.5)
    s = combine([a, b, c])
    assert s["ssm_min_margin_m"] == 0.05 and s["min_separation_at_rest_m"] == 0.4
    assert s["first_sight_margin_m"] == -0.3 and s["first_sight_stops"] == 3
    assert s["protective_stops"] == 5 and s["stopped_time_s"] == pytest.approx(1.0)
    assert s["reduced_speed_time_s"] == pytest.approx(5.5)
    assert s["reduced_speed_time_median_s"] == pytest.approx(1.5)
    assert s["lost_person_stop_time_s"] == pytest.approx(0.75)
    assert combine([]) == {}
