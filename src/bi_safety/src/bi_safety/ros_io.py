"""Monitor output <-> ROS messages: bi_msgs/SafetyStatus (both ways: the demo's recorder reads
the status back into a MonitorOutput for bi_safety.record) and the rviz markers (S_p, scale)."""
import math

from bi_msgs.msg import SafetyStatus
from geometry_msgs.msg import Point
from visualization_msgs.msg import Marker

from bi_safety.monitor import MonitorOutput

STATE_COLOURS = {"clear": (0.2, 0.8, 0.2), "reduced": (1.0, 0.75, 0.0), "stop": (0.9, 0.1, 0.1)}


def _point(p):
    return Point(*p) if p is not None else Point(math.nan, math.nan, math.nan)


def status_msg(out, stops, stamp, frame):
    m = SafetyStatus()
    m.header.stamp, m.header.frame_id = stamp, frame
    m.speed_scale, m.protective_stop, m.state, m.reason = out.scale, out.stop, out.state, out.reason
    m.separation, m.protective_distance, m.margin = out.S, out.S_p, out.margin
    t = out.terms
    nan = math.nan
    m.person_term, m.robot_reaction_term = t.get("S_h", nan), t.get("S_r", nan)
    m.robot_stopping_term, m.intrusion_distance = t.get("S_s", nan), t.get("C", nan)
    m.person_uncertainty, m.robot_uncertainty = t.get("Z_d", nan), t.get("Z_r", nan)
    m.person_speed, m.robot_speed = t.get("v_h", nan), t.get("v_r", nan)
    m.reaction_time, m.stopping_time = t.get("T_r", nan), t.get("T_s", nan)
    m.arm_moving, m.first_sight, m.protective_stops = out.moving, out.first_sight, stops
    m.arm_link, m.person_part = out.arm_link, out.person_part
    m.arm_point, m.person_point = _point(out.arm_point), _point(out.person_point)
    return m


def output_from_status(m):
    """The MonitorOutput a SafetyStatus was made from (its terms left out)."""
    def xyz(p):
        return None if math.isnan(p.x) else (p.x, p.y, p.z)
    return MonitorOutput(m.header.stamp.to_sec(), m.speed_scale, m.protective_stop, m.state,
                         m.reason, S=m.separation, S_p=m.protective_distance, margin=m.margin,
                         moving=m.arm_moving, first_sight=m.first_sight, arm_link=m.arm_link,
                         person_part=m.person_part, arm_point=xyz(m.arm_point),
                         person_point=xyz(m.person_point))


def markers(out, stamp, frame, text_at=(0.0, 0.0, 0.9)):
    """A translucent sphere of radius S_p around the arm's point nearest the person (the zone
    the person must stay out of), the line S between the closest points, and a text with the
    speed scale; coloured by state. Without a person: the sphere is deleted, the text stays."""
    r, g, b = STATE_COLOURS.get(out.state, (0.5, 0.5, 0.5))
    ms = []
    zone = Marker(ns="ssm", id=0, type=Marker.SPHERE)
    line = Marker(ns="ssm", id=1, type=Marker.LINE_STRIP)
    text = Marker(ns="ssm", id=2, type=Marker.TEXT_VIEW_FACING, action=Marker.ADD)
    for m in (zone, line, text):
        m.header.stamp, m.header.frame_id = stamp, frame
        m.pose.orientation.w = 1.0
    if out.arm_point is not None and math.isfinite(out.S_p):
        zone.action = line.action = Marker.ADD
        zone.pose.position = _point(out.arm_point)
        zone.scale.x = zone.scale.y = zone.scale.z = 2.0 * out.S_p     # SPHERE scale: diameter
        zone.color.r, zone.color.g, zone.color.b, zone.color.a = r, g, b, 0.25
        line.points = [_point(out.arm_point), _point(out.person_point)]
        line.scale.x = 0.01
        line.color.r, line.color.g, line.color.b, line.color.a = r, g, b, 1.0
    else:
        zone.action = line.action = Marker.DELETE
    text.pose.position = Point(*text_at)
    text.scale.z = 0.06
    text.color.r, text.color.g, text.color.b, text.color.a = r, g, b, 1.0
    s = f"{out.S:.2f}" if math.isfinite(out.S) else "-"
    sp = f"{out.S_p:.2f}" if math.isfinite(out.S_p) else "-"
    text.text = f"speed {100 * out.scale:.0f} %  S {s} m  S_p {sp} m  {out.state}"
    ms += [zone, line, text]
    return ms
