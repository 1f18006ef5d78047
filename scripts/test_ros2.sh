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
rc=0
for distro in "${DISTROS[@]}"; do
  echo "=== test_ros2.sh: ROS 2 $distro ==="
  (
    # shellcheck source=ros2_env.sh
    source "$ROOT/scripts/ros2_env.sh" "$distro"
    export OPENRAL_ROS_DISTRO="$distro"
    cd "$ROOT/tests/ros2" && "$ROOT/.venv-ros-$distro/bin/python" -m pytest . ${OPENRAL_PYTEST_ARGS:-}
  ) || rc=1
done
exit $rc
