#!/bin/sh
# The file-system part of a unit's sandbox, for a machine without systemd (scripts/test_package.sh).
# Run inside a private mount namespace, as root, before dropping to the service user:
#   unshare --mount --propagation private -- sh tests/package/protect.sh [OPTION...] -- CMD...
# Options, each what systemd.exec(5) does for the setting, in the same spirit if not every detail:
#   --tmp               PrivateTmp=yes: fresh /tmp and /var/tmp
#   --devices           PrivateDevices=yes: a /dev of null zero full random urandom tty, shm, pts
#   --system-strict     ProtectSystem=strict: every mount read-only but /dev, /proc, /sys, the
#                       private /tmp and /var/tmp
#   --home              ProtectHome=yes: /home, /root, /run/user empty and inaccessible
#   --kernel-tunables   ProtectKernelTunables=yes: /proc/sys and /sys read-only
# The namespace is private: nothing here changes the host's mounts.
set -eu

tmp=no devices=no strict=no home=no tunables=no
while [ $# -gt 0 ]; do
  case "$1" in
    --tmp) tmp=yes ;;
    --devices) devices=yes ;;
    --system-strict) strict=yes ;;
    --home) home=yes ;;
    --kernel-tunables) tunables=yes ;;
    --) shift; break ;;
    *) echo "protect.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[ $# -gt 0 ] || { echo "protect.sh: no command" >&2; exit 2; }

if [ $tmp = yes ]; then
  mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs /tmp
  [ -d /var/tmp ] && mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs /var/tmp
fi
if [ $devices = yes ]; then
  old="$(mktemp -d /tmp/.protect-dev.XXXXXX)"
  mount --rbind /dev "$old"
  mount -t tmpfs -o mode=755,nosuid,noexec tmpfs /dev
  for n in null zero full random urandom tty; do
    touch "/dev/$n"
    mount --bind "$old/$n" "/dev/$n"
  done
  mkdir /dev/shm /dev/pts
  mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs /dev/shm
  mount --bind "$old/pts" /dev/pts 2>/dev/null || true
  ln -s pts/ptmx /dev/ptmx
  ln -s /proc/self/fd /dev/fd
  umount -l "$old"
  rmdir "$old"
fi
if [ $strict = yes ]; then
  awk '{ print $5 }' /proc/self/mountinfo | sort -u | while read -r m; do
    case "$m" in
      /proc | /proc/* | /sys | /sys/* | /dev | /dev/* | /tmp | /tmp/* | /var/tmp | /var/tmp/*) continue ;;
    esac
    mount -o remount,bind,ro "$m" 2>/dev/null || echo "protect.sh: cannot make $m read-only" >&2
  done
fi
if [ $home = yes ]; then
  for d in /home /root /run/user; do
    [ -d "$d" ] && mount -t tmpfs -o ro,mode=000 tmpfs "$d"
  done
fi
if [ $tunables = yes ]; then
  mount --bind /proc/sys /proc/sys && mount -o remount,bind,ro /proc/sys
  mount -o remount,bind,ro /sys 2>/dev/null || true
fi
exec "$@"
