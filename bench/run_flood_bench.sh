#!/usr/bin/env bash
# Flood benchmark: 60 s at 100x the nominal chunk rate; accounting against the writer's
# own count, tick lateness vs idle, RSS drift (bench/flood_bench.py). Loopback-only DDS.
set -euo pipefail
cd "$(dirname "$0")/.."
export CYCLONEDDS_URI="file://$PWD/config/cyclonedds-loopback.xml"
export PYTHONPATH="${OPENRAL_BUILD_DIR:-$PWD/build}/python${PYTHONPATH:+:$PYTHONPATH}"
exec .venv/bin/python bench/flood_bench.py "$@"
