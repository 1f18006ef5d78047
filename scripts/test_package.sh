#!/usr/bin/env bash
# Install test of the Debian package (docs/package.md), on this machine: builds the .deb
# (scripts/build_package.sh), installs it with `dpkg -i`, starts the installed node the way
# openral-hal@pkgtest.service would, checks it, and always removes the package again (`dpkg -r`,
# then `dpkg --purge` once the leftovers are checked), whatever failed.
#
# The node runs under systemd when this machine runs it (systemctl start), else with the unit's
# settings applied by hand: tests/package/unit_exec.py merges the installed unit with the drop-ins
# the installed generator writes, and the node starts as the unit's User= with its environment,
# LimitRTPRIO=/LimitMEMLOCK= (prlimit), CPUAffinity= (taskset), NoNewPrivileges= and an empty
# capability bounding set (setpriv). A machine whose root may not raise hard limits (no
# CAP_SYS_RESOURCE, e.g. a container) gets the two limits' effect from CAP_SYS_NICE + CAP_IPC_LOCK
# instead, and the report says so.
#
# Checks: --version (version, Cyclone 0.10.5 + the project's patches); the node loads the private
# libddsc; Depends from dpkg-shlibdeps without libddsc; the man page lists exactly --help's
# options; the service user exists; a Python client on loopback sees joint_states under
# /pkgtest; --require-rt succeeds with the unit's grant (and exits 3 without it); the tick thread
# is SCHED_FIFO at the configured priority on its CPU, memory is locked, the process runs on the
# unit's CPUs as the service user; SIGTERM stops it with exit 0; after `dpkg -r` only conffiles
# remain of the package's files, and after the purge nothing. Then, with the package installed,
# the openral_client wheel (scripts/test_wheel.sh): built, installed into a fresh venv outside the
# checkout, `openral-eval --episodes 2` there against /usr/bin/panda_mobile_hal.
#
# Needs root, the venv of scripts/setup.sh (.venv with cyclonedds, build/python's types).
# Usage: bash scripts/test_package.sh
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PKG=openral-panda-mobile-hal
INSTANCE=pkgtest
UNIT_NAME="openral-hal@$INSTANCE.service"
UNIT_FILE=/usr/lib/systemd/system/openral-hal@.service
GENERATOR=/usr/lib/systemd/system-generators/openral-hal-generator
INSTANCE_ENV=/etc/openral/hal-$INSTANCE.env
PY="$ROOT/.venv/bin/python"
# Every participant of this test, the client's and the node's, on the loopback-only config.
export CYCLONEDDS_URI="file://$ROOT/config/cyclonedds-loopback.xml"
DOMAIN="${OPENRAL_TEST_DOMAIN:-$((1 + $$ % 200))}"

T0=$(date +%s.%N)
log() { printf '[test_package %(%H:%M:%S)T] %s\n' -1 "$*"; }
fail() { echo "FAIL: $*" >&2; exit 1; }
elapsed() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }

[[ $EUID -eq 0 ]] || fail "needs root (dpkg -i / dpkg -r)"
[[ -x "$PY" ]] && "$PY" -c 'import cyclonedds, sensor_msgs.msg.dds_' 2>/dev/null \
  || fail "no .venv with cyclonedds and the build's Python types: run bash scripts/setup.sh"
if dpkg-query -W -f='${Status}' "$PKG" 2>/dev/null | grep -q 'ok installed'; then
  fail "$PKG is already installed; this test installs and removes it (dpkg -r $PKG first)"
fi
[[ ! -e "$INSTANCE_ENV" ]] || fail "$INSTANCE_ENV exists (another run of this test?)"

WORK="$(mktemp -d /tmp/test_package.XXXXXX)"
chmod 755 "$WORK"
NODE_PID=""
SYSTEMD=no
if [[ "$(systemctl is-system-running 2>/dev/null || true)" =~ ^(running|degraded)$ ]]; then SYSTEMD=yes; fi
INSTALLED=no
RESULT=0

stop_node() {
  if [[ $SYSTEMD == yes ]]; then
    systemctl stop "$UNIT_NAME" 2>/dev/null || true
  elif [[ -n "$NODE_PID" ]] && kill -0 "$NODE_PID" 2>/dev/null; then
    kill -TERM "$NODE_PID" 2>/dev/null || true
    for _ in $(seq 100); do kill -0 "$NODE_PID" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$NODE_PID" 2>/dev/null || true
  fi
}

# After dpkg -r: of the files `dpkg -L` listed, only conffiles may remain; a directory may remain
# if something is in it or another package owns it.
check_removed() {
  local p left=0
  while IFS= read -r p; do
    [[ -e "$p" || -L "$p" ]] || continue
    if [[ -d "$p" && ! -L "$p" ]]; then
      if [[ -z "$(ls -A "$p")" ]] && ! dpkg -S "$p" >/dev/null 2>&1; then
        echo "  left behind: empty directory $p" >&2; left=1
      fi
    elif ! grep -qxF "$p" "$WORK/conffiles"; then
      echo "  left behind: $p (not a conffile)" >&2; left=1
    fi
  done <"$WORK/files"
  return $left
}

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  stop_node
  rm -f "$INSTANCE_ENV"
  rm -rf "$STAGE"
  if [[ $INSTALLED == yes ]]; then
    log "dpkg -r $PKG"
    if dpkg -r "$PKG" >"$WORK/dpkg-r.log" 2>&1; then
      if check_removed; then
        log "after dpkg -r: no files of the package left but its $(wc -l <"$WORK/conffiles") conffiles" \
          "($(dpkg-query -W -f='${Status}' "$PKG"))"
      else
        echo "FAIL: dpkg -r left files behind" >&2; rc=1
      fi
      dpkg --purge "$PKG" >>"$WORK/dpkg-r.log" 2>&1 || { echo "FAIL: dpkg --purge" >&2; rc=1; }
      if [[ -e /etc/openral ]]; then echo "FAIL: /etc/openral still there after the purge" >&2; rc=1; fi
    else
      cat "$WORK/dpkg-r.log" >&2; echo "FAIL: dpkg -r $PKG" >&2; rc=1
    fi
  fi
  if [[ $rc -ne 0 && -f "$WORK/node.log" ]]; then
    echo "--- node log (tail) ---" >&2; tail -n 30 "$WORK/node.log" >&2
  fi
  rm -rf "$WORK"
  if [[ $rc -eq 0 ]]; then log "PASS (total $(elapsed "$T0") s)"; else log "FAILED (rc $rc)"; fi
  exit "$rc"
}
# Helpers the sandboxed node runs go where its sandbox still sees them: PrivateTmp hides /tmp
# (and with it a checkout under /tmp), ProtectHome hides /root and /home, /run stays visible.
STAGE=/run/openral-pkgtest
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- build ---------------------------------------------------------------------------------
log "building the package (scripts/build_package.sh)"
DEB="$(bash scripts/build_package.sh 2>"$WORK/build.log")" || { tail -n 40 "$WORK/build.log" >&2; fail "build_package.sh"; }
BUILD_S="$(elapsed "$T0")"
VERSION="$(dpkg-deb -f "$DEB" Version)"
SIZE="$(stat -c %s "$DEB")"
INSTALLED_KB="$(dpkg-deb -f "$DEB" Installed-Size)"
log "built $(basename "$DEB") in $BUILD_S s: $SIZE bytes ($((SIZE / 1024)) KiB), installed size $INSTALLED_KB KiB"
DEPENDS="$(dpkg-deb -f "$DEB" Depends)"
log "Depends: $DEPENDS"
grep -qi -e ddsc -e cyclone <<<"$DEPENDS" && fail "Depends names the private Cyclone DDS: $DEPENDS"
grep -q libmujoco <<<"$DEPENDS" || fail "Depends lacks libmujoco (dpkg-shlibdeps did not run?)"

# --- install -------------------------------------------------------------------------------
T_INSTALL=$(date +%s.%N)
log "dpkg -i $(basename "$DEB")"
INSTALLED=yes
dpkg -i "$DEB" >"$WORK/dpkg-i.log" 2>&1 || { cat "$WORK/dpkg-i.log" >&2; fail "dpkg -i"; }
dpkg -L "$PKG" >"$WORK/files"
dpkg-query -W -f='${Conffiles}\n' "$PKG" | awk 'NF { print $1 }' >"$WORK/conffiles"
log "installed: $(grep -c . "$WORK/files") paths, conffiles: $(tr '\n' ' ' <"$WORK/conffiles")"
for f in /etc/openral/panda_mobile/node.yaml /etc/openral/cyclonedds-loopback.xml /etc/openral/hal.env; do
  grep -qxF "$f" "$WORK/conffiles" || fail "$f is not a conffile"
done

USER_LINE="$(getent passwd openral-hal)" || fail "postinst created no user openral-hal"
[[ "$USER_LINE" == *:/usr/sbin/nologin ]] || fail "openral-hal may log in: $USER_LINE"

VERSION_TEXT="$(/usr/bin/panda_mobile_hal --version)"
log "--version: $(tr '\n' ' ' <<<"$VERSION_TEXT")"
grep -q "panda_mobile_hal $VERSION " <<<"$VERSION_TEXT" || fail "--version does not print $VERSION"
grep -q "git [0-9a-f]\{7,\}" <<<"$VERSION_TEXT" || fail "--version prints no git revision"
for p in third_party/cyclonedds/patches/*.patch; do
  n="$(basename "$p" .patch)"
  grep -q "Cyclone DDS 0.10.5 .*$n" <<<"$VERSION_TEXT" || fail "--version lacks Cyclone DDS 0.10.5 + $n"
done
LDDSC="$(env -u LD_LIBRARY_PATH ldd /usr/bin/panda_mobile_hal | awk '$1 == "libddsc.so.0" { print $3 }')"
[[ "$LDDSC" == /usr/lib/$PKG/libddsc.so.0 ]] || fail "the node resolves libddsc.so.0 to '$LDDSC'"
for p in auth ac crypto; do
  [[ -f /usr/lib/$PKG/libdds_security_$p.so ]] || fail "no DDS Security plugin $p beside libddsc"
done
grep -q "^model: /usr/share/$PKG/models/panda_mobile.xml" /etc/openral/panda_mobile/robot.yaml \
  || fail "robot.yaml's model: does not name the installed MJCF"

# The man page documents exactly the options of --help.
/usr/bin/panda_mobile_hal --help | grep -E '^  +-' | grep -oE -- '--[a-z][a-z-]*' | sort -u >"$WORK/help.opts"
zcat /usr/share/man/man1/panda_mobile_hal.1.gz | sed 's/\\-/-/g' | awk 'p == ".TP" { print } { p = $0 }' \
  | grep -oE -- '--[a-z][a-z-]*' | sort -u >"$WORK/man.opts"
diff -u "$WORK/help.opts" "$WORK/man.opts" >"$WORK/opts.diff" \
  || { cat "$WORK/opts.diff" >&2; fail "panda_mobile_hal(1) and --help list different options (- help, + man)"; }
log "man page: the $(wc -l <"$WORK/man.opts") options of --help"

# The installed defaults: no --config, no CYCLONEDDS_URI -> /etc/openral's node.yaml and the
# installed loopback-only Cyclone config (the same file as the repository's).
cmp -s /etc/openral/cyclonedds-loopback.xml config/cyclonedds-loopback.xml \
  || fail "/etc/openral/cyclonedds-loopback.xml differs from config/cyclonedds-loopback.xml"
env -u CYCLONEDDS_URI setpriv --reuid=openral-hal --regid=openral-hal --init-groups --no-new-privs \
  --inh-caps=-all --bounding-set=-all /usr/bin/panda_mobile_hal --domain "$DOMAIN" --duration 0.2 \
  >"$WORK/defaults.log" 2>&1 || { cat "$WORK/defaults.log" >&2; fail "the node with its installed defaults"; }
grep -q 'using the loopback-only config /etc/openral/cyclonedds-loopback.xml' "$WORK/defaults.log" \
  && grep -q 'stopped after' "$WORK/defaults.log" || { cat "$WORK/defaults.log" >&2; fail "installed defaults not used"; }
log "installed defaults: /etc/openral/panda_mobile/node.yaml, /etc/openral/cyclonedds-loopback.xml (ran 0.2 s as openral-hal)"
# The cameras render robosuite's look from the package, as a source build's do.
LOOK=/usr/share/openral-panda-mobile-hal/robosuite-look
grep -q "cameras: scene $LOOK/panda_mobile_look.xml" "$WORK/defaults.log" \
  || { cat "$WORK/defaults.log" >&2; fail "the installed node's cameras do not render $LOOK"; }
cmp -s "$LOOK/MANIFEST.tsv" .deps/robosuite-look/MANIFEST.tsv || fail "$LOOK is not the build's robosuite look"
log "cameras: robosuite's look from $LOOK"

# --- the instance's settings -------------------------------------------------------------------
# The instance file of this test: its own DDS domain (no other run sees it).
printf '# scripts/test_package.sh\nHAL_EXTRA_ARGS=--domain %s\n' "$DOMAIN" >"$INSTANCE_ENV"
if command -v systemd-analyze >/dev/null; then
  cp "$UNIT_FILE" "$WORK/$UNIT_NAME"
  systemd-analyze verify --man=no "$WORK/$UNIT_NAME" >"$WORK/verify.log" 2>&1 \
    || { cat "$WORK/verify.log" >&2; fail "systemd-analyze verify $UNIT_NAME"; }
  log "systemd-analyze verify $UNIT_NAME: ok${SYSTEMD/no/ (offline)}"
fi
mkdir -p "$WORK/generator"
"$GENERATOR" "$WORK/generator" "$WORK/generator" "$WORK/generator"
# A bad value fails the instance's start (ExecStartPre, exit 2) instead of running without it.
mkdir -p "$WORK/bad-etc"
printf 'HAL_RT_PRIORITY=100\nHAL_CPU_AFFINITY=$(reboot)\n' >"$WORK/bad-etc/hal.env"
OPENRAL_HAL_ETC="$WORK/bad-etc" "$GENERATOR" "$WORK/bad-gen" 2>/dev/null
grep -q '^ExecStartPre=.*HAL_RT_PRIORITY=100.*exit 2' "$WORK/bad-gen/openral-hal@.service.d/50-openral-realtime.conf" \
  && ! grep -qF '$(' "$WORK/bad-gen/openral-hal@.service.d/50-openral-realtime.conf" \
  || fail "the generator let invalid settings through: $(cat "$WORK/bad-gen/openral-hal@.service.d/"*)"
python3 tests/package/unit_exec.py "$UNIT_FILE" "$INSTANCE" "$WORK/generator" /etc/systemd/system >"$WORK/unit.json"
u() { python3 -c "import json, sys; d = json.load(open('$WORK/unit.json')); v = $1; print(v if isinstance(v, str) else json.dumps(v))"; }
setting() { u "d[\"settings\"].get(\"$1\", \"\")"; }
SVC_USER="$(u 'd["user"]')"; SVC_GROUP="$(u 'd["group"]')"
RTPRIO="$(u 'd["limit_rtprio"] or 0')"; MEMLOCK="$(u 'd["limit_memlock"] or ""')"
CPUS="$(u 'd["cpu_affinity"]')"
[[ "$(u 'd["exec_start_pre"]')" == "[]" ]] || fail "the generator refused hal.env: $(u 'd["exec_start_pre"]')"
[[ "$(u 'd["no_new_privileges"]')" == true ]] || fail "the unit lacks NoNewPrivileges=yes"
[[ "$(u 'd["capability_bounding_set"]')" == "[]" ]] || fail "the unit grants capabilities: $(u 'd["capability_bounding_set"]')"
[[ "$(u 'd["restrict_realtime"]')" == no ]] || fail "RestrictRealtime= is on: SCHED_FIFO would be refused"
mapfile -t ARGV < <(python3 -c "import json; print('\n'.join(json.load(open('$WORK/unit.json'))['argv']))")
mapfile -t ENVV < <(python3 -c "
import json; d = json.load(open('$WORK/unit.json'))
for k, v in d['env'].items(): print(f'{k}={v}')")
RT_PRIO_FLAG="$(python3 -c "
import json; a = json.load(open('$WORK/unit.json'))['argv']
print(a[a.index('--rt-priority') + 1] if '--rt-priority' in a else '')")"
TICK_CPU="$(python3 -c "
import json; a = json.load(open('$WORK/unit.json'))['argv']
print(a[a.index('--cpu') + 1] if '--cpu' in a else '')")"
log "unit: User=$SVC_USER LimitRTPRIO=$RTPRIO LimitMEMLOCK=$MEMLOCK CPUAffinity=$CPUS"
log "unit: ExecStart=${ARGV[*]}"
# The file-system sandbox settings, where this machine allows a private mount namespace.
PROTECT=()
PROTECTED=()
if [[ $SYSTEMD == no ]] && unshare --mount --propagation private true 2>/dev/null; then
  [[ "$(setting PrivateTmp)" == yes ]] && PROTECT+=(--tmp) && PROTECTED+=(PrivateTmp)
  [[ "$(setting PrivateDevices)" == yes ]] && PROTECT+=(--devices) && PROTECTED+=(PrivateDevices)
  [[ "$(setting ProtectSystem)" == strict ]] && PROTECT+=(--system-strict) && PROTECTED+=(ProtectSystem)
  [[ "$(setting ProtectHome)" == yes ]] && PROTECT+=(--home) && PROTECTED+=(ProtectHome)
  [[ "$(setting ProtectKernelTunables)" == yes ]] && PROTECT+=(--kernel-tunables) && PROTECTED+=(ProtectKernelTunables)
fi
# The seccomp settings, through libseccomp (tests/package/seccomp_exec.py).
SECCOMP=()
if [[ $SYSTEMD == no ]] && [[ -e /usr/lib/x86_64-linux-gnu/libseccomp.so.2 || -n "$(ldconfig -p | grep libseccomp.so.2)" ]]; then
  SC_FILTER="$(u '" ".join(d["settings"].get("SystemCallFilter", []))')"
  if [[ -n "$SC_FILTER" && "$SC_FILTER" != *"~"* ]]; then
    install -D -m 0644 "$ROOT/tests/package/seccomp_exec.py" "$STAGE/seccomp_exec.py"
    SECCOMP=(python3 "$STAGE/seccomp_exec.py")
    for f in $SC_FILTER; do SECCOMP+=(--filter "$f"); done
    SECCOMP+=(--errno "$(setting SystemCallErrorNumber)")
    PROTECTED+=(SystemCallFilter SystemCallErrorNumber SystemCallArchitectures)
    SC_FAMILIES="$(u '" ".join(d["settings"].get("RestrictAddressFamilies", []))')"
    if [[ -n "$SC_FAMILIES" && "$SC_FAMILIES" != *"~"* ]]; then
      SECCOMP+=(--families "$SC_FAMILIES"); PROTECTED+=(RestrictAddressFamilies)
    fi
    if [[ "$(setting MemoryDenyWriteExecute)" == yes ]]; then
      SECCOMP+=(--mdwe); PROTECTED+=(MemoryDenyWriteExecute)
    fi
    SECCOMP+=(--)
  fi
fi
NOT_APPLIED="$(u '" ".join(k for k in d["not_applied_by_hand"] if k not in "'"${PROTECTED[*]:-}"'".split())')"
log "unit: applied by hand (mount namespace, seccomp): ${PROTECTED[*]:-none}"
log "unit: not applied by hand: $NOT_APPLIED"
[[ " ${ARGV[*]} " == *" --require-rt "* ]] || fail "the unit's command line lacks --require-rt"
[[ " ${ARGV[*]} " == *" --namespace /$INSTANCE "* ]] || fail "the unit does not pass --namespace /$INSTANCE"
[[ -n "$RT_PRIO_FLAG" && "$RT_PRIO_FLAG" -le "$RTPRIO" ]] || fail "--rt-priority '$RT_PRIO_FLAG' above LimitRTPRIO=$RTPRIO"
[[ " ${ARGV[*]} " != *" --lock-memory "* || "$MEMLOCK" == unlimited ]] || fail "--lock-memory without LimitMEMLOCK=infinity"

# --- start the installed node under the unit's settings ------------------------------------------
GRANT=""
if [[ $SYSTEMD == yes ]]; then
  GRANT="systemd ($UNIT_NAME)"
  systemctl daemon-reload
  systemctl start "$UNIT_NAME"
  NODE_PID="$(systemctl show -p MainPID --value "$UNIT_NAME")"
  INVOCATION="$(systemctl show -p InvocationID --value "$UNIT_NAME")"  # this start's journal only
else
  BASE_ENV=(PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/nonexistent
    USER="$SVC_USER" LOGNAME="$SVC_USER" SHELL=/usr/sbin/nologin)
  DROP=(setpriv --reuid="$SVC_USER" --regid="$SVC_GROUP" --init-groups --no-new-privs)
  if prlimit --rtprio="$RTPRIO:$RTPRIO" --memlock="$MEMLOCK:$MEMLOCK" true 2>/dev/null; then
    GRANT="by hand: LimitRTPRIO=$RTPRIO LimitMEMLOCK=$MEMLOCK (prlimit), no capabilities"
    LIMITS=(prlimit --rtprio="$RTPRIO:$RTPRIO" --memlock="$MEMLOCK:$MEMLOCK" --)
    DROP+=(--inh-caps=-all --bounding-set=-all)
  else
    GRANT="by hand, SUBSTITUTE: this machine's root cannot raise the hard rtprio/memlock limits (no CAP_SYS_RESOURCE)"
    GRANT+=" -> CAP_SYS_NICE + CAP_IPC_LOCK (ambient) instead of LimitRTPRIO=$RTPRIO LimitMEMLOCK=$MEMLOCK"
    LIMITS=()
    DROP+=(--inh-caps=-all,+sys_nice,+ipc_lock --ambient-caps=-all,+sys_nice,+ipc_lock
      --bounding-set=-all,+sys_nice,+ipc_lock)
  fi
  AFFINITY=()
  [[ -n "$CPUS" ]] && AFFINITY=(taskset -c "$CPUS")
  SANDBOX=()
  [[ ${#PROTECT[@]} -gt 0 ]] && SANDBOX=(unshare --mount --propagation private -- sh "$ROOT/tests/package/protect.sh" "${PROTECT[@]}" --)
  log "start ($GRANT): ${AFFINITY[*]} ${SANDBOX[*]} ${DROP[*]} ${SECCOMP[*]} ${ARGV[*]}"
  env -i "${BASE_ENV[@]}" "${ENVV[@]}" "${LIMITS[@]}" "${AFFINITY[@]}" "${SANDBOX[@]}" "${DROP[@]}" "${SECCOMP[@]}" "${ARGV[@]}" \
    >"$WORK/node.log" 2>&1 &
  NODE_PID=$!
fi

node_log() {
  if [[ $SYSTEMD == yes ]]; then journalctl -q -o cat "_SYSTEMD_INVOCATION_ID=$INVOCATION" >"$WORK/node.log" 2>/dev/null || true; fi
  cat "$WORK/node.log"
}
for _ in $(seq 200); do
  node_log | grep -q 'panda_mobile_hal: backend' && break
  kill -0 "$NODE_PID" 2>/dev/null || break
  sleep 0.1
done
node_log | grep -q 'panda_mobile_hal: backend' || fail "the node did not come up"
RT_REPORT="$(node_log | grep -E 'real-time|require-rt|PREEMPT_RT' | sed -E 's/^\[[^]]*\] //')"
log "--require-rt under the unit reported:"
sed 's/^/    /' <<<"$RT_REPORT"

# What the kernel says about the running node.
[[ "$(stat -c %U "/proc/$NODE_PID")" == "$SVC_USER" ]] || fail "the node runs as $(stat -c %U "/proc/$NODE_PID")"
grep -q '^NoNewPrivs:[[:space:]]*1' "/proc/$NODE_PID/status" || fail "the node lacks no_new_privs"
if [[ $SYSTEMD == yes || ${#SECCOMP[@]} -gt 0 ]]; then
  grep -q '^Seccomp:[[:space:]]*2' "/proc/$NODE_PID/status" || fail "the node runs without its seccomp filter"
fi
VMLCK_KB="$(awk '/^VmLck:/ { print $2 }' "/proc/$NODE_PID/status")"
[[ "$VMLCK_KB" -gt 0 ]] || fail "no memory locked (VmLck 0)"
FIFO="$(ps -L -o tid=,cls=,rtprio=,psr= -p "$NODE_PID" | awk '$2 == "FF"')"
[[ -n "$FIFO" ]] || fail "no SCHED_FIFO thread in the node"
read -r FIFO_TID _ FIFO_PRIO _ <<<"$FIFO"
[[ "$FIFO_PRIO" == "$RT_PRIO_FLAG" ]] || fail "tick thread at SCHED_FIFO $FIFO_PRIO, expected $RT_PRIO_FLAG"
FIFO_CPUS="$(awk '/^Cpus_allowed_list:/ { print $2 }' "/proc/$NODE_PID/task/$FIFO_TID/status")"
MAIN_CPUS="$(awk '/^Cpus_allowed_list:/ { print $2 }' "/proc/$NODE_PID/status")"
[[ -z "$TICK_CPU" || "$FIFO_CPUS" == "$TICK_CPU" ]] || fail "tick thread on CPUs $FIFO_CPUS, expected $TICK_CPU"
[[ -z "$CPUS" || "$MAIN_CPUS" == "$CPUS" ]] || fail "process on CPUs $MAIN_CPUS, expected CPUAffinity=$CPUS"
grep -q "/usr/lib/$PKG/libddsc.so" "/proc/$NODE_PID/maps" || fail "the node did not load the private libddsc"
[[ "$(grep -c 'libddsc\.so' "/proc/$NODE_PID/maps" | tr -d ' ')" -gt 0 ]] \
  && ! grep 'libddsc\.so' "/proc/$NODE_PID/maps" | grep -vq "/usr/lib/$PKG/" || fail "a second libddsc is mapped"
# Proxies for two settings only systemd applies: no writable+executable mapping
# (MemoryDenyWriteExecute=yes would refuse one) and only the socket families of
# RestrictAddressFamilies= (ss Netid: udp/tcp = inet/inet6, u_* = unix, nl = netlink).
if grep -qE '^[0-9a-f-]+ rwx' "/proc/$NODE_PID/maps"; then
  fail "the node maps memory writable and executable: MemoryDenyWriteExecute=yes would refuse it"
fi
FAMILIES="$(ss -a -A all -p -n 2>/dev/null | awk -v p="pid=$NODE_PID," 'index($0, p) { print $1 }' | sort -u | tr '\n' ' ')"
for f in $FAMILIES; do
  [[ "$f" =~ ^(udp|tcp|u_str|u_dgr|u_seq|nl)$ ]] || fail "the node holds a $f socket, outside RestrictAddressFamilies="
done
log "no W+X mapping (MemoryDenyWriteExecute), sockets: ${FAMILIES:-none} (RestrictAddressFamilies)"
log "running: user $SVC_USER, no_new_privs, seccomp $(awk '/^Seccomp:/ { print $2 }' "/proc/$NODE_PID/status"), VmLck $VMLCK_KB kB, tick thread $FIFO_TID SCHED_FIFO $FIFO_PRIO on CPU $FIFO_CPUS, process on CPUs $MAIN_CPUS, private libddsc"

# A Python client on loopback sees joint_states.
CLIENT="$("$PY" tests/package/check_joint_states.py "$DOMAIN" "/$INSTANCE" 30 2>&1)" \
  || { echo "$CLIENT" >&2; fail "the client saw no joint_states"; }
log "client: $CLIENT"

# systemctl stop = SIGTERM: the clean path, exit 0.
if [[ $SYSTEMD == yes ]]; then
  systemctl stop "$UNIT_NAME"
  STOP_RC="$(systemctl show -p ExecMainStatus --value "$UNIT_NAME")"
else
  kill -TERM "$NODE_PID"
  STOP_RC=0; wait "$NODE_PID" || STOP_RC=$?
fi
NODE_PID=""
[[ "$STOP_RC" == 0 ]] || fail "SIGTERM: the node exited $STOP_RC"
STOPPED="$(node_log | grep -E 'stopped after' | sed -E 's/^\[[^]]*\] //')"
[[ -n "$STOPPED" ]] || fail "no final 'stopped after' line after SIGTERM"
log "SIGTERM: exit 0; $STOPPED"

# Without the unit's grant the same command line must fail: exit 3, not a silent non-RT node.
if [[ $SYSTEMD == no ]]; then
  NEG_RC=0
  env -i "${BASE_ENV[@]}" "${ENVV[@]}" setpriv --reuid="$SVC_USER" --regid="$SVC_GROUP" --init-groups \
    --no-new-privs --inh-caps=-all --bounding-set=-all prlimit --rtprio=0 --memlock=65536 -- \
    "${ARGV[@]}" --duration 1 >"$WORK/neg.log" 2>&1 || NEG_RC=$?
  [[ $NEG_RC -eq 3 ]] || { cat "$WORK/neg.log" >&2; fail "without the grant --require-rt exited $NEG_RC, expected 3"; }
  log "without the grant: exit 3: $(grep -- '--require-rt:' "$WORK/neg.log" | sed -E 's/^\[[^]]*\] //' | head -n 1)"
fi

INSTALL_S="$(elapsed "$T_INSTALL")"

# --- the openral_client wheel against the installed node -------------------------------------
# The package's CMake flags, so that ccache hands the wheel's tree the objects of build/.
T_WHEEL=$(date +%s.%N)
log "the openral_client wheel (scripts/test_wheel.sh)"
CMAKE_ARGS="${OPENRAL_PACKAGE_CMAKE_ARGS:-}" OPENRAL_TEST_DOMAIN="$DOMAIN" PATH="/usr/bin:$PATH" \
  bash scripts/test_wheel.sh || fail "scripts/test_wheel.sh"

log "package $SIZE bytes; build $BUILD_S s; install test (dpkg -i .. checks, before dpkg -r) $INSTALL_S s;" \
  "wheel test $(elapsed "$T_WHEEL") s"
