#!/usr/bin/env bash
# Every benchmark figure in one run, with its peers side by side: one table, one JSON file
# (default out/bench.json, with machine info). Not part of CI (bench/README.md says how long).
#   bash bench/run_all.sh [--quick] [--json PATH] [--build DIR]
# From a clean checkout it first runs scripts/setup.sh (project build + venv) and
# bench/setup_peers.sh (robosuite 1.5.2 venv, stress-ng); both skip what is already there.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${OPENRAL_BUILD_DIR:-$PWD/build}
if [ ! -x "$BUILD/hal_node/panda_mobile_hal" ] || [ ! -x .venv/bin/python ]; then
  bash scripts/setup.sh
fi
bash bench/setup_peers.sh
nice -n 5 cmake --build "$BUILD" -j2 --target panda_mobile_hal bench_backend_step e2e_client openral_alloc_counter \
  bench_camera_render
export CYCLONEDDS_URI="file://$PWD/config/cyclonedds-loopback.xml"
export PYTHONPATH="$BUILD/python${PYTHONPATH:+:$PYTHONPATH}"
exec .venv/bin/python bench/run_all.py --build "$BUILD" "$@"
