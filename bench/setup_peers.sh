#!/usr/bin/env bash
# Bench-only setup (not CI): the peers bench/run_all.sh measures against.
#  - .venv-robosuite: robosuite 1.5.2 on mujoco 3.3.7 (1.5.2 fails on mujoco 4), its own venv so
#    the project's venv keeps no second MuJoCo.
#  - stress-ng (apt) for the loaded tick-lateness runs.
# Idempotent: reruns only redo what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${OPENRAL_ROBOSUITE_VENV:-$PWD/.venv-robosuite}
if ! "$VENV/bin/python" -c "import robosuite, mujoco; assert robosuite.__version__ == '1.5.2' and mujoco.__version__ == '3.3.7'" 2>/dev/null; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet --upgrade pip
  "$VENV/bin/pip" install --quiet "robosuite==1.5.2" "mujoco==3.3.7"
fi
if ! command -v stress-ng >/dev/null; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  for i in 1 2 3 4 5; do $SUDO apt-get install -y stress-ng && break || sleep 10; done
fi
echo "bench peers ready: $VENV ($("$VENV/bin/python" -c 'import robosuite, mujoco; print("robosuite", robosuite.__version__, "mujoco", mujoco.__version__)' 2>/dev/null)), $(stress-ng --version 2>/dev/null | head -1)"
