# Shared by run.sh and test.sh: configure and build one build folder with ccache.
# Usage: source scripts/common.sh; ffdtb_build BUILD_DIR [extra cmake args...]
# FFDTB_BUILD_TARGETS="a b" builds only those targets (and what they need); unset: everything.
set -euo pipefail
FFDTB_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CCACHE_BASEDIR="$FFDTB_ROOT"   # cache hits across clones in other folders (CI)
export CCACHE_NOHASHDIR=1             # -g would otherwise key every object on the build folder
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-5G}"

ffdtb_build() {
  local build_dir="$1"
  shift
  cmake -S "$FFDTB_ROOT" -B "$build_dir" -G Ninja -DFFDTB_REQUIRE_ALL=ON "$@" >"$build_dir.configure.log" 2>&1 || {
    cat "$build_dir.configure.log"
    echo "configure failed (log: $build_dir.configure.log)" >&2
    return 1
  }
  local targets=()
  for t in ${FFDTB_BUILD_TARGETS:-}; do targets+=(--target "$t"); done
  cmake --build "$build_dir" -j "$(nproc)" "${targets[@]}"
}
