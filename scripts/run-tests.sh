#!/usr/bin/env bash
# The whole test suite: pytest over every package's test/ folder and tests/, then every rostest
# .test file (each starts its own roscore on a free port). Ends with one line that adds up both,
# "N passed, N failed", and exits non-zero when anything failed. Run through bin/ws-env.
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
OUT="$ROOT/out/test"; mkdir -p "$OUT"
mode="${1:-all}"
py_pass=0; py_fail=0; ros_pass=0; ros_fail=0; failed_suites=()

if [ "$mode" != "--ros" ]; then
  echo "=== pytest (libraries) ==="
  mapfile -t dirs < <(ls -d src/*/test tests 2>/dev/null)
  python -m pytest -q -p no:cacheprovider --junitxml="$OUT/pytest.xml" "${dirs[@]}" 2>&1 | tee "$OUT/pytest.log"
  summary="$(tail -n 1 "$OUT/pytest.log")"
  py_pass=$(grep -oE '[0-9]+ passed' <<<"$summary" | grep -oE '[0-9]+' || echo 0)
  py_fail=$(( $(grep -oE '[0-9]+ failed' <<<"$summary" | grep -oE '[0-9]+' || echo 0) + \
              $(grep -oE '[0-9]+ errors?' <<<"$summary" | grep -oE '[0-9]+' || echo 0) ))
  [ -z "$py_pass" ] && py_pass=0
  if [ "$py_pass" = 0 ] && [ "$py_fail" = 0 ]; then py_fail=1; failed_suites+=("pytest (no result)"); fi
  [ "$py_fail" != 0 ] && failed_suites+=("pytest")
fi

if [ "$mode" != "--unit" ]; then
  echo "=== rostest (ROS graph) ==="
  mapfile -t tests < <(find src tests -name '*.test' -path '*test*' | sort)
  for t in "${tests[@]}"; do
    pkg="$(cd "$(dirname "$t")" && while [ ! -f package.xml ] && [ "$PWD" != / ]; do cd ..; done; \
           sed -n 's:.*<name>\(.*\)</name>.*:\1:p' package.xml)"
    rel="${t#*/test/}"; [ "$rel" = "$t" ] && rel="${t#tests/}"
    log="$OUT/rostest-$(basename "$t" .test).log"
    printf 'rostest %s %s ... ' "$pkg" "$rel"
    start=$SECONDS
    if rostest --text "$pkg" "$rel" >"$log" 2>&1 && grep -q 'RESULT: SUCCESS' "$log"; then
      n=$(sed -n 's/.*\* TESTS: \([0-9]*\).*/\1/p' "$log" | tail -1)
      echo "ok (${n:-?} tests, $((SECONDS - start)) s)"; ros_pass=$((ros_pass + ${n:-1}))
    else
      echo "FAILED ($((SECONDS - start)) s), log $log"; tail -n 30 "$log"
      n=$(sed -n 's/.*\* FAILURES: \([0-9]*\).*/\1/p' "$log" | tail -1)
      e=$(sed -n 's/.*\* ERRORS: \([0-9]*\).*/\1/p' "$log" | tail -1)
      f=$(( ${n:-0} + ${e:-0} )); [ "$f" = 0 ] && f=1
      ros_fail=$((ros_fail + f)); failed_suites+=("$t")
    fi
  done
fi

echo "pytest: $py_pass passed, $py_fail failed; rostest: $ros_pass passed, $ros_fail failed"
[ ${#failed_suites[@]} -gt 0 ] && echo "failed: ${failed_suites[*]}"
echo "$((py_pass + ros_pass)) passed, $((py_fail + ros_fail)) failed"
[ $((py_fail + ros_fail)) -eq 0 ]
