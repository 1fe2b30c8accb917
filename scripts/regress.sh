#!/usr/bin/env bash
# The CI regression gate: runs the CI suite (assets/scenarios/suites/ci.yaml) with the build in
# build/ and compares it with the shipped baseline (assets/baselines/ci.json); exits non-zero and
# prints what dropped when grasp success falls by more than chance explains or AP by more than the
# suite's margin (docs/scenarios.md, "The regression gate").
#   scripts/regress.sh            gate against the baseline (what .ci/run does after the tests)
#   scripts/regress.sh --update   rewrite the baseline deliberately (commit it with the reason)
# The verdict (gate.json) and its report (report.html: every check with its p-value beside the
# baseline) stay in out/gate/ci/, passed or failed, for CI to keep.
# Extra arguments go to `ffdtb regress` (e.g. -j 4). Build first (scripts/test.sh or run.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
ffdtb=build/bin/ffdtb
[ -x "$ffdtb" ] || { echo "regress.sh: $ffdtb not found; build first (scripts/test.sh)" >&2; exit 1; }
start=$(date +%s)
status=0
"$ffdtb" regress assets/scenarios/suites/ci.yaml --baseline assets/baselines/ci.json \
  --out out/gate/ci -j "$(nproc)" "$@" || status=$?
echo "regress.sh: gate took $(($(date +%s) - start)) s, exit $status"
exit "$status"
