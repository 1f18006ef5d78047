#!/usr/bin/env bash
# Set up (scripts/setup.sh: apt, venv, build) and run every test: the C++ unit tests through
# ctest, then the Python contract and over-the-wire tests through pytest. Every DDS participant
# runs on the loopback-only config/cyclonedds-loopback.xml.
#
# Usage: bash scripts/test.sh [setup.sh options, e.g. --build-dir DIR --cmake-args "..."]
#        (OPENRAL_BUILD_DIR / OPENRAL_CMAKE_ARGS work too; extra pytest args: OPENRAL_PYTEST_ARGS)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${OPENRAL_BUILD_DIR:-build}"
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  [[ "${args[$i]}" == --build-dir ]] && BUILD_DIR="${args[$((i + 1))]}"
done
[[ "$BUILD_DIR" = /* ]] || BUILD_DIR="$ROOT/$BUILD_DIR"

T0=$SECONDS
bash "$ROOT/scripts/setup.sh" "$@"
T_SETUP=$((SECONDS - T0))

export CYCLONEDDS_URI="file://$ROOT/config/cyclonedds-loopback.xml"
export OPENRAL_BUILD_DIR="$BUILD_DIR"
export HYPOTHESIS_STORAGE_DIRECTORY="$BUILD_DIR/.hypothesis"
export PYTHONPATH="$BUILD_DIR/python${PYTHONPATH:+:$PYTHONPATH}"

lint_rc=0
bash "$ROOT/scripts/lint.sh" || lint_rc=$?

T1=$SECONDS
ctest_rc=0
# In parallel: the node tests (DDS participants on hashed domains, /dev/cpu_dma_latency) hold one
# RESOURCE_LOCK and so run one at a time; the core and simulation tests run beside them.
ctest --test-dir "$BUILD_DIR" --output-on-failure --timeout 600 --parallel "$(nproc)" || ctest_rc=$?
T_CTEST=$((SECONDS - T1))

T2=$SECONDS
pytest_rc=0
# shellcheck disable=SC2086  # OPENRAL_PYTEST_ARGS is a list on purpose
(cd "$ROOT" && "$ROOT/.venv/bin/python" -m pytest tests/python ${OPENRAL_PYTEST_ARGS:-}) || pytest_rc=$?
T_PYTEST=$((SECONDS - T2))
if [[ $pytest_rc == 5 ]]; then
  echo "test.sh: pytest collected no tests -- that is a failure, not a pass" >&2
fi

# Real ROS 2 peers (Jazzy and Kilted rclpy from the PyPI wheels) against the node.
T3=$SECONDS
ros2_rc=0
bash "$ROOT/scripts/test_ros2.sh" || ros2_rc=$?
T_ROS2=$((SECONDS - T3))

echo "test.sh: setup+build ${T_SETUP} s, lint (exit ${lint_rc}), ctest ${T_CTEST} s (exit ${ctest_rc}), pytest ${T_PYTEST} s (exit ${pytest_rc}), ROS 2 interop ${T_ROS2} s (exit ${ros2_rc})"
if [[ $lint_rc != 0 || $ctest_rc != 0 || $pytest_rc != 0 || $ros2_rc != 0 ]]; then
  exit 1
fi
