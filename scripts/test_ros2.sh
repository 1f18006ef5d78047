#!/usr/bin/env bash
# Over-the-wire tests against real ROS 2 stacks (tests/ros2): for each distro, the venv and the
# openral_msgs build of scripts/setup_ros2.sh, rclpy on rmw_fastrtps_cpp with the loopback-only
# Fast DDS profile, and the HAL node of the main build. Called by scripts/test.sh.
#
# Usage: bash scripts/test_ros2.sh [jazzy] [kilted]   (default: both; OPENRAL_BUILD_DIR = node build)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DISTROS=("$@")
[[ ${#DISTROS[@]} -gt 0 ]] || DISTROS=(jazzy kilted)
export OPENRAL_BUILD_DIR="${OPENRAL_BUILD_DIR:-$ROOT/build}"
export OPENRAL_TEST_DOMAIN="${OPENRAL_TEST_DOMAIN:-$((1 + $$ % 40))}"  # Jazzy counts up from it, Kilted from +20

bash "$ROOT/scripts/setup_ros2.sh" "${DISTROS[@]}"
# The distros run side by side (their domains are 20 apart and each test starts its own node);
# each one's output is printed whole when it is done, so the two logs do not interleave.
LOGS="$(mktemp -d)"
trap 'rm -rf "$LOGS"' EXIT
pids=()
for distro in "${DISTROS[@]}"; do
  (
    # shellcheck source=ros2_env.sh
    source "$ROOT/scripts/ros2_env.sh" "$distro"
    export OPENRAL_ROS_DISTRO="$distro"
    # shellcheck disable=SC2086  # OPENRAL_PYTEST_ARGS is a list on purpose
    cd "$ROOT/tests/ros2" && "$ROOT/.venv-ros-$distro/bin/python" -m pytest . ${OPENRAL_PYTEST_ARGS:-}
  ) >"$LOGS/$distro.log" 2>&1 &
  pids+=($!)
done
rc=0
for i in "${!DISTROS[@]}"; do
  distro_rc=0
  wait "${pids[$i]}" || distro_rc=$?
  echo "=== test_ros2.sh: ROS 2 ${DISTROS[$i]} (exit $distro_rc) ==="
  cat "$LOGS/${DISTROS[$i]}.log"
  [[ $distro_rc == 0 ]] || rc=1
done
exit $rc
