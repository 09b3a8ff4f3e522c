#!/usr/bin/env bash
# `make demo`: the paper's two-case demonstration with no display (rviz under Xvfb inside the
# launch), then where the outputs are and the report's summary. Run through bin/ws-env.
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT="$ROOT/out/demo"
mkdir -p "$OUT"
rm -f "$OUT/report.json" "$OUT/report.md"
# A roscore of its own on a free port unless the caller chose a master: on the default port the
# launch would join whatever ROS graph already runs on this machine (another demo, a test).
if [ -z "${BI_DEMO_MASTER_URI:-}" ]; then
  PORT="$(python -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
  export ROS_MASTER_URI="http://127.0.0.1:$PORT"
else
  export ROS_MASTER_URI="$BI_DEMO_MASTER_URI"
  PORT="$(python -c 'import sys, urllib.parse; print(urllib.parse.urlparse(sys.argv[1]).port or 11311)' "$ROS_MASTER_URI")"
fi
echo "[demo] roslaunch -p $PORT bi_intent_ros demo.launch headless:=true $*   (ROS_MASTER_URI=$ROS_MASTER_URI)"
roslaunch -p "$PORT" bi_intent_ros demo.launch headless:=true out_dir:="$OUT" "$@" 2>&1 | tee "$OUT/launch.log" \
  | grep -E "episode_node|executive: planning failed|FATAL|ERROR" || true
if [ ! -f "$OUT/report.json" ]; then
  echo "[demo] FAILED: no report written (log: $OUT/launch.log)"; exit 1
fi
echo "[demo] outputs in $OUT:"
ls -1 "$OUT" | sed 's/^/  /'
python - "$OUT/report.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
keys = ["task_completed", "objects_moved_by_robot", "objects_moved_by_person",
        "robot_person_collisions", "min_clearance_m", "replans", "planning_time_median_ms",
        "intent_accuracy_pct", "reaction_time_median_ms", "reaction_time_p99_ms", "wall_time_s",
        "ssm", "ssm_min_margin_m", "protective_stops", "reduced_speed_time_s"]
print("[demo] report summary:")
for k in keys:
    print(f"  {k}: {d.get(k)}")
PY
