#!/usr/bin/env python3
"""The constants of one ROS 2 .msg file (`TYPE NAME=VALUE  # doc` lines), as a C++ header and a
Python module, as rosidl gives a message's constants to C++ and Python. The .msg is the one
place they are written.

  msg_constants.py --msg idl/openral_msgs/msg/DropEvent.msg --cpp out.hpp --py out.py
"""

from __future__ import annotations

import re
from pathlib import Path

from generated_file import generate

_CONST = re.compile(r"^(?P<type>u?int(8|16|32|64))\s+(?P<name>[A-Z][A-Z0-9_]*)=(?P<value>-?\d+)\s*(#\s*(?P<doc>.*))?$")
_CPP_TYPE = {f"{u}int{n}": f"std::{u}int{n}_t" for u in ("", "u") for n in (8, 16, 32, 64)}


def constants(text: str) -> list[tuple[str, str, int, str]]:
    """(type, name, value, doc) of every integer constant, in file order."""
    out = []
    for line in text.splitlines():
        m = _CONST.match(line.strip())
        if m:
            out.append((m["type"], m["name"], int(m["value"]), (m["doc"] or "").strip()))
    return out


def texts(msg: Path) -> tuple[str, str]:
    """The C++ header and the Python module of `msg`'s constants."""
    pkg, name = msg.resolve().parts[-3], msg.stem
    consts = constants(msg.read_text(encoding="utf-8"))
    if not consts:
        raise SystemExit(f"{msg}: no constants")
    if len({c[1] for c in consts}) != len(consts) or len({c[2] for c in consts}) != len(consts):
        raise SystemExit(f"{msg}: a constant name or value appears twice")
    source = f"{pkg}/msg/{msg.name}"
    ns = f"{pkg}::msg::{name}_Constants"
    cpp = [f"// Generated from {source} by idl/cmake/msg_constants.py: edit the .msg, not this file.",
           "#pragma once", "", "#include <cstdint>", "", f"namespace {ns}", "{", ""]
    for t, n, v, doc in consts:
        cpp.append(f"inline constexpr {_CPP_TYPE[t]} {n} = {v};" + (f"  ///< {doc}" if doc else ""))
    ctype = _CPP_TYPE[consts[0][0]]
    cpp += ["", "struct Named", "{", f"  {ctype} value;", "  const char * name;", "};", "",
            "/// Every constant with its name, in the .msg's order.",
            "inline constexpr Named kAll[] = {"]
    cpp += [f"  {{{n}, \"{n}\"}}," for _, n, _, _ in consts]
    cpp += ["};", "", "/// The name of the constant of `value`, \"UNKNOWN\" if none has it. Tick-safe.",
            f"constexpr const char * name_of({ctype} value) noexcept", "{",
            "  for (const Named & c : kAll) {", "    if (c.value == value) return c.name;", "  }",
            '  return "UNKNOWN";', "}", "", f"}}  // namespace {ns}", ""]
    py = [f'"""Generated from {source} by idl/cmake/msg_constants.py: edit the .msg, not this file."""', ""]
    py += [f"{n} = {v}" for _, n, v, _ in consts]
    py += ["", "# value -> name", "NAMES = {", *[f"    {v}: \"{n}\"," for _, n, v, _ in consts], "}", ""]
    return "\n".join(cpp), "\n".join(py)


if __name__ == "__main__":
    raise SystemExit(generate("msg", texts))
