#!/usr/bin/env python3
"""idl/joints.json, the wire's joint names in wire order, as a C++ header and a Python module.

  joints.py --json idl/joints.json --cpp out.hpp --py out.py
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from generated_file import generate

GROUPS = ("base", "arm", "gripper")  # the order the groups stand in on the wire
_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


def groups(joints: list[dict]) -> dict[str, tuple[int, int]]:
    """group -> (first index, count); refuses a table whose groups are not contiguous, in GROUPS'
    order, or whose names are not unique ROS names."""
    names = [j["name"] for j in joints]
    if len(set(names)) != len(names) or not all(_NAME.match(n) for n in names):
        raise SystemExit(f"joints: names must be unique [a-z][a-z0-9_]*, got {names}")
    seen = [j["group"] for j in joints]
    order = sorted(seen, key=lambda g: GROUPS.index(g) if g in GROUPS else len(GROUPS))
    if seen != order or set(seen) != set(GROUPS):
        raise SystemExit(f"joints: groups must be {GROUPS}, each contiguous, in that order; got {seen}")
    return {g: (seen.index(g), seen.count(g)) for g in GROUPS}


def cpp(joints: list[dict]) -> str:
    spans = groups(joints)
    lines = ["// Generated from idl/joints.json by idl/cmake/joints.py: edit the table, not this file.",
             "#pragma once", "", "#include <cstddef>", "", "namespace openral::joints", "{", "",
             "/// The wire's joints, in wire order (JointState, the JOINT_POSITION row).",
             f"inline constexpr std::size_t kCount = {len(joints)};",
             "inline constexpr const char * kNames[kCount] = {",
             *[f'    "{j["name"]}",' for j in joints], "};", "",
             "/// Each group's joints stand together: [k<Group>First, k<Group>First + k<Group>Count)."]
    for g in GROUPS:
        first, count = spans[g]
        cap = g.capitalize()
        lines += [f"inline constexpr std::size_t k{cap}First = {first};",
                  f"inline constexpr std::size_t k{cap}Count = {count};"]
    lines += ["", "}  // namespace openral::joints", ""]
    return "\n".join(lines)


def py(joints: list[dict]) -> str:
    spans = groups(joints)
    lines = ['"""Generated from idl/joints.json by idl/cmake/joints.py: edit the table, not this file.',
             "", 'The wire\'s joints, in wire order (JointState, the JOINT_POSITION row)."""', "",
             "NAMES = (", *[f'    "{j["name"]}",' for j in joints], ")", ""]
    for g in GROUPS:
        first, count = spans[g]
        lines += [f"{g.upper()}_SLICE = slice({first}, {first + count})  # {g}'s indices on the wire",
                  f"{g.upper()} = NAMES[{g.upper()}_SLICE]"]
    return "\n".join(lines + [""])


def texts(table: Path) -> tuple[str, str]:
    joints = json.loads(table.read_text(encoding="utf-8"))["joints"]
    return cpp(joints), py(joints)


if __name__ == "__main__":
    raise SystemExit(generate("json", texts))
