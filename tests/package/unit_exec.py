#!/usr/bin/env python3
"""What systemd would run for one instance of a template unit, for a machine without systemd.

Reads the unit file and its drop-ins the way systemd merges them (drop-ins sorted by file name;
a drop-in of the instance replaces the template's of the same name; an empty assignment resets a
list setting), expands %i/%I, loads Environment= then EnvironmentFile= (which wins), and expands
ExecStart= (${VAR} inside a word, $VAR alone splits into words). Prints JSON: user, group, argv,
env, limits, cpu_affinity, and the settings it does not apply (for the report).

Usage: unit_exec.py UNIT_FILE INSTANCE [DROPIN_ROOT...]
  DROPIN_ROOT: a directory holding <unit>.d/ directories (e.g. a generator's output dir,
  /etc/systemd/system), lowest priority first.
Standard library only (runs with the system's python3).
"""

from __future__ import annotations

import json
import re
import shlex
import sys
from pathlib import Path

LIST_KEYS = {"Environment", "EnvironmentFile", "ExecStart", "ExecStartPre", "ExecStartPost",
             "ExecStop", "ExecStopPost", "CPUAffinity", "SystemCallFilter", "RestrictAddressFamilies",
             "CapabilityBoundingSet", "AmbientCapabilities"}


def unescape_instance(i: str) -> str:
    """systemd-escape --unescape for a path-like instance: '-' -> '/', \\xNN -> char."""
    s = i.replace("-", "/")
    return re.sub(r"\\x([0-9a-fA-F]{2})", lambda m: chr(int(m.group(1), 16)), s)


def specifiers(text: str, instance: str, prefix: str) -> str:
    table = {"i": instance, "I": unescape_instance(instance), "p": prefix, "P": prefix, "%": "%"}
    return re.sub(r"%(.)", lambda m: table.get(m.group(1), m.group(0)), text)


def parse(path: Path) -> list[tuple[str, str, str]]:
    """(section, key, value) in file order; continuation lines joined."""
    out, section, pending = [], "", ""
    for raw in path.read_text().splitlines():
        line = pending + raw.strip() if pending else raw.strip()
        pending = ""
        if line.endswith("\\"):
            pending = line[:-1] + " "
            continue
        if not line or line[0] in "#;":
            continue
        if line.startswith("[") and line.endswith("]"):
            section = line[1:-1]
            continue
        key, _, value = line.partition("=")
        out.append((section, key.strip(), value.strip()))
    return out


def merged(unit: Path, instance: str, roots: list[Path]) -> tuple[dict, list[Path]]:
    template = unit.name                       # openral-hal@.service
    inst_name = template.replace("@.", f"@{instance}.")
    dropins: dict[str, Path] = {}
    for root in roots:                         # lowest priority first; the instance beats the template
        for name in (template, inst_name):
            d = root / f"{name}.d"
            if d.is_dir():
                for f in d.glob("*.conf"):
                    dropins[f.name] = f
    files = [unit] + [dropins[n] for n in sorted(dropins)]
    prefix = template.split("@")[0]
    settings: dict[str, list[str] | str] = {}
    for f in files:
        for section, key, value in parse(f):
            if section != "Service":
                continue
            value = specifiers(value, instance, prefix)
            if key in LIST_KEYS:
                if value == "":
                    settings[key] = []
                else:
                    settings.setdefault(key, []).append(value)  # type: ignore[union-attr]
            else:
                settings[key] = value
    return settings, files


def env_file(path: Path) -> dict[str, str]:
    env = {}
    for raw in path.read_text().splitlines():
        line = raw.strip()
        if not line or line[0] in "#;" or "=" not in line:
            continue
        k, _, v = line.partition("=")
        v = v.strip()
        if len(v) >= 2 and v[0] == v[-1] and v[0] in "\"'":
            v = v[1:-1]
        env[k.strip()] = v
    return env


def expand_exec(line: str, env: dict[str, str]) -> list[str]:
    line = line.lstrip("@-:+!")
    argv = []
    for word in shlex.split(line):
        m = re.fullmatch(r"\$([A-Za-z_][A-Za-z0-9_]*)", word)
        if m:
            argv.extend(env.get(m.group(1), "").split())
        else:
            argv.append(re.sub(r"\$\{([A-Za-z_][A-Za-z0-9_]*)\}", lambda n: env.get(n.group(1), ""), word))
    return argv


def limit(value: str | None) -> str | None:
    if value is None:
        return None
    if value == "infinity":
        return "unlimited"
    m = re.fullmatch(r"(\d+)([KMG]?)", value)
    if not m:
        raise ValueError(f"limit {value!r}")
    return str(int(m.group(1)) * {"": 1, "K": 1 << 10, "M": 1 << 20, "G": 1 << 30}[m.group(2)])


def cpu_list(entries: list[str]) -> str:
    cpus: set[int] = set()
    for e in entries:
        for part in re.split(r"[ ,]+", e.strip()):
            if not part:
                continue
            lo, _, hi = part.partition("-")
            cpus.update(range(int(lo), int(hi or lo) + 1))
    return ",".join(str(c) for c in sorted(cpus))


def main() -> int:
    unit, instance, roots = Path(sys.argv[1]), sys.argv[2], [Path(r) for r in sys.argv[3:]]
    s, files = merged(unit, instance, roots)
    env: dict[str, str] = {}
    for e in s.get("Environment", []):
        for assignment in shlex.split(e):
            k, _, v = assignment.partition("=")
            env[k] = v
    for e in s.get("EnvironmentFile", []):
        optional = e.startswith("-")
        p = Path(e.lstrip("-"))
        if p.exists():
            env.update(env_file(p))
        elif not optional:
            raise FileNotFoundError(f"EnvironmentFile {p} (not optional)")
    exec_start = s.get("ExecStart", [])
    if len(exec_start) != 1:
        raise ValueError(f"expected one ExecStart, got {exec_start}")
    # What scripts/test_package.sh applies by hand: setpriv, prlimit, taskset, kill -TERM.
    # tests/package/protect.sh adds the file-system settings where a mount namespace is allowed.
    applied = {"User", "Group", "Environment", "EnvironmentFile", "ExecStart", "LimitRTPRIO",
               "LimitMEMLOCK", "CPUAffinity", "NoNewPrivileges", "CapabilityBoundingSet",
               "AmbientCapabilities", "KillSignal"}
    print(json.dumps({
        "files": [str(f) for f in files],
        "user": s.get("User", "root"),
        "group": s.get("Group", s.get("User", "root")),
        "argv": expand_exec(exec_start[0], env),
        "exec_start_pre": [expand_exec(x, env) for x in s.get("ExecStartPre", [])],
        "env": env,
        "limit_rtprio": limit(s.get("LimitRTPRIO")),           # type: ignore[arg-type]
        "limit_memlock": limit(s.get("LimitMEMLOCK")),         # type: ignore[arg-type]
        "cpu_affinity": cpu_list(s.get("CPUAffinity", [])),    # type: ignore[arg-type]
        "no_new_privileges": s.get("NoNewPrivileges") == "yes",
        "capability_bounding_set": s.get("CapabilityBoundingSet", None),
        "ambient_capabilities": s.get("AmbientCapabilities", []),
        "kill_signal": s.get("KillSignal", "SIGTERM"),
        "restrict_realtime": s.get("RestrictRealtime", "no"),
        "not_applied_by_hand": sorted(k for k in s if k not in applied),
        "settings": s,
    }, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
