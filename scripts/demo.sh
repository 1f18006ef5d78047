#!/usr/bin/env bash
# Set up (apt, venv, build: scripts/setup.sh) and run the closed-loop pick-up demo: the HAL node
# on its embedded default (MuJoCo backend, shipped model, 20 Hz, loopback-only DDS) driven by the
# policy-side client in demo/ over DDS. Extra arguments go to demo/pick_demo.py, e.g.
#   bash scripts/demo.sh --backend twin
#   bash scripts/demo.sh --record out/pick.bag
#   bash scripts/demo.sh --secure      # DDS Security (SROS2), keystore made on the fly
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${OPENRAL_BUILD_DIR:-$ROOT/build}"
T0=$SECONDS
bash "$ROOT/scripts/setup.sh" --build-dir "$BUILD_DIR"
echo "demo.sh: set-up and build took $((SECONDS - T0)) s"
export CYCLONEDDS_URI="file://$ROOT/config/cyclonedds-loopback.xml"
export PYTHONPATH="$BUILD_DIR/python${PYTHONPATH:+:$PYTHONPATH}"
exec "$ROOT/.venv/bin/python" "$ROOT/demo/pick_demo.py" --build "$BUILD_DIR" "$@"
