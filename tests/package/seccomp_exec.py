#!/usr/bin/env python3
"""Exec a command under the seccomp part of a unit's sandbox, for a machine without systemd.

  seccomp_exec.py [--filter @set ...] [--errno EPERM] [--families AF_UNIX,AF_INET,...] [--mdwe] -- CMD...

--filter: SystemCallFilter= (allow-list; groups expanded with `systemd-analyze syscall-filter`,
which works offline); everything else fails with --errno (SystemCallErrorNumber=).
--families: RestrictAddressFamilies= (socket() with any other family fails).
--mdwe: MemoryDenyWriteExecute=yes (mmap writable+executable, mprotect/pkey_mprotect to
executable fail), as systemd's seccomp rules do.
The filter is libseccomp's, through ctypes, loaded into this process, then kept across execve;
native architecture only (SystemCallArchitectures=native). Needs no_new_privs set already
(setpriv --no-new-privs) or CAP_SYS_ADMIN. Used by scripts/test_package.sh.
"""

from __future__ import annotations

import ctypes
import errno
import os
import socket
import subprocess
import sys

SCMP_ACT_ALLOW = 0x7FFF0000
SCMP_CMP_EQ = 4
SCMP_CMP_MASKED_EQ = 7
PROT_WRITE, PROT_EXEC = 0x2, 0x4


class ArgCmp(ctypes.Structure):
    _fields_ = [("arg", ctypes.c_uint), ("op", ctypes.c_int),
                ("datum_a", ctypes.c_uint64), ("datum_b", ctypes.c_uint64)]


def groups() -> dict[str, list[str]]:
    out = subprocess.run(["systemd-analyze", "syscall-filter", "--no-pager"], check=True,
                         capture_output=True, text=True).stdout
    table: dict[str, list[str]] = {}
    current = None
    for line in out.splitlines():
        if line.startswith("@"):
            current = line.strip()
            table[current] = []
        elif current and line.strip() and not line.strip().startswith("#"):
            table[current].append(line.strip())
    return table


def expand(names: list[str], table: dict[str, list[str]]) -> set[str]:
    calls: set[str] = set()
    todo = list(names)
    seen: set[str] = set()
    while todo:
        n = todo.pop()
        if n in seen:
            continue
        seen.add(n)
        if n.startswith("@"):
            todo.extend(table[n])
        else:
            calls.add(n)
    return calls


def main() -> int:
    args = sys.argv[1:]
    sets: list[str] = []
    err = "EPERM"
    families: list[str] = []
    mdwe = False
    while args and args[0] != "--":
        opt = args.pop(0)
        if opt == "--filter":
            sets.append(args.pop(0))
        elif opt == "--errno":
            err = args.pop(0)
        elif opt == "--families":
            families = [f for f in args.pop(0).replace(",", " ").split() if f]
        elif opt == "--mdwe":
            mdwe = True
        else:
            raise SystemExit(f"seccomp_exec.py: unknown option {opt}")
    cmd = args[1:]
    if not cmd:
        raise SystemExit("seccomp_exec.py: no command")

    lib = ctypes.CDLL("libseccomp.so.2", use_errno=True)
    lib.seccomp_init.restype = ctypes.c_void_p
    lib.seccomp_init.argtypes = [ctypes.c_uint32]
    lib.seccomp_syscall_resolve_name.argtypes = [ctypes.c_char_p]
    lib.seccomp_rule_add_array.argtypes = [ctypes.c_void_p, ctypes.c_uint32, ctypes.c_int, ctypes.c_uint,
                                           ctypes.POINTER(ArgCmp)]
    lib.seccomp_load.argtypes = [ctypes.c_void_p]
    deny = 0x00050000 | getattr(errno, err)   # SCMP_ACT_ERRNO(err)
    ctx = lib.seccomp_init(deny if sets else SCMP_ACT_ALLOW)

    def rule(action: int, name: str, *cmps: tuple[int, int, int, int]) -> None:
        nr = lib.seccomp_syscall_resolve_name(name.encode())
        if nr < 0:
            return  # not a syscall of this architecture
        arr = (ArgCmp * max(1, len(cmps)))(*[ArgCmp(*c) for c in cmps])
        rc = lib.seccomp_rule_add_array(ctx, action, nr, len(cmps), arr)
        if rc < 0:
            raise OSError(-rc, f"seccomp_rule_add {name}")

    special = {"socket", "mmap", "mprotect", "pkey_mprotect"}
    allowed = expand(sets, groups()) if sets else set()
    if sets:
        for name in sorted(allowed - special):
            rule(SCMP_ACT_ALLOW, name)

    # socket(): only these families. mmap: not writable and executable at once; mprotect and
    # pkey_mprotect (prot is argument 2 of each): never to executable.
    wx = PROT_WRITE | PROT_EXEC
    if sets:  # allow-list: allow the permitted argument values
        if "socket" in allowed:
            if families:
                for f in families:
                    rule(SCMP_ACT_ALLOW, "socket", (0, SCMP_CMP_EQ, int(getattr(socket, f)), 0))
            else:
                rule(SCMP_ACT_ALLOW, "socket")
        for name in ("mmap", "mprotect", "pkey_mprotect"):
            if name not in allowed:
                continue
            if not mdwe:
                rule(SCMP_ACT_ALLOW, name)
            elif name == "mmap":
                for ok in (0, PROT_WRITE, PROT_EXEC):
                    rule(SCMP_ACT_ALLOW, name, (2, SCMP_CMP_MASKED_EQ, wx, ok))
            else:
                rule(SCMP_ACT_ALLOW, name, (2, SCMP_CMP_MASKED_EQ, PROT_EXEC, 0))
    else:  # allow by default: deny the refused argument values
        if families:
            raise SystemExit("seccomp_exec.py: --families needs --filter")
        if mdwe:
            rule(deny, "mmap", (2, SCMP_CMP_MASKED_EQ, wx, wx))
            rule(deny, "mprotect", (2, SCMP_CMP_MASKED_EQ, PROT_EXEC, PROT_EXEC))
            rule(deny, "pkey_mprotect", (2, SCMP_CMP_MASKED_EQ, PROT_EXEC, PROT_EXEC))

    rc = lib.seccomp_load(ctx)
    if rc < 0:
        raise OSError(-rc, "seccomp_load (no_new_privs unset?)")
    os.execvp(cmd[0], cmd)
    return 127


if __name__ == "__main__":
    sys.exit(main())
