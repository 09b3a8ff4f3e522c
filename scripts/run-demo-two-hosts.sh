#!/usr/bin/env bash
# `make demo-two-hosts`: the demo with the camera computer and the robot computer as two hosts
# on this machine: two network namespaces joined by a veth pair (robot 10.88.0.1, camera
# 10.88.0.2, each with its own loopback), the robot host's master and nodes
# (launch/robot_host.launch) in one, the camera host's nodes (launch/camera_host.launch, the
# episode node playing the person) in the other, every topic between them across the link.
# Writes the demo's report into OUT (default out/demo_two_hosts) plus `link_latency_ms`: the
# posterior's arrival minus its keypoints' stamp on the camera host (loopback) and on the robot
# host (across the link), measured in the same run.
#
#   scripts/run-demo-two-hosts.sh [--scenario paper|banana|milk] [--out DIR] [--case-timeout S]
#                                 [--clock-offset S] [--drop-link AT:FOR [--drop-after KIND:N]]
#   --clock-offset S   the camera host's stamps (keypoints, heartbeat) shifted by S seconds
#   --drop-link AT:FOR the link taken down AT s after the camera host's first heartbeat, for
#                      FOR s, then up again (the executive holds the arm, then resumes)
#   --drop-after KIND:N  AT counts from the executive's N-th KIND event (executive/events,
#                      e.g. grasped:1) after the first posterior, not from the first heartbeat
#
# Needs root (ip netns, ip link). Namespaces and links are named after this script's PID and
# removed on exit, on failure and on interrupt (trap). Run through bin/ws-env.
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT="$ROOT/out/demo_two_hosts"
SCENARIO=paper; CASE_TIMEOUT=60; CLOCK_OFFSET=0; DROP=""; DROP_AFTER=""
while [ $# -gt 0 ]; do
  case "$1" in
    --scenario) SCENARIO="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    --case-timeout) CASE_TIMEOUT="$2"; shift 2 ;;
    --clock-offset) CLOCK_OFFSET="$2"; shift 2 ;;
    --drop-link) DROP="$2"; shift 2 ;;
    --drop-after) DROP_AFTER="$2"; shift 2 ;;
    *) echo "[two-hosts] unknown argument: $1" >&2; exit 2 ;;
  esac
done
say() { echo "[two-hosts] $*"; }
fail() { say "FAILED: $*" >&2; exit 1; }

ID=$$
NS_R="bi2h_robot_$ID"; NS_C="bi2h_camera_$ID"
VETH_R="bi2hr$ID"; VETH_C="bi2hc$ID"          # <= 15 characters
IP_R=10.88.0.1; IP_C=10.88.0.2
MASTER="http://$IP_R:11311"
mkdir -p "$OUT"
rm -f "$OUT"/report.json "$OUT"/report.md "$OUT"/probe_*.json

CREATED=(); DROP_PID=""
cleanup() {
  local ns pids
  trap - EXIT INT TERM
  [ -n "$DROP_PID" ] && kill "$DROP_PID" 2>/dev/null     # the link-drop timer, if running
  for ns in "${CREATED[@]}"; do
    pids="$(ip netns pids "$ns" 2>/dev/null)"
    [ -n "$pids" ] && kill -INT $pids 2>/dev/null
  done
  for _ in $(seq 50); do
    pids=""; for ns in "${CREATED[@]}"; do pids+="$(ip netns pids "$ns" 2>/dev/null)"; done
    [ -z "$pids" ] && break; sleep 0.2
  done
  for ns in "${CREATED[@]}"; do
    pids="$(ip netns pids "$ns" 2>/dev/null)"
    [ -n "$pids" ] && kill -KILL $pids 2>/dev/null
    ip netns del "$ns" 2>/dev/null && say "removed namespace $ns"
  done
}
trap cleanup EXIT
trap 'say "interrupted"; exit 130' INT
trap 'say "terminated"; exit 143' TERM

# -- the two hosts and the link -----------------------------------------------------------
[ "$(id -u)" = 0 ] || fail "network namespaces need root (ip netns add); this runs as uid $(id -u)"
command -v ip >/dev/null || fail "no 'ip' command (iproute2) to create network namespaces"
for ns in "$NS_R" "$NS_C"; do
  err="$(ip netns add "$ns" 2>&1)" || fail "cannot create network namespace $ns: $err"
  CREATED+=("$ns")
  ip -n "$ns" link set lo up
done
err="$(ip link add "$VETH_R" netns "$NS_R" type veth peer name "$VETH_C" netns "$NS_C" 2>&1)" \
  || fail "cannot create the veth pair $VETH_R/$VETH_C: $err"
ip -n "$NS_R" addr add "$IP_R/24" dev "$VETH_R" && ip -n "$NS_R" link set "$VETH_R" up
ip -n "$NS_C" addr add "$IP_C/24" dev "$VETH_C" && ip -n "$NS_C" link set "$VETH_C" up
say "robot host: namespace $NS_R, $IP_R; camera host: namespace $NS_C, $IP_C; master $MASTER"

in_host() {   # in_host NS IP CMD...: a command on that host, with its ROS_IP and the master
  local ns="$1" ip="$2"; shift 2
  ip netns exec "$ns" env -u ROS_HOSTNAME ROS_IP="$ip" ROS_MASTER_URI="$MASTER" "$@"
}

# -- the robot host: master and nodes -------------------------------------------------------
in_host "$NS_R" "$IP_R" ros-host-check --no-master || fail "robot host's ROS_IP"
in_host "$NS_R" "$IP_R" roslaunch -p 11311 bi_bringup robot_host.launch >"$OUT/robot_host.log" 2>&1 &
in_host "$NS_C" "$IP_C" ros-host-check --wait 30 \
  || fail "the camera host cannot reach the robot host's master (log: $OUT/robot_host.log)"
in_host "$NS_R" "$IP_R" rosrun hrc_demo link_probe __name:=robot_link_probe _host:=robot _watch_hold:=true \
  _out:="$OUT/probe_robot.json" >"$OUT/robot_probe.log" 2>&1 &

# -- the camera host: camera transform, intent node, heartbeat, the person -------------------
in_host "$NS_C" "$IP_C" roslaunch --wait bi_bringup camera_host.launch source:=none \
  probe_out:="$OUT/probe_camera.json" clock_offset:="$CLOCK_OFFSET" >"$OUT/camera_host.log" 2>&1 &

if [ -n "$DROP" ]; then
  (
    at="${DROP%%:*}"; for_s="${DROP##*:}"
    # on the robot host: the camera host's first heartbeat, or the executive's N-th KIND event
    # once the person is in view (the first posterior: the case has begun; before the episode's
    # reset the robot may have started the task already)
    in_host "$NS_R" "$IP_R" python - "$DROP_AFTER" >/dev/null 2>&1 <<'PY'
import json, sys, threading
import rospy
from std_msgs.msg import Header, String
rospy.init_node("link_drop_wait", anonymous=True)
if not sys.argv[1]:
    rospy.wait_for_message("/camera_host/heartbeat", Header, timeout=120)
    raise SystemExit
from bi_msgs.msg import IntentPosterior
rospy.wait_for_message("/intent/posterior", IntentPosterior, timeout=180)   # the case's person
kind, n = sys.argv[1].split(":")
seen, done = [], threading.Event()
def on_event(msg):
    if json.loads(msg.data).get("kind") == kind:
        seen.append(1)
        if len(seen) >= int(n):
            done.set()
rospy.Subscriber("/executive/events", String, on_event, queue_size=50)
done.wait(180)
PY
    sleep "$at"; ip -n "$NS_R" link set "$VETH_R" down
    echo "{\"down_at\": $(date +%s.%N), \"for_s\": $for_s}" >"$OUT/link_drop.json"
    say "link down for $for_s s"; sleep "$for_s"
    ip -n "$NS_R" link set "$VETH_R" up; say "link up"
  ) &
  DROP_PID=$!
fi

say "episode (scenario $SCENARIO) on the camera host, logs in $OUT"
in_host "$NS_C" "$IP_C" rosrun hrc_demo episode_node __name:=episode _scenario:="$SCENARIO" \
  _out_dir:="$OUT" _case_timeout:="$CASE_TIMEOUT" _clock_offset:="$CLOCK_OFFSET" \
  _dataset:="$ROOT/src/bi_intent_ros/data/mrl1_default" >"$OUT/episode.log" 2>&1 &
# waited for with `wait`, not in the foreground: a signal to this script runs its trap (and the
# cleanup) at once instead of after the episode
wait $!
rc=$?
sleep 1.5                                   # the probes write every second
[ -f "$OUT/report.json" ] || { tail -n 20 "$OUT/episode.log"; fail "no report written (rc $rc, logs in $OUT)"; }

python - "$OUT" <<'PY'
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
report = json.loads((out / "report.json").read_text())
lat = {}
for host in ("camera", "robot"):
    p = out / f"probe_{host}.json"
    lat[host] = json.loads(p.read_text())["posterior"] if p.exists() else None
lat["camera_is"] = "loopback (the intent node's own host)"
lat["robot_is"] = "across the veth link"
if lat["camera"] and lat["robot"] and lat["camera"]["n"] and lat["robot"]["n"]:
    lat["link_extra_median_ms"] = lat["robot"]["median_ms"] - lat["camera"]["median_ms"]
report["link_latency_ms"] = lat
drop = out / "link_drop.json"
if drop.exists():
    report["link_drop"] = json.loads(drop.read_text())
for name in ("probe_robot.json",):
    hold = json.loads((out / name).read_text()).get("hold") if (out / name).exists() else None
    if hold is not None:
        report["link_hold"] = hold
(out / "report.json").write_text(json.dumps(report, indent=1))
keys = ["task_completed", "objects_moved_by_robot", "objects_moved_by_person",
        "robot_person_collisions", "min_clearance_m", "replans", "planning_time_median_ms",
        "intent_accuracy_pct", "reaction_time_median_ms", "reaction_time_p99_ms", "wall_time_s"]
print("[two-hosts] report summary:")
for k in keys:
    print(f"  {k}: {report.get(k)}")
for host in ("camera", "robot"):
    s = lat[host] or {}
    print(f"  posterior latency on the {host} host: n {s.get('n')}, median {s.get('median_ms')} ms,"
          f" p99 {s.get('p99_ms')} ms")
if "link_hold" in report:
    print(f"  link drop: {report['link_hold']}")
PY
say "load average: $(cat /proc/loadavg)"
say "outputs in $OUT"
