#!/usr/bin/env bash
# Fuzzes every reader of user files under ASan + UBSan for a bounded time each (docs/reliability.md)
# and fails on the first crash, leak-free timeout or sanitizer report; the crashing input is kept in
# build-fuzz/crashes/<target>/ (add it to fuzz/regressions/<target>/ with the fix, so every build
# replays it).
#   scripts/fuzz.sh [SECONDS_PER_TARGET]   default 25
# Seed corpora: fuzz/seeds/<target>/ and the repository's own scenario, sweep, suite, scene-spec
# and config files. Prints executions per target (the figures in docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-25}"
source scripts/common.sh
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Only the fuzz targets: the fuzz build leaves detector/ out, so ffdtb (which needs it) is not built.
FFDTB_BUILD_TARGETS=fuzz_all CC=clang CXX=clang++ ffdtb_build build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFFDTB_SANITIZE=ON \
  -DFFDTB_FUZZ=ON -DFFDTB_BUILD_TESTS=OFF

corpus=build-fuzz/corpus
rm -rf "$corpus" build-fuzz/crashes
for dir in fuzz/seeds/*/; do
  target=$(basename "$dir")
  mkdir -p "$corpus/$target" "build-fuzz/crashes/$target"
  cp "$dir"* "$corpus/$target/" 2>/dev/null || true
  cp fuzz/regressions/"$target"/* "$corpus/$target/" 2>/dev/null || true
done
# The repository's files: scenarios (0), sweeps (1) and suites (2) behind the loader byte.
n=0
for f in assets/scenarios/*.yaml assets/scenarios/ci/*.yaml; do
  { printf '\x00'; cat "$f"; } >"$corpus/fuzz_scenario_yaml/repo_$((n++))"
done
for f in assets/scenarios/sweeps/*.yaml; do
  { printf '\x01'; sed 's/^base: .*/base: base.yaml/' "$f"; } >"$corpus/fuzz_scenario_yaml/repo_$((n++))"
done
for f in assets/scenarios/suites/*.yaml; do
  { printf '\x02'; cat "$f"; } >"$corpus/fuzz_scenario_yaml/repo_$((n++))"
done
# Scene specs: the YAML blocks of docs/scenes.md.
awk '/^```yaml/{f=1; n++; next} /^```/{f=0} f{print > (dir "/doc_" n ".yaml")}' \
  dir="$corpus/fuzz_scene_spec" docs/scenes.md

status=0
for bin in build-fuzz/fuzz/fuzz_*; do
  target=$(basename "$bin")
  log="build-fuzz/$target.log"
  if "$bin" "$corpus/$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 \
      -max_len=8192 -print_final_stats=1 -artifact_prefix="build-fuzz/crashes/$target/" \
      >"$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
    tail -n 40 "$log"
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  printf 'fuzz.sh: %-22s %s, %s executions in %s s\n' "$target" "$result" "$execs" "$seconds"
done
exit "$status"
