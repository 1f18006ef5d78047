"""The build's REP-2011 hashes (idl/cmake/rihs01.py) against ROS 2's own: its generator
(rosidl_adapter .msg -> .idl, rosidl_parser, rosidl_generator_type_description) run here on the
same .msg files, and the share/<pkg>/msg/*.json the wheels and the colcon build installed."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import REPO, wheel_hash


def ros2_generator_hashes(tmp_path: Path) -> dict[str, str]:
    from rosidl_adapter.msg import convert_msg_to_idl
    from rosidl_generator_type_description import (
        calculate_type_hash,
        extract_full_type_description,
        serialize_individual_type_description,
    )
    from rosidl_parser.definition import IdlLocator, Message
    from rosidl_parser.parser import parse_idl_file

    idl = REPO / "idl"
    type_map = {}
    for msg in sorted(idl.glob("*/msg/*.msg")):
        pkg = msg.parts[-3]
        out = tmp_path / pkg
        (out / "msg").mkdir(parents=True, exist_ok=True)
        idl_file = convert_msg_to_idl(idl / pkg, pkg, Path("msg") / msg.name, out / "msg")
        content = parse_idl_file(IdlLocator(out, Path("msg") / Path(idl_file).name))
        for element in content.content.elements:
            if isinstance(element, Message):
                d = serialize_individual_type_description(element.structure.namespaced_type, element.structure.members)
                type_map[d["type_name"]] = d
    return {t: calculate_type_hash(extract_full_type_description(t, type_map)) for t in type_map}


def test_ros2s_generator_gives_every_build_hash(tmp_path, build_hashes_all):
    theirs = ros2_generator_hashes(tmp_path)
    # One type per .msg file: none lost and none extra.
    assert len(theirs) == len(build_hashes_all) == len(list((REPO / "idl").glob("*/msg/*.msg")))
    assert theirs == build_hashes_all


def test_installed_type_descriptions_carry_every_build_hash(build_hashes_all):
    for type_name, ours in build_hashes_all.items():
        assert wheel_hash(type_name) == ours, type_name


@pytest.mark.parametrize("type_name,value", [
    ("sensor_msgs/msg/JointState", "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e"),
    ("geometry_msgs/msg/Twist", "RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a"),
])
def test_the_issues_reference_values(build_hashes_all, type_name, value):
    assert build_hashes_all[type_name] == value
