#!/usr/bin/env python3
"""idl/row_fields.json, the components of each chunk row an action layout may read, as a C++
header and a Python module.

  row_fields.py --json idl/row_fields.json --cpp out.hpp --py out.py
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from generated_file import generate

SOURCES = ("body_twist", "cartesian_delta", "gripper", "constant")  # the parser's SliceSource order
_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


def checked(sources: dict) -> dict[str, list[str]]:
    """The table, refused unless it names exactly SOURCES, each with at most 6 unique lower-case
    fields (the header's fixed array)."""
    if tuple(sources) != SOURCES:
        raise SystemExit(f"row_fields: sources must be {SOURCES} in that order, got {tuple(sources)}")
    for name, fields in sources.items():
        if len(fields) > 6 or len(set(fields)) != len(fields) or not all(_NAME.match(f) for f in fields):
            raise SystemExit(f"row_fields: {name}'s fields must be at most 6 unique [a-z][a-z0-9_]*, got {fields}")
    return sources


def cpp(sources: dict) -> str:
    lines = ["// Generated from idl/row_fields.json by idl/cmake/row_fields.py: edit the table, not this file.",
             "#pragma once", "", "#include <array>", "#include <cstddef>", "#include <string_view>", "",
             "namespace openral::row_fields", "{", "",
             "/// One layout source: its name in robot.yaml and its row's components, in wire order.",
             "struct Source", "{", "  std::string_view name;", "  std::size_t count;",
             "  std::array<std::string_view, 6> fields;", "};", "",
             f"inline constexpr std::array<Source, {len(sources)}> kSources{{{{"]
    for name, fields in sources.items():
        quoted = ", ".join(f'"{f}"' for f in fields)
        lines.append(f'    {{"{name}", {len(fields)}, {{{{{quoted}}}}}}},')
    lines += ["}};", "", "}  // namespace openral::row_fields", ""]
    return "\n".join(lines)


def py(sources: dict) -> str:
    lines = ['"""Generated from idl/row_fields.json by idl/cmake/row_fields.py: edit the table, not this file.',
             "", 'Each layout source\'s row components, in wire order."""', "", "FIELDS = {"]
    lines += [f'    "{name}": ({"".join(repr(f) + ", " for f in fields).rstrip()}),' for name, fields in sources.items()]
    return "\n".join([*lines, "}", ""])


def texts(table: Path) -> tuple[str, str]:
    sources = checked(json.loads(table.read_text(encoding="utf-8"))["sources"])
    return cpp(sources), py(sources)


if __name__ == "__main__":
    raise SystemExit(generate("json", texts))
