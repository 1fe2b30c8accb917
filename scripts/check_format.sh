#!/usr/bin/env bash
# Fails when a C++ file differs from what clang-format (with .clang-format) makes of it.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cc' '*.h')
[ ${#files[@]} -gt 0 ] || exit 0
if ! clang-format --dry-run --Werror "${files[@]}" 2>/tmp/ffdtb-format.log; then
  grep -o '^[^:]*:[0-9]*' /tmp/ffdtb-format.log | sort -u | head -20 >&2
  echo "check_format: files above are not clang-formatted; run: clang-format -i \$(git ls-files '*.cc' '*.h')" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files clean"
