#!/usr/bin/env bash
# Idempotent workspace set-up: Debian packages, the virtual environment, the catkin build.
# Each step says its name before it runs; a failing step stops the script with that name.
# A second run with everything present only checks (seconds) and changes nothing.
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
VENV="$ROOT/.venv"
STAMP_DIR="$ROOT/.setup"
mkdir -p "$STAMP_DIR"
LOG="$STAMP_DIR/setup.log"
: >"$LOG"

step() {  # step NAME CMD... : run CMD, log its output, stop with the step name if it fails
  local name="$1"; shift
  printf '[setup] %s ... ' "$name"
  if "$@" >>"$LOG" 2>&1; then echo ok; else
    echo "FAILED"
    echo "[setup] step '$name' failed; last lines of $LOG:" >&2
    tail -n 25 "$LOG" >&2
    exit 1
  fi
}

apt_missing() {  # prints the packages of apt-packages.txt that are not installed
  local p
  for p in $(grep -v '^\s*#' "$ROOT/scripts/apt-packages.txt"); do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || echo "$p"
  done
}

SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
missing="$(apt_missing | tr '\n' ' ')"
if [ -n "${missing// /}" ]; then
  echo "[setup] Debian packages to install: $missing"
  step "apt-get update" $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q
  step "apt-get install" $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $missing
else
  echo "[setup] Debian packages: all present"
fi

# The venv is rebuilt when it is missing or broken (a half-finished first run).
if ! "$VENV/bin/python" -c 'import sys' >/dev/null 2>&1; then
  rm -rf "$VENV"
  step "create venv from /usr/bin/python3" /usr/bin/python3 -m venv --system-site-packages "$VENV"
fi
REQ_HASH="$(cat "$ROOT/requirements.txt" "$ROOT/requirements-nodeps.txt" | sha256sum | cut -c1-16)"
if [ "$(cat "$STAMP_DIR/pip.stamp" 2>/dev/null)" != "$REQ_HASH" ]; then
  step "pip install -r requirements.txt" "$VENV/bin/pip" install -q --disable-pip-version-check -r "$ROOT/requirements.txt"
  step "pip install --no-deps -r requirements-nodeps.txt" "$VENV/bin/pip" install -q --disable-pip-version-check --no-deps -r "$ROOT/requirements-nodeps.txt"
  step "check python imports" "$VENV/bin/python" -c 'import rospy, tf2_ros, numpy, cv2, pybullet, fcl, yaml, matplotlib, mediapipe'
  echo "$REQ_HASH" >"$STAMP_DIR/pip.stamp"
else
  echo "[setup] python packages: up to date"
fi

# catkin_make is incremental; a run with nothing changed takes a few seconds.
build() {
  cd "$ROOT" && PATH="$VENV/bin:$PATH" catkin_make --source "$ROOT" -DPYTHON_EXECUTABLE="$VENV/bin/python" \
    -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=OFF
}
step "catkin_make" build
echo "[setup] done: source nothing, use ./bin/* or make demo / make test"
