#!/usr/bin/env python3
"""idl/topics.json, the node's topic table, as a C++ header and a Python module.

  topics.py --json idl/topics.json --cpp out.hpp --py out.py
  topics.py --json idl/topics.json --names commands|requests|outputs   (one ROS name per line, for shell)
  topics.py --json idl/topics.json --names camera_outputs [--camera NAME] (the patterns with {camera}
                                                                       = NAME, default *)
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path

from generated_file import write


def c_type(ros_type: str) -> str:
    """sensor_msgs/msg/JointState -> sensor_msgs_msg_dds__JointState_ (idlc's C name)."""
    pkg, sub, name = ros_type.split("/")
    return f"{pkg}_{sub}_dds__{name}_"


def header(path: str) -> str:
    """sensor_msgs/msg/JointState -> sensor_msgs/msg/JointState.h (idlc's C header)."""
    return f"{path}.h"


CAMERA = "{camera}"  # the camera_outputs entries' placeholder for a camera name
MODE_FROM_SAMPLE = 0  # CommandTopicSpec::mode of a topic whose samples carry their own mode


def mode(entry: dict) -> str:
    """A command topic's mode as C++: ActionChunk.msg's constant it names, or MODE_FROM_SAMPLE."""
    name = entry["mode"]
    if name is None:
        return str(MODE_FROM_SAMPLE)
    if not re.fullmatch(r"[A-Z][A-Z0-9_]*", name):
        raise SystemExit(f"topics: {entry['id']}: mode must name an ActionChunk.msg constant, got {name!r}")
    return f"openral_msgs::msg::ActionChunk_Constants::{name}"


def cpp(table: dict) -> str:
    cmds, reqs, outs, cams = table["commands"], table["requests"], table["outputs"], table["camera_outputs"]
    lines = ["// Generated from idl/topics.json by idl/cmake/topics.py: edit the table, not this file.",
             "#pragma once", "", "#include <dds/dds.h>", "", "#include <cstdint>", "#include <string>", ""]
    lines += [f'#include "{header(t)}"' for t in sorted({e["type"] for e in cmds + reqs + outs + cams})]
    lines += ['#include "openral_msgs/action_chunk_constants.hpp"']
    lines += ["", "namespace openral::topics", "{", "",
              "/// ROS names, relative to the node's namespace.",
              *[f'inline constexpr const char * k{e["id"]} = "{e["name"]}";  ///< {e["type"]}'
                for e in cmds + reqs + outs],
              "", f"/// Per camera: ROS names with {CAMERA} for the camera's name (camera_topic()).",
              *[f'inline constexpr const char * k{e["id"]} = "{e["name"]}";  ///< {e["type"]}' for e in cams],
              "", f"/// `pattern` (a per-camera name above) for camera `camera`: {CAMERA} replaced. Not tick-safe.",
              "inline std::string camera_topic(const char * pattern, const std::string & camera)", "{",
              "  std::string name(pattern);", f'  const std::size_t at = name.find("{CAMERA}");',
              f"  return at == std::string::npos ? name : name.replace(at, {len(CAMERA)}, camera);", "}",
              "", "/// The node's command readers, in kCommandTopics' order.",
              "enum class CommandTopic : int", "{", *[f'  k{e["id"]},' for e in cmds], "  kCount,", "};", "",
              "struct CommandTopicSpec", "{", "  CommandTopic id;", "  const char * name;  ///< ROS name",
              "  const dds_topic_descriptor_t * descriptor;",
              "  std::uint8_t mode;      ///< control_mode a refused sample counts under; 0: the sample's own", "};",
              "", "inline constexpr CommandTopicSpec kCommandTopics[] = {",
              *[f'  {{CommandTopic::k{e["id"]}, k{e["id"]}, &{c_type(e["type"])}_desc, {mode(e)}}},  // {e["type"]}'
                for e in cmds],
              "};", "static_assert(sizeof(kCommandTopics) / sizeof(kCommandTopics[0]) == "
              "static_cast<int>(CommandTopic::kCount));", "",
              "}  // namespace openral::topics", ""]
    return "\n".join(lines)


def py(table: dict) -> str:
    return "\n".join([
        '"""Generated from idl/topics.json by idl/cmake/topics.py: edit the table, not this file.',
        "", "Names are ROS names relative to the node's namespace.\"\"\"", "",
        *[f'{snake(e["id"])} = "{e["name"]}"  # {e["type"]}'
          for e in table["commands"] + table["requests"] + table["outputs"]],
        "", f"# Per camera: {CAMERA} stands for the camera's name (camera_topic).",
        *[f'{snake(e["id"])} = "{e["name"]}"  # {e["type"]}' for e in table["camera_outputs"]],
        "", "", "def camera_topic(pattern: str, camera: str) -> str:",
        f'    """A per-camera name above for camera `camera` ({CAMERA} replaced)."""',
        f'    return pattern.replace("{CAMERA}", camera)', ""])


def snake(ident: str) -> str:
    """CartesianDelta -> CARTESIAN_DELTA."""
    return "".join(("_" + c if c.isupper() and i else c) for i, c in enumerate(ident)).upper()


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", required=True, type=Path)
    ap.add_argument("--cpp", type=Path)
    ap.add_argument("--py", type=Path)
    ap.add_argument("--names", choices=("commands", "requests", "outputs", "camera_outputs"))
    ap.add_argument("--camera", default="*", help="camera_outputs: the name {camera} stands for")
    a = ap.parse_args()
    table = json.loads(a.json.read_text(encoding="utf-8"))
    if a.names:
        print("\n".join(e["name"].replace(CAMERA, a.camera) for e in table[a.names]))
    if a.cpp:
        write(a.cpp, cpp(table))
    if a.py:
        write(a.py, py(table))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
