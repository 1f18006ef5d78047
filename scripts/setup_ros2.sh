#!/usr/bin/env bash
# Test-only ROS 2 peers from the PyPI wheels: one venv per distro (.venv-ros-jazzy: ros-jazzy-*,
# Fast DDS 2.14; .venv-ros-kilted: the unprefixed ros-*, Fast DDS 3.2), pinned in
# config/ros2/requirements-<distro>.txt, and idl/openral_msgs built in each as an ament interface
# package with colcon (into build-ros2/<distro>/install). Idempotent: a venv whose requirements
# are unchanged and an install whose .msg files are unchanged are kept.
#
# Usage: bash scripts/setup_ros2.sh [jazzy] [kilted]     (default: both)
# Prints, per distro, the environment the tests need (scripts/ros2_env.sh <distro> sets it).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DISTROS=("$@")
[[ ${#DISTROS[@]} -gt 0 ]] || DISTROS=(jazzy kilted)
log() { printf '[setup_ros2 %(%H:%M:%S)T] %s\n' -1 "$*"; }

# build_msgs DISTRO SRC WORK INSTALL: colcon-build the interface package in SRC, unless INSTALL
# was built from the same sources.
build_msgs() {
  local distro="$1" src="$2" work="$3" install="$4" venv="$ROOT/.venv-ros-$1" sum
  sum="$(cat "$src"/package.xml "$src"/CMakeLists.txt "$src"/msg/*.msg "$ROOT/config/ros2/requirements-$distro.txt" | sha256sum | cut -c1-16)"
  if [[ -f "$install/.openral-src" && "$(cat "$install/.openral-src")" == "$sum" ]]; then
    log "$distro: $(basename "$install") up to date"
    return
  fi
  log "$distro: building $src with colcon into $install"
  rm -rf "$work" "$install"
  mkdir -p "$work"
  (
    cd "$work"
    export PATH="$venv/bin:$PATH" CMAKE_PREFIX_PATH="$venv" AMENT_PREFIX_PATH="$venv"
    export CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-2}"
    "$venv/bin/colcon" --log-base "$work/log" build --base-paths "$src" \
      --build-base "$work/build" --install-base "$install" --merge-install \
      --event-handlers console_cohesion- summary- \
      --cmake-args -DBUILD_TESTING=OFF -DPython3_EXECUTABLE="$venv/bin/python" >"$work/colcon.log" 2>&1
  ) || { tail -n 40 "$work/colcon.log" >&2; echo "setup_ros2.sh: $distro: $src failed to build (log: $work/colcon.log)" >&2; exit 1; }
  echo "$sum" >"$install/.openral-src"
}

for distro in "${DISTROS[@]}"; do
  req="$ROOT/config/ros2/requirements-$distro.txt"
  [[ -f "$req" ]] || { echo "setup_ros2.sh: no $req (distros: jazzy, kilted)" >&2; exit 2; }
  venv="$ROOT/.venv-ros-$distro"
  stamp="$venv/.openral-requirements"
  if [[ ! -x "$venv/bin/python" ]]; then
    log "$distro: creating $venv"
    "${PYTHON:-python3}" -m venv "$venv"
  fi
  if [[ ! -f "$stamp" ]] || ! cmp -s "$req" "$stamp"; then
    log "$distro: installing $(grep -c '^[a-z]' "$req") pinned requirements"
    "$venv/bin/python" -m pip install -q -r "$req"
    cp "$req" "$stamp"
  else
    log "$distro: requirements up to date"
  fi

  out="$ROOT/build-ros2/$distro"
  build_msgs "$distro" "$ROOT/idl/openral_msgs" "$out/openral_msgs" "$out/install"
  # The wrong type of the tests: the same package and type names, rows of int64
  # (tests/ros2/wrong_msgs), built from the same package files, and the node's own HalStatus and
  # DropEvent, so that one wrong policy process can watch what the node does with it.
  wrong_src="$out/wrong_src/openral_msgs"
  mkdir -p "$wrong_src/msg"
  cp "$ROOT"/idl/openral_msgs/{package.xml,CMakeLists.txt} "$wrong_src/"
  rm -f "$wrong_src"/msg/*.msg
  cp "$ROOT"/tests/ros2/wrong_msgs/*.msg "$ROOT"/idl/openral_msgs/msg/{HalStatus,DropEvent}.msg "$wrong_src/msg/"
  build_msgs "$distro" "$wrong_src" "$out/wrong" "$out/wrong_install"
done
log "done"
