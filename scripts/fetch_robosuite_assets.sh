#!/usr/bin/env bash
# The cameras' robosuite look: robosuite 1.5.2's meshes, materials and textures (MIT licence,
# robosuite/LICENSE in the wheel), taken from its PyPI wheel without installing robosuite, and
# the render scene built from them (sim_backend/tools/robosuite_look.py). Prints the scene's
# path on stdout (logs go to stderr).
#
#   1. the wheel: `pip download robosuite==1.5.2 --no-deps`, checked against its SHA-256, kept in
#      a cache named by that checksum (a second run downloads nothing);
#   2. only the files the scene uses are extracted (large meshes simplified), into a prefix named
#      by the wheel's checksum and the generator's inputs, with MANIFEST.tsv (each file's
#      SHA-256 and the wheel member it came from);
#   3. <deps>/robosuite-look points at the newest prefix (the node's default scene path).
#
# Usage: bash scripts/fetch_robosuite_assets.sh [--print-key]
# Environment:
#   OPENRAL_DEPS_DIR         the prefix's parent (default: <repo>/.deps)
#   OPENRAL_CACHE_DIR        the wheel cache (default: ${XDG_CACHE_HOME:-~/.cache}/openral)
#   OPENRAL_ROBOSUITE_WHEEL  use this wheel instead of downloading it (still checksum-verified)
#   PYTHON                   an interpreter with numpy and fast-simplification (default: .venv's)
#   OPENRAL_LOOK_FACE_FRACTION  the fraction of a large mesh's triangles kept (default 0.03; 1 = all,
#                            at about 8x the render time: docs/cameras.md)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VERSION=1.5.2
WHEEL_NAME="robosuite-${VERSION}-py3-none-any.whl"
WHEEL_SHA256=b9e02df55de8949739de6ba1d196d2ba59cf33c51a76efcfbe5c2f73cdcf99ce
DEPS="${OPENRAL_DEPS_DIR:-$ROOT/.deps}"
CACHE="${OPENRAL_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/openral}/robosuite-$WHEEL_SHA256"
PY="${PYTHON:-$ROOT/.venv/bin/python}"
TOOLS="$ROOT/sim_backend/tools"

# shellcheck source=prefix_cache.sh
source "$ROOT/scripts/prefix_cache.sh"
log() { printf '[robosuite-assets %(%H:%M:%S)T] %s\n' -1 "$*" >&2; }
die() { echo "fetch_robosuite_assets.sh: $*" >&2; exit 1; }

FACE_FRACTION="${OPENRAL_LOOK_FACE_FRACTION:-0.03}"
key="$( { echo "$WHEEL_SHA256 $FACE_FRACTION"; cat "$TOOLS/robosuite_look.py" "$TOOLS/mesh_decimate.py" \
  "$ROOT/sim_backend/models/panda_mobile.xml"; } | sha256sum | cut -c1-12)"
[[ "${1:-}" == --print-key ]] && { echo "$key"; exit 0; }
PREFIX="$DEPS/robosuite-look-$VERSION-$key"
SCENE="$PREFIX/panda_mobile_look.xml"
reuse_prefix "$PREFIX" "$DEPS/robosuite-look" "$SCENE"

verified() { has_sha256 "$1" "$WHEEL_SHA256"; }

WHEEL="$CACHE/$WHEEL_NAME"
if [[ -n "${OPENRAL_ROBOSUITE_WHEEL:-}" ]]; then
  WHEEL="$OPENRAL_ROBOSUITE_WHEEL"
  verified "$WHEEL" || die "$WHEEL is not robosuite $VERSION's wheel (SHA-256 $WHEEL_SHA256)"
elif ! verified "$WHEEL"; then
  log "downloading $WHEEL_NAME (157 MB) from PyPI"
  mkdir -p "$CACHE"
  rm -f "$WHEEL"
  "$PY" -m pip download -q --no-deps --only-binary :all: "robosuite==$VERSION" -d "$CACHE" >&2
  verified "$WHEEL" || { rm -f "$WHEEL"; die "the downloaded $WHEEL_NAME does not have SHA-256 $WHEEL_SHA256"; }
fi

log "building the look scene into $PREFIX"
rm -rf "$PREFIX"
mkdir -p "$PREFIX"
(cd "$TOOLS" && "$PY" robosuite_look.py --wheel "$WHEEL" --model "$ROOT/sim_backend/models/panda_mobile.xml" \
  --out "$PREFIX" --face-fraction "$FACE_FRACTION") >&2
finish_prefix "$PREFIX" "$DEPS/robosuite-look"
echo "$SCENE"
