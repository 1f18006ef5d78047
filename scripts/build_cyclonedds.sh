#!/usr/bin/env bash
# Build the Cyclone DDS the project runs on: upstream 0.10.5, checksum-verified, with the patches in
# third_party/cyclonedds/patches/, into a prefix the project owns. Prints that prefix on stdout
# (logs go to stderr). Cached: the prefix is named by a hash of the tarball checksum, the patches
# and the build options, so a second run with the same inputs builds nothing.
#
# Usage: bash scripts/build_cyclonedds.sh [--print-key]
# Environment:
#   OPENRAL_DEPS_DIR           where the source tarball and the prefix live (default: <repo>/.deps)
#   OPENRAL_CYCLONEDDS_TARBALL use this cyclonedds_0.10.5.orig.tar.gz instead of downloading it
#                              (still checksum-verified)
#
# The tarball comes through apt's own source download from the Debian archive this machine's apt
# already uses (its URI is read from apt at run time), with a deb-src entry for trixie in a
# private apt state directory: the system's apt lists are untouched.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VERSION=0.10.5
TARBALL_NAME="cyclonedds_${VERSION}.orig.tar.gz"
TARBALL_SHA256=84e3fc6af1dda2f128cda62efc56f8ef87f02a9db1414a63f52e387935837734
SOURCE_SUITE=trixie
PATCH_DIR="$ROOT/third_party/cyclonedds/patches"
DEPS="${OPENRAL_DEPS_DIR:-$ROOT/.deps}"
# Type discovery off: the node registers its types without XTypes type information (as
# rmw_cyclonedds does), so the TypeLookup service is unused code for it; off, Cyclone neither
# requests nor accepts Fast DDS 3's type objects, whose int8/uint8 members crash 0.10.x
# (docs/ros2.md). Topic discovery requires type discovery. No iceoryx (SHM) dependency.
CMAKE_OPTIONS=(
  -DCMAKE_BUILD_TYPE=RelWithDebInfo
  -DENABLE_SECURITY=ON -DENABLE_TYPE_DISCOVERY=OFF -DENABLE_TOPIC_DISCOVERY=OFF -DENABLE_SHM=OFF
  -DBUILD_IDLC=ON -DBUILD_DDSPERF=ON -DBUILD_EXAMPLES=OFF -DBUILD_TESTING=OFF -DBUILD_DOCS=OFF
)

# shellcheck source=prefix_cache.sh
source "$ROOT/scripts/prefix_cache.sh"
log() { printf '[cyclonedds %(%H:%M:%S)T] %s\n' -1 "$*" >&2; }
die() { echo "build_cyclonedds.sh: $*" >&2; exit 1; }

key="$( { echo "$TARBALL_SHA256"; echo "${CMAKE_OPTIONS[*]}"; cat "$PATCH_DIR"/*.patch; } | sha256sum | cut -c1-12)"
[[ "${1:-}" == --print-key ]] && { echo "$key"; exit 0; }
PREFIX="$DEPS/cyclonedds-$VERSION-$key"
reuse_prefix "$PREFIX" "$DEPS/cyclonedds" "$PREFIX"

verified() { has_sha256 "$1" "$TARBALL_SHA256"; }

fetch_with_apt() {
  local dest="$1" uri work
  # The main archive of the Debian release apt is configured for (not -security, -updates).
  uri="$(apt-get indextargets --format '$(REPO_URI) $(SUITE)' 'Origin: Debian' 2>/dev/null \
    | awk '$2 !~ /-/ { print $1; exit }')"
  if [[ -z "$uri" ]]; then  # lists not downloaded yet: read the sources files
    uri="$(grep -rhoE '^(URIs:|deb) +[a-z]+://[^ ]+' /etc/apt/sources.list /etc/apt/sources.list.d/ 2>/dev/null \
      | grep -v -e security -e updates | awk '{print $NF}' | head -1)"
  fi
  [[ -n "$uri" ]] || die "cannot find a Debian archive in apt's configuration to download $TARBALL_NAME from"
  work="$(mktemp -d)"
  mkdir -p "$work/lists/partial" "$work/cache/archives/partial" "$work/dl"
  echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] ${uri%/}/ $SOURCE_SUITE main" >"$work/sources.list"
  local apt_opts=(-o "Dir::State=$work" -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache"
    -o "Dir::Etc::SourceList=$work/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
    -o "APT::Sandbox::User=$(id -un)")
  log "downloading $TARBALL_NAME (deb-src $SOURCE_SUITE of ${uri%/})"
  apt-get -q "${apt_opts[@]}" update >&2 || die "apt-get update of the private $SOURCE_SUITE source list failed"
  # The version's .dsc and debian.tar.xz are not always served: apt then exits non-zero after the
  # tarball has landed, so the checksum decides, not the exit code.
  (cd "$work/dl" && apt-get -q "${apt_opts[@]}" source --download-only "cyclonedds=$VERSION-1" >&2) || true
  [[ -f "$work/dl/$TARBALL_NAME" ]] && mv "$work/dl/$TARBALL_NAME" "$dest"
  rm -rf "$work"
}

mkdir -p "$DEPS"
TARBALL="$DEPS/$TARBALL_NAME"
if [[ -n "${OPENRAL_CYCLONEDDS_TARBALL:-}" ]]; then
  TARBALL="$OPENRAL_CYCLONEDDS_TARBALL"
elif ! verified "$TARBALL"; then
  rm -f "$TARBALL"
  fetch_with_apt "$TARBALL"
fi
verified "$TARBALL" || die "$TARBALL is missing or its sha256 is not $TARBALL_SHA256"
log "$TARBALL_NAME verified (sha256 $TARBALL_SHA256)"

T0=$SECONDS
BUILD="$(mktemp -d "$DEPS/build-XXXXXX")"
trap 'rm -rf "$BUILD"' EXIT
mkdir "$BUILD/src"
tar -C "$BUILD/src" --strip-components=1 -xzf "$TARBALL"
for p in "$PATCH_DIR"/*.patch; do
  log "patch: $(basename "$p")"
  patch -d "$BUILD/src" -p1 --forward --quiet <"$p" >&2 || die "$(basename "$p") does not apply to $VERSION"
done
rm -rf "$PREFIX"
cmake -S "$BUILD/src" -B "$BUILD/build" -G Ninja -DCMAKE_INSTALL_PREFIX="$PREFIX" "${CMAKE_OPTIONS[@]}" >&2
log "building ($(nproc) cores)"
cmake --build "$BUILD/build" -j "$(nproc)" >&2
cmake --install "$BUILD/build" >&2
cp "$PATCH_DIR"/*.patch "$PREFIX/" 2>/dev/null || true
finish_prefix "$PREFIX" "$DEPS/cyclonedds"
log "installed into $PREFIX in $((SECONDS - T0)) s"
echo "$PREFIX"
