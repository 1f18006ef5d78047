# The dependency scripts' cache (sourced by build_cyclonedds.sh and fetch_robosuite_assets.sh): a
# dependency is built into a prefix named by a hash of its inputs, whole once it holds
# .openral-complete, and <deps>/<name> links to the prefix in use, so a second run with the same
# inputs builds nothing and a run cut short is never taken for a finished one.

# reuse_prefix PREFIX LINK OUTPUT: if PREFIX is whole, point LINK at it, print OUTPUT and exit 0.
reuse_prefix() {
  [[ -f "$1/.openral-complete" ]] || return 0
  ln -sfn "$(basename "$1")" "$2"
  echo "$3"
  exit 0
}

# finish_prefix PREFIX LINK: PREFIX is whole; point LINK at it.
finish_prefix() {
  touch "$1/.openral-complete"
  ln -sfn "$(basename "$1")" "$2"
}

# has_sha256 FILE SHA256: FILE exists and its SHA-256 is SHA256.
has_sha256() { [[ -f "$1" ]] && echo "$2  $1" | sha256sum --quiet -c - 2>/dev/null; }
