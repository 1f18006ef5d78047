#!/usr/bin/env bash
# The policy link's threads under ThreadSanitizer: bindings/policy_link.cpp and its driver
# tests/cpp/tools/link_threads.cpp compiled with -fsanitize=thread (against the normal build's
# libraries, which TSan does not instrument: a race inside Cyclone or the node's libraries is not
# this check's), run against a real lockstep MuJoCo node with two cameras; any report fails.
# Cyclone itself is not instrumented: config/tsan.supp (the node's TSan stage's) ignores what
# libddsc calls. Needs the normal build (scripts/setup.sh) first.
#
# Usage: bash scripts/tsan_link.sh [steps]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${OPENRAL_BUILD_DIR:-$ROOT/build}"
OUT="$(mktemp -d)"
trap 'kill "${NODE:-0}" 2>/dev/null || true; rm -rf "$OUT"' EXIT
CDDS="$(ls -d "$ROOT"/.deps/cyclonedds-0.10.5-*/ | head -1)"
FLAGS=(-std=c++17 -O1 -g -fsanitize=thread -fno-omit-frame-pointer -I"$ROOT/bindings" -I"$ROOT/hal_node/include"
       -I"$BUILD/idl" -I"$ROOT/sim_backend/include" -isystem "$CDDS/include")
for f in bindings/policy_link.cpp bindings/slot_inverse.cpp tests/cpp/tools/link_threads.cpp; do
  c++ "${FLAGS[@]}" -c "$ROOT/$f" -o "$OUT/$(basename "$f" .cpp).o" &
done
wait
# slot_inverse.cpp: no fused multiply-adds, as in the module (bindings/CMakeLists.txt).
c++ "${FLAGS[@]}" -ffp-contract=off -c "$ROOT/bindings/slot_inverse.cpp" -o "$OUT/slot_inverse.o"
c++ -fsanitize=thread -o "$OUT/link_threads" "$OUT"/*.o -Wl,-rpath,"$CDDS/lib" \
  "$BUILD/hal_node/libopenral_hal_node.a" "$BUILD/sim_backend/libopenral_sim.a" "$BUILD/hal_node/libopenral_hal_core.a" \
  "$BUILD/idl/libopenral_msgs.a" "$CDDS/lib/libddsc.so" -lspdlog -lfmt -lyaml-cpp -lcrypto -lmujoco -ldl -lpthread
export CYCLONEDDS_URI="file://$ROOT/config/cyclonedds-loopback.xml"
DOMAIN="${OPENRAL_TEST_DOMAIN:-$((1 + $$ % 200))}"
"$BUILD/hal_node/panda_mobile_hal" --domain "$DOMAIN" --backend mujoco --rate 20 --lockstep --lockstep-wait 1.0 \
  --cameras robot0_eye_in_hand,robot0_agentview_left >"$OUT/node.log" 2>&1 &
NODE=$!
rc=0
TSAN_OPTIONS="log_path=$OUT/tsan suppressions=$ROOT/config/tsan.supp ${TSAN_OPTIONS:-}" "$OUT/link_threads" --domain "$DOMAIN" \
  --robot-yaml "$ROOT/config/panda_mobile/robot.yaml" --steps "${1:-200}" || rc=$?
if compgen -G "$OUT/tsan.*" >/dev/null; then
  cat "$OUT"/tsan.*
  echo "tsan_link.sh: ThreadSanitizer reported the races above" >&2
  exit 1
fi
if [[ $rc != 0 ]]; then
  echo "tsan_link.sh: link_threads failed ($rc); the node's log:" >&2
  tail -20 "$OUT/node.log" >&2
  exit "$rc"
fi
echo "tsan_link.sh: no ThreadSanitizer reports"
