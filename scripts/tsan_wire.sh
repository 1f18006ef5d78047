#!/usr/bin/env bash
# The over-the-wire tests against a ThreadSanitizer build of the node (build-tsan, node only):
# every node process the tests start is the TSan one (OPENRAL_NODE_EXE), each writes its reports
# to a log directory, and any report fails the run. Needs `bash scripts/setup.sh` first (the venv
# and the normal build's Python module drive the tests).
#
# Usage: bash scripts/tsan_wire.sh [pytest args]   (default: the node, sources and writer-check wire tests)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD="${OPENRAL_TSAN_BUILD_DIR:-$ROOT/build-tsan}"
# -g1: line tables and function names, all that TSan's reports print (RelWithDebInfo's -O2 kept).
PATH="$ROOT/.venv/bin:$PATH" cmake -S . -B "$BUILD" -G Ninja -DOPENRAL_SANITIZE=thread \
  -DOPENRAL_BUILD_PYTHON=OFF -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target panda_mobile_hal
LOGS="$(mktemp -d)"
trap 'rm -rf "$LOGS"' EXIT
export OPENRAL_NODE_EXE="$BUILD/hal_node/panda_mobile_hal"
export TSAN_OPTIONS="log_path=$LOGS/tsan suppressions=$ROOT/config/tsan.supp ${TSAN_OPTIONS:-}"
export OPENRAL_TEST_DOMAIN="${OPENRAL_TEST_DOMAIN:-$((1 + $$ % 200))}"
if [[ $# -eq 0 ]]; then
  set -- tests/python/test_node_wire.py tests/python/test_sources_wire.py tests/python/test_writer_type_check.py
fi
.venv/bin/python -m pytest -q "$@"
if compgen -G "$LOGS/tsan.*" >/dev/null; then
  cat "$LOGS"/tsan.*
  echo "tsan_wire.sh: ThreadSanitizer reported the races above" >&2
  exit 1
fi
echo "tsan_wire.sh: no ThreadSanitizer reports"
