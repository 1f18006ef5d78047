#!/usr/bin/env bash
# Build the Debian package openral-panda-mobile-hal_<version>_<arch>.deb (packaging/,
# docs/package.md) in build-deb/: Release, no tests, no Python module, the installed layout
# (-DOPENRAL_INSTALL_LAYOUT=ON: /etc/openral default configs, private libddsc via RUNPATH).
# Prints the .deb's path on stdout (logs go to stderr). Incremental: a second run rebuilds only
# what changed.
#
# Usage: bash scripts/build_package.sh
# Environment: OPENRAL_PACKAGE_BUILD_DIR (default <repo>/build-deb), OPENRAL_JOBS (default 2),
#   OPENRAL_PACKAGE_CMAKE_ARGS (extra CMake arguments, e.g. "-DOPENRAL_STRICT=ON").
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${OPENRAL_PACKAGE_BUILD_DIR:-$ROOT/build-deb}"
JOBS="${OPENRAL_JOBS:-2}"
log() { printf '[package %(%H:%M:%S)T] %s\n' -1 "$*" >&2; }

generator=()
command -v ninja >/dev/null && [[ ! -f "$BUILD/CMakeCache.txt" ]] && generator=(-G Ninja)
log "configure $BUILD ${OPENRAL_PACKAGE_CMAKE_ARGS:-}"
# shellcheck disable=SC2086  # OPENRAL_PACKAGE_CMAKE_ARGS is a list of arguments on purpose
nice -n 10 cmake -S "$ROOT" -B "$BUILD" "${generator[@]}" \
  -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DOPENRAL_BUILD_PYTHON=OFF \
  -DOPENRAL_INSTALL_LAYOUT=ON -DCMAKE_INSTALL_PREFIX=/usr ${OPENRAL_PACKAGE_CMAKE_ARGS:-} >&2
# Only what the package installs (the node, its man page); not the benchmarks or the renderer.
log "build panda_mobile_hal (-j$JOBS)"
nice -n 10 cmake --build "$BUILD" --target panda_mobile_hal -j "$JOBS" >&2
log "cpack"
version="$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$BUILD/CMakeCache.txt")"
arch="$(dpkg --print-architecture)"
deb="$BUILD/openral-panda-mobile-hal_${version}_${arch}.deb"
rm -f "$deb"
(cd "$BUILD" && nice -n 10 cpack -G DEB >&2)
[[ -f "$deb" ]] || { echo "build_package.sh: cpack made no $deb" >&2; exit 1; }
log "$(dpkg-deb -f "$deb" Package Version Depends | tr '\n' ' ')"
echo "$deb"
