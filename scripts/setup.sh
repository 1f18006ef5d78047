#!/usr/bin/env bash
# Install everything this project needs on a Debian 12 machine and build it. Idempotent: apt
# packages already installed and an up-to-date venv are skipped; the CMake build is incremental.
#
# Usage: bash scripts/setup.sh [--build-dir DIR] [--cmake-args "ARGS"] [--no-apt] [--no-build] [--no-ros2]
# Environment (flags win):
#   OPENRAL_BUILD_DIR   build directory, relative to the repo or absolute (default: build)
#   OPENRAL_CMAKE_ARGS  extra CMake arguments, e.g. "-DOPENRAL_STRICT=ON"
#   OPENRAL_SKIP_APT=1  do not touch apt (you installed the packages yourself)
#   OPENRAL_SKIP_ROS2=1 do not make the test-only ROS 2 venvs (scripts/setup_ros2.sh)
#   PYTHON              interpreter the venv is made from (default: python3, must be >= 3.8)
#
# Afterwards `.venv/bin/python -c "import openral_hal"` works, and so do the Python classes
# generated from idl/ (`from openral_msgs.msg.dds_ import CartesianDeltaChunk_`).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${OPENRAL_BUILD_DIR:-build}"
CMAKE_EXTRA="${OPENRAL_CMAKE_ARGS:-}"
DO_APT=1
DO_BUILD=1
DO_ROS2=1
[[ "${OPENRAL_SKIP_APT:-0}" == 1 ]] && DO_APT=0
[[ "${OPENRAL_SKIP_ROS2:-0}" == 1 ]] && DO_ROS2=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) BUILD_DIR="$2"; shift 2 ;;
    --cmake-args) CMAKE_EXTRA="$2"; shift 2 ;;
    --no-apt) DO_APT=0; shift ;;
    --no-build) DO_BUILD=0; shift ;;
    --no-ros2) DO_ROS2=0; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
[[ "$BUILD_DIR" = /* ]] || BUILD_DIR="$ROOT/$BUILD_DIR"

log() { printf '[setup %(%H:%M:%S)T] %s\n' -1 "$*"; }
T0=$SECONDS

# ---- 1. Debian packages -------------------------------------------------------------------------
APT_PACKAGES=(
  build-essential g++ cmake ninja-build git pkg-config patch
  libmujoco-dev libqhull-dev libeigen3-dev
  libssl-dev openssl
  pybind11-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev libgtest-dev
  clang libclang-rt-14-dev clang-format ccache
  python3 python3-dev python3-venv python3-pip
  libosmesa6 libgl1-mesa-dri libegl1 libegl-mesa0 libpng-dev
)
if [[ $DO_APT == 1 ]]; then
  missing=()
  for p in "${APT_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [[ ${#missing[@]} -gt 0 ]]; then
    log "apt: installing ${missing[*]}"
    SUDO=""
    if [[ $(id -u) -ne 0 ]]; then
      command -v sudo >/dev/null || { echo "setup.sh: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
      SUDO=sudo
    fi
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update -q
    $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
  else
    log "apt: all ${#APT_PACKAGES[@]} packages already installed"
  fi
fi

# ---- ROS 2 peers for the interop tests (test-only venvs, pinned; cached) ------------------------
# scripts/setup_ros2.sh needs only python3-venv and the .msg files, not the build: it runs in the
# background (mostly downloads and pip) while Cyclone DDS, the venv and the C++ tree build. Its
# log is printed once it is done; its failure fails setup.
ROS2_PID=""
if [[ $DO_ROS2 == 1 ]]; then
  ROS2_LOG="$(mktemp /tmp/openral-setup-ros2.XXXXXX)"
  bash "$ROOT/scripts/setup_ros2.sh" >"$ROS2_LOG" 2>&1 &
  ROS2_PID=$!
  log "ros2: scripts/setup_ros2.sh started in the background (pid $ROS2_PID)"
  trap '[[ -n "$ROS2_PID" ]] && kill "$ROS2_PID" 2>/dev/null; rm -f "$ROS2_LOG"' EXIT
fi

# ---- 2. Cyclone DDS ------------------------------------------------------------------------------
# The project's own build (0.10.5 + third_party/cyclonedds/patches), cached by its inputs. The
# node, the bindings, idlc and the Python binding below all use this one prefix.
CDDS_PREFIX="$(bash "$ROOT/scripts/build_cyclonedds.sh")"
log "cyclonedds: $CDDS_PREFIX"

# ---- 3. Python venv -----------------------------------------------------------------------------
VENV="$ROOT/.venv"
PY="$VENV/bin/python"
PY_REQUIREMENTS=(
  "numpy" "pytest" "pytest-timeout" "hypothesis" "rosbags" "matplotlib" "mcap"
  "colcon-common-extensions" "ruff==0.17.7" "fast-simplification" "ray==2.61.0" "scikit-build-core"
)
# The binding is an sdist built against CDDS_PREFIX (its C extension links that libddsc, found
# through RPATH; its idlc plugin matches that idlc). It records the library's path, so it is
# rebuilt, never taken from pip's wheel cache, whenever the prefix changes.
CDDS_PY="cyclonedds==0.10.5"
REQ_STAMP="$VENV/.openral-requirements"
want_stamp="$(printf '%s\n' "${PY_REQUIREMENTS[@]}" "$CDDS_PY" "$CDDS_PREFIX" "$(sha256sum "$ROOT/client/pyproject.toml")")"

if [[ ! -x "$PY" ]]; then
  log "venv: creating $VENV"
  "${PYTHON:-python3}" -m venv "$VENV"
fi
if [[ ! -f "$REQ_STAMP" || "$(cat "$REQ_STAMP")" != "$want_stamp" ]]; then
  log "venv: installing ${PY_REQUIREMENTS[*]} $CDDS_PY"
  "$PY" -m pip install -q --upgrade pip wheel setuptools
  "$PY" -m pip install -q "${PY_REQUIREMENTS[@]}"
  CYCLONEDDS_HOME="$CDDS_PREFIX" LDFLAGS="-Wl,-rpath,$CDDS_PREFIX/lib" \
    "$PY" -m pip install -q --no-binary cyclonedds --no-cache-dir --force-reinstall --no-deps "$CDDS_PY"
  "$PY" -m pip install -q "$CDDS_PY"  # its pure-Python dependencies
  # The policy-side library (client/: openral_client), editable: demo, bench and tests import it;
  # its sources are read in place, so only a change of its pyproject.toml reinstalls it.
  "$PY" -m pip install -q --no-build-isolation -e "$ROOT/client"
  printf '%s' "$want_stamp" >"$REQ_STAMP"
else
  log "venv: requirements up to date"
fi
# The binding loads the libddsc of CYCLONEDDS_HOME first, then any on the library path (a system
# or ROS 2 Cyclone), and its own recorded path only last: pin CYCLONEDDS_HOME for this venv.
SITE="$("$PY" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
echo "import os; os.environ.setdefault('CYCLONEDDS_HOME', '$CDDS_PREFIX')" >"$SITE/openral_cyclonedds.pth"
# Fail now, not in the middle of the build, if the binding or its idlc plugin is unusable.
"$PY" -c "import cyclonedds.idl, cyclonedds.__idlc__, numpy, pytest, hypothesis, rosbags, gymnasium, tqdm" \
  || { echo "setup.sh: the venv is broken; remove $VENV and re-run" >&2; exit 1; }

# ---- 3b. The cameras' robosuite look ------------------------------------------------------------
# robosuite 1.5.2's meshes and textures from its wheel (checksum-verified, cached), and the render
# scene built from them: the node's cameras render it (.deps/robosuite-look).
log "robosuite look: $(PYTHON="$PY" bash "$ROOT/scripts/fetch_robosuite_assets.sh")"

# ---- 4. Build -----------------------------------------------------------------------------------
if [[ $DO_BUILD == 1 ]]; then
  log "cmake: configuring $BUILD_DIR ${CMAKE_EXTRA}"
  # shellcheck disable=SC2086  # CMAKE_EXTRA is a list of arguments on purpose
  PATH="$VENV/bin:$PATH" cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja \
    -DPython_EXECUTABLE="$PY" -DOPENRAL_REQUIRE_PYTHON_TYPES=ON $CMAKE_EXTRA
  log "cmake: building ($(nproc) cores)"
  PATH="$VENV/bin:$PATH" cmake --build "$BUILD_DIR" -j "$(nproc)"

  # Make `import openral_hal` and the generated IDL types importable from the venv.
  if compgen -G "$BUILD_DIR/python/openral_hal*.so" >/dev/null; then
    echo "$BUILD_DIR/python" >"$SITE/openral.pth"
    (cd / && "$PY" -c "import openral_hal, openral_msgs.msg.dds_") \
      || { echo "setup.sh: built, but 'import openral_hal' fails" >&2; exit 1; }
    log "python: $SITE/openral.pth -> $BUILD_DIR/python"
  fi
fi
# ---- 5. The ROS 2 peers started above ----------------------------------------------------------
if [[ -n "$ROS2_PID" ]]; then
  ros2_rc=0
  wait "$ROS2_PID" || ros2_rc=$?
  ROS2_PID=""
  cat "$ROS2_LOG"
  [[ $ros2_rc == 0 ]] || { echo "setup.sh: scripts/setup_ros2.sh failed (exit $ros2_rc)" >&2; exit 1; }
fi
log "done in $((SECONDS - T0)) s"
