#!/usr/bin/env bash
# Node latency benchmark: end-to-end latency at 100/500 Hz, ddsperf floor, tick lateness at
# 500 Hz / 1 kHz for 60 s. Loopback-only DDS. Pass --rt for SCHED_FIFO + mlockall runs,
# --secure for the cost of DDS Security (e2e latency and CPU, off vs on).
set -euo pipefail
cd "$(dirname "$0")/.."
export CYCLONEDDS_URI="file://$PWD/config/cyclonedds-loopback.xml"
export PYTHONPATH="${OPENRAL_BUILD_DIR:-$PWD/build}/python${PYTHONPATH:+:$PYTHONPATH}"
exec .venv/bin/python bench/node_latency.py "$@"
