#!/usr/bin/env bash
# Fleet benchmark: N = 1, 2, 4, 8 namespaced nodes at 50 Hz on one domain (bench/fleet_bench.py).
set -euo pipefail
cd "$(dirname "$0")/.."
export CYCLONEDDS_URI="file://$PWD/config/cyclonedds-loopback.xml"
export PYTHONPATH="${OPENRAL_BUILD_DIR:-$PWD/build}/python${PYTHONPATH:+:$PYTHONPATH}"
exec .venv/bin/python bench/fleet_bench.py "$@"
