#!/usr/bin/env bash
# Format and lint checks: every tracked C++ file is clang-format clean (.clang-format, Debian's
# clang-format 14) and the Python passes ruff (ruff.toml). --fix rewrites instead of checking.
# Called by scripts/test.sh; needs scripts/setup.sh's clang-format and .venv.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
FIX=0
[[ "${1:-}" == --fix ]] && FIX=1
mapfile -t CXX < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.c')
rc=0
if [[ $FIX == 1 ]]; then
  clang-format -i "${CXX[@]}"
  .venv/bin/ruff check --fix .
  exit 0
fi
if ! clang-format --dry-run --Werror "${CXX[@]}" 2>/tmp/openral-clang-format.$$; then
  head -40 /tmp/openral-clang-format.$$ >&2
  echo "lint.sh: C++ not clang-formatted ($(grep -c 'error:' /tmp/openral-clang-format.$$) places); run: bash scripts/lint.sh --fix" >&2
  rc=1
fi
rm -f /tmp/openral-clang-format.$$
.venv/bin/ruff check --output-format concise . || { echo "lint.sh: ruff found Python lint errors" >&2; rc=1; }
[[ $rc == 0 ]] && echo "lint.sh: ${#CXX[@]} C++ files formatted, Python lint clean"
exit $rc
