#!/usr/bin/env bash
# Build the libFuzzer targets (tests/fuzz, clang, ASan + UBSan) in build-fuzz and run each one,
# seeded from valid samples (tests/fuzz/make_seeds.py) plus the saved regressions
# (tests/fuzz/regressions/<target>/, every crash found becomes one). Prints per target: inputs
# run, exec/s, coverage (libFuzzer's cov = edges, ft = features). A crash fails the run and
# leaves its input in build-fuzz/fuzz-work/.
#
# Usage: bash scripts/fuzz.sh [--runs N | --seconds S] [target...]
#   CI:        bash scripts/fuzz.sh --seconds 10
#   benchmark: bash scripts/fuzz.sh --runs 1000000
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
LIMIT=(-runs=100000)
ASKED="--runs 100000"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs) LIMIT=(-runs="$2"); ASKED="--runs $2"; shift 2 ;;
    --seconds) LIMIT=(-max_total_time="$2"); ASKED="--seconds $2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) break ;;
  esac
done
BUILD="${OPENRAL_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
TARGETS=("$@")
[[ ${#TARGETS[@]} -gt 0 ]] || TARGETS=(fuzz_cdr_JointPositionChunk fuzz_cdr_CartesianDeltaChunk
  fuzz_cdr_GripperPositionChunk fuzz_cdr_BodyTwistChunk fuzz_cdr_ActionChunk fuzz_robot_description fuzz_node_config)

# A build dir configured before keeps its other options (CI builds the unit tests into the same
# instrumented tree and runs them there first); a new one gets only what fuzzing needs.
first=()
[[ -f "$BUILD/CMakeCache.txt" ]] || first=(-DBUILD_TESTING=OFF -DOPENRAL_BUILD_BENCH=OFF)
PATH="$ROOT/.venv/bin:$PATH" CC=clang CXX=clang++ cmake -S . -B "$BUILD" -G Ninja -DOPENRAL_FUZZ=ON \
  -DOPENRAL_BUILD_PYTHON=OFF "${first[@]}" >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target fuzz_all
PYTHONPATH="$ROOT/build/python" "$ROOT/.venv/bin/python" tests/fuzz/make_seeds.py "$BUILD/corpus"

# A small quarantine: the default 256 MiB one, with yaml-cpp's many small allocations, grows the
# YAML targets' RSS past libFuzzer's 2 GiB limit within 1e6 inputs (without one it stays ~65 MiB).
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:quarantine_size_mb=16}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
mkdir -p "$BUILD/fuzz-work"
printf '%-32s %10s %9s %6s %6s\n' target inputs exec/s cov ft
for t in "${TARGETS[@]}"; do
  work="$BUILD/fuzz-work/$t"
  mkdir -p "$work/corpus"
  regress="$ROOT/tests/fuzz/regressions/$t"
  if compgen -G "$regress/*" >/dev/null; then
    (cd "$work" && "$BUILD/tests/fuzz/$t" "$regress"/* >"$work/regressions.log" 2>&1) ||
      { cat "$work/regressions.log"; echo "fuzz.sh: $t fails a saved regression input" >&2; exit 1; }
  fi
  if ! (cd "$work" && "$BUILD/tests/fuzz/$t" "${LIMIT[@]}" -max_len=8192 -print_final_stats=1 \
        corpus "$BUILD/corpus/$t" >"$work/fuzz.log" 2>&1); then
    tail -40 "$work/fuzz.log"
    echo "fuzz.sh: $t crashed; its input is in $work (save it under tests/fuzz/regressions/$t/)" >&2
    exit 1
  fi
  done_line="$(grep -E '^#[0-9]+.*DONE' "$work/fuzz.log" | tail -1)"
  runs="$(grep -oE 'stat::number_of_executed_units: [0-9]+' "$work/fuzz.log" | grep -oE '[0-9]+$')"
  execs="$(grep -oE 'exec/s: [0-9]+' <<<"$done_line" | grep -oE '[0-9]+$')"
  cov="$(grep -oE 'cov: [0-9]+' <<<"$done_line" | grep -oE '[0-9]+$')"
  ft="$(grep -oE 'ft: [0-9]+' <<<"$done_line" | grep -oE '[0-9]+$')"
  printf '%-32s %10s %9s %6s %6s\n' "$t" "$runs" "$execs" "$cov" "$ft"
done
echo "reproduce: bash scripts/fuzz.sh $ASKED ${TARGETS[*]}"
