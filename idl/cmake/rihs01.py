"""ROS 2 type hashes (REP-2011, version RIHS01) from .msg definitions.

The one place of the hash rules: parse a .msg into ROS 2's type description, serialize it the
way rosidl_generator_type_description does (fields only, default values left out, referenced
types sorted by name, json.dumps with ', ' and ': '), and sha256 it.

Run by idl/CMakeLists.txt at build time to write the node's C++ header and the Python client's
module of hashes:

    python rihs01.py --root idl/ --cpp out.hpp --py out.py <pkg>/msg/<Name>.msg ...

Standard library only: it runs on the build's Python.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import re
import sys
from pathlib import Path

# type_description_interfaces/msg/FieldType. .msg `char` is uint8 and `byte` is octet (BYTE).
_PRIMITIVE_IDS = {
    "int8": 2, "uint8": 3, "char": 3, "int16": 4, "uint16": 5, "int32": 6, "uint32": 7,
    "int64": 8, "uint64": 9, "float32": 10, "float64": 11, "bool": 15, "byte": 16,
    "string": 17, "wstring": 18,
}
_NESTED = 1
_BOUNDED_STRING = {"string": 21, "wstring": 22}
_ARRAY, _BOUNDED_SEQUENCE, _UNBOUNDED_SEQUENCE = 48, 96, 144

_TYPE = re.compile(
    r"^(?P<base>[A-Za-z][\w/]*)(?:<=(?P<strcap>\d+))?"
    r"(?:\[(?P<bounded><=)?(?P<size>\d*)\])?$")


def parse_msg(text: str, package: str) -> list[dict]:
    """Fields of one .msg as type-description field dicts (constants and comments skipped)."""
    fields = []
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split(None, 1)
        if len(parts) != 2:
            raise ValueError(f"line {number}: expected '<type> <name>', got {raw!r}")
        type_string, rest = parts
        if "=" in rest.split(None, 1)[0]:
            continue  # a constant: not part of the type description
        name = rest.split(None, 1)[0]
        fields.append({"name": name, "type": field_type(type_string, package, number)})
    return fields


def field_type(type_string: str, package: str, number: int = 0) -> dict:
    m = _TYPE.match(type_string)
    if not m:
        raise ValueError(f"line {number}: cannot parse type {type_string!r}")
    base, strcap = m["base"], m["strcap"]
    nested = ""
    if base in _PRIMITIVE_IDS:
        type_id = _PRIMITIVE_IDS[base]
        if strcap is not None:
            if base not in _BOUNDED_STRING:
                raise ValueError(f"line {number}: only strings take a bound, got {type_string!r}")
            type_id = _BOUNDED_STRING[base]
    else:
        if strcap is not None:
            raise ValueError(f"line {number}: a message type takes no '<=' bound: {type_string!r}")
        pkg, _, name = base.rpartition("/")
        nested = f"{pkg or package}/msg/{name}"
        type_id = _NESTED
    capacity = 0
    if m.group(0).endswith("]"):
        if m["bounded"]:
            type_id, capacity = type_id + _BOUNDED_SEQUENCE, int(m["size"])
        elif m["size"]:
            type_id, capacity = type_id + _ARRAY, int(m["size"])
        else:
            type_id += _UNBOUNDED_SEQUENCE
    return {"type_id": type_id, "capacity": capacity,
            "string_capacity": int(strcap or 0), "nested_type_name": nested}


class Registry:
    """Type descriptions of a set of .msg files, by ROS type name (`pkg/msg/Name`)."""

    def __init__(self) -> None:
        self.fields: dict[str, list[dict]] = {}

    def add(self, type_name: str, text: str) -> None:
        self.fields[type_name] = parse_msg(text, type_name.split("/", 1)[0])

    def add_file(self, root: Path, path: Path) -> str:
        rel = path.resolve().relative_to(root.resolve())
        if len(rel.parts) != 3 or rel.parts[1] != "msg" or rel.suffix != ".msg":
            raise ValueError(f"{path}: expected <root>/<pkg>/msg/<Name>.msg")
        type_name = f"{rel.parts[0]}/msg/{rel.stem}"
        self.add(type_name, path.read_text(encoding="utf-8"))
        return type_name

    def _references(self, type_name: str, seen: set[str]) -> None:
        if type_name not in self.fields:
            raise KeyError(f"{type_name} is referenced but no .msg defines it")
        for f in self.fields[type_name]:
            nested = f["type"]["nested_type_name"]
            if nested and nested not in seen:
                seen.add(nested)
                self._references(nested, seen)

    def hashable(self, type_name: str) -> dict:
        """The dict that is serialized and hashed (REP-2011's TypeDescription, no defaults)."""
        refs: set[str] = set()
        self._references(type_name, refs)
        refs.discard(type_name)

        def description(name: str) -> dict:
            return {"type_name": name, "fields": self.fields[name]}

        return {"type_description": description(type_name),
                "referenced_type_descriptions": [description(r) for r in sorted(refs)]}

    def type_hash(self, type_name: str) -> str:
        text = json.dumps(self.hashable(type_name), ensure_ascii=True, allow_nan=False,
                          separators=(", ", ": "), sort_keys=False)
        return "RIHS01_" + hashlib.sha256(text.encode("utf-8")).hexdigest()


def dds_type_name(type_name: str) -> str:
    """`sensor_msgs/msg/JointState` -> `sensor_msgs::msg::dds_::JointState_` (rmw_cyclonedds)."""
    pkg, sub, name = type_name.split("/")
    return f"{pkg}::{sub}::dds_::{name}_"


def write_cpp(hashes: dict[str, str], out: Path) -> None:
    rows = "\n".join(f'  {{"{t}", "{dds_type_name(t)}", "{h}"}},' for t, h in hashes.items())
    text = f"""// Generated by idl/cmake/rihs01.py from the .msg files under idl/. Do not edit.
#pragma once

namespace openral::msgs
{{

/// One wire type: its ROS 2 name, its DDS name (rmw_cyclonedds), its REP-2011 hash.
struct TypeHash
{{
  const char * ros_type;
  const char * dds_type;
  const char * rihs01;
}};

inline constexpr TypeHash kTypeHashes[] = {{
{rows}
}};

}}  // namespace openral::msgs
"""
    _write_if_changed(out, text)


def write_py(hashes: dict[str, str], out: Path) -> None:
    rows = "\n".join(f'    "{dds_type_name(t)}": "{h}",' for t, h in hashes.items())
    text = f'''"""Generated by idl/cmake/rihs01.py from the .msg files under idl/. Do not edit."""

# DDS type name (rmw_cyclonedds) -> REP-2011 type hash.
TYPE_HASHES = {{
{rows}
}}


def user_data(dds_type: str) -> bytes:
    """USER_DATA that announces a type's hash the way ROS 2 (Iron and later) does. Takes the
    DDS name in either spelling (`pkg::msg::dds_::Name_`, or idlc's Python `pkg.msg.dds_.Name_`)."""
    return f"typehash={{TYPE_HASHES[dds_type.replace('.', '::')]}};".encode()
'''
    _write_if_changed(out, text)


def _write_if_changed(out: Path, text: str) -> None:
    if not out.exists() or out.read_text(encoding="utf-8") != text:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", type=Path, required=True, help="folder holding <pkg>/msg/*.msg")
    ap.add_argument("--cpp", type=Path, help="C++ header to write")
    ap.add_argument("--py", type=Path, help="Python module to write")
    ap.add_argument("msgs", nargs="+", type=Path)
    args = ap.parse_args(argv)
    reg = Registry()
    names = sorted(reg.add_file(args.root, m) for m in args.msgs)
    hashes = {n: reg.type_hash(n) for n in names}
    if args.cpp:
        write_cpp(hashes, args.cpp)
    if args.py:
        write_py(hashes, args.py)
    if not (args.cpp or args.py):
        for n, h in hashes.items():
            print(n, h)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
