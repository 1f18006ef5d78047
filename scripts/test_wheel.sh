#!/usr/bin/env bash
# Install test of the openral_client wheel (docs/python_package.md): builds it (`pip wheel client`:
# scikit-build-core, the openral_hal extension with the project's libddsc bundled, the generated
# modules, the client's data), installs it into a fresh venv under /tmp, outside the checkout, and
# runs `openral-eval --episodes 2` from a directory outside the checkout with nothing of the
# checkout in its environment, against the panda_mobile_hal on PATH. scripts/test_package.sh runs
# it while the Debian package's /usr/bin/panda_mobile_hal is installed.
#
# Checks: the wheel's tag is this interpreter's; it holds libddsc and the data; the installed
# client reads its data from the venv (not the checkout), imports openral_hal from the venv and
# maps the wheel's libddsc, finds the node on PATH; both episodes run to their end.
#
# Needs the venv of scripts/setup.sh (scikit-build-core, cyclonedds for the IDL types) and a
# panda_mobile_hal on PATH. The venv's dependencies (numpy, gymnasium, pyyaml, tqdm) come from
# pip's cache as setup.sh left it, or the index.
# Usage: bash scripts/test_wheel.sh
# Environment: OPENRAL_WHEEL_BUILD_DIR (the wheel's CMake tree, default <repo>/build-wheel: kept, so
#   a second run is incremental; a tree built with the same flags hands it its objects through
#   ccache), CMAKE_ARGS (more CMake arguments, e.g. -DOPENRAL_STRICT=ON), OPENRAL_JOBS (default 2),
#   OPENRAL_TEST_DOMAIN (the DDS domain).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PY="$ROOT/.venv/bin/python"
BUILD="${OPENRAL_WHEEL_BUILD_DIR:-$ROOT/build-wheel}"
DOMAIN="${OPENRAL_TEST_DOMAIN:-$((1 + $$ % 200))}"
log() { printf '[test_wheel %(%H:%M:%S)T] %s\n' -1 "$*"; }
fail() { echo "FAIL: $*" >&2; exit 1; }
elapsed() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }

NODE="$(command -v panda_mobile_hal)" || fail "no panda_mobile_hal on PATH (scripts/test_package.sh installs the package's)"
WORK="$(mktemp -d /tmp/test_wheel.XXXXXX)"
trap 'rm -rf "$WORK"' EXIT

T0=$(date +%s.%N)
log "pip wheel client (CMake tree $BUILD${CMAKE_ARGS:+, CMAKE_ARGS=$CMAKE_ARGS})"
# CMake's default compilers, as build/'s (scikit-build-core would take Python's sysconfig g++).
CC="${CC:-cc}" CXX="${CXX:-c++}" CMAKE_BUILD_PARALLEL_LEVEL="${OPENRAL_JOBS:-2}" nice -n 10 "$PY" -m pip wheel --no-build-isolation --no-deps \
  --wheel-dir "$WORK/dist" -C build-dir="$BUILD" "$ROOT/client" >"$WORK/build.log" 2>&1 \
  || { tail -n 40 "$WORK/build.log" >&2; fail "pip wheel client"; }
BUILD_S="$(elapsed "$T0")"
WHEELS=("$WORK"/dist/openral_client-*.whl)
[[ ${#WHEELS[@]} -eq 1 && -f "${WHEELS[0]}" ]] || fail "pip wheel made no single openral_client wheel: ${WHEELS[*]}"
WHEEL="${WHEELS[0]}"
ABI="$("$PY" -c 'import sys; print(f"cp{sys.version_info[0]}{sys.version_info[1]}")')"
[[ "$(basename "$WHEEL")" == "openral_client-"*"-$ABI-$ABI-linux_$(uname -m).whl" ]] || fail "wheel tag: $(basename "$WHEEL")"
"$PY" -m zipfile -l "$WHEEL" | awk 'NR > 1 { print $1 }' >"$WORK/contents"
for f in openral_hal.libs/libddsc.so.0 openral_client/data/config/panda_mobile/robot.yaml \
  openral_client/data/config/panda_mobile/tasks/pick_kettle.yaml openral_client/data/sim_backend/models/panda_mobile.xml \
  openral_client/data/config/cyclonedds-loopback.xml openral_client/data/idl/openral_msgs/msg/HalStatus.msg \
  openral_topics.py openral_type_hashes.py openral_msgs/msg/dds_/__init__.py openral_client/eval.py; do
  grep -qxF "$f" "$WORK/contents" || fail "the wheel lacks $f"
done
grep -qE "^openral_hal\.cpython-.*\.so$" "$WORK/contents" || fail "the wheel lacks the openral_hal extension"
log "built $(basename "$WHEEL") in $BUILD_S s: $(stat -c %s "$WHEEL") bytes, $(wc -l <"$WORK/contents") files"

T_VENV=$(date +%s.%N)
VENV="$WORK/venv"
"$("$PY" -c 'import sys; print(sys._base_executable)')" -m venv "$VENV"
"$VENV/bin/python" -m pip install -q "$WHEEL" >"$WORK/install.log" 2>&1 || { cat "$WORK/install.log" >&2; fail "pip install"; }
log "installed into a fresh venv $VENV in $(elapsed "$T_VENV") s"

# Nothing of the checkout: no PYTHONPATH, OPENRAL_*, CYCLONEDDS_URI; the node from PATH.
mkdir "$WORK/run"
cd "$WORK/run"
CLEAN=(env -i "PATH=$(dirname "$NODE"):/usr/bin:/bin" "HOME=$WORK/run" LANG=C.UTF-8)
SITE="$("${CLEAN[@]}" "$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["platlib"])')"
WHERE="$("${CLEAN[@]}" "$VENV/bin/python" -c '
import openral_hal, openral_topics
from openral_client import env, process, tasks
ddsc = {l.split()[-1] for l in open("/proc/self/maps") if "libddsc" in l}
print(process.REPO, process.DATA, process.LOOPBACK_CONFIG, env.ROBOT_YAML, tasks.TASKS_DIR, openral_hal.__file__,
      openral_topics.__file__, ",".join(sorted(ddsc)), process.node_executable(), sep="\n")')" \
  || fail "the installed client does not import"
mapfile -t W <<<"$WHERE"
[[ "${W[0]}" == None ]] || fail "the installed client thinks it runs from a checkout: ${W[0]}"
[[ "${W[1]}" == "$SITE/openral_client/data" ]] || fail "data root ${W[1]}, not the venv's"
for i in 2 3 4; do [[ -e "${W[$i]}" && "${W[$i]}" == "$SITE"/* ]] || fail "${W[$i]} is not in the venv"; done
for i in 5 6; do [[ "${W[$i]}" == "$SITE"/* ]] || fail "${W[$i]} is not the venv's"; done
[[ "${W[7]}" == "$SITE/openral_hal.libs/libddsc.so.0" ]] || fail "openral_hal maps libddsc from '${W[7]}'"
[[ "${W[8]}" == "$NODE" ]] || fail "the client found the node ${W[8]}, not $NODE"
log "installed client: data $SITE/openral_client/data, libddsc $SITE/openral_hal.libs, node ${W[8]}"

T_EVAL=$(date +%s.%N)
"${CLEAN[@]}" "$VENV/bin/openral-eval" --episodes 2 --domain "$DOMAIN" --cameras none --no-progress \
  --summary "$WORK/run/summary.json" >"$WORK/eval.log" 2>&1 || { cat "$WORK/eval.log" >&2; fail "openral-eval"; }
"$PY" - "$WORK/run/summary.json" <<'EOF' || { cat "$WORK/eval.log" >&2; fail "openral-eval's summary"; }
import json, sys
s = json.load(open(sys.argv[1]))
assert s["episodes_run"] == 2 and not s["errors"], s
assert all(e["steps"] > 0 and (e["success"] or e["failure"] or e["truncated"]) for e in s["episodes"]), s["episodes"]
EOF
log "openral-eval --episodes 2 from $WORK/run: $(tail -n 1 "$WORK/eval.log") ($(elapsed "$T_EVAL") s)"
log "PASS: wheel build $BUILD_S s, total $(elapsed "$T0") s"
