"""Robot description from Python: the shipped file, and malformed YAML refused with
openral_hal.ConfigError whose message (the C++ ConfigError's, unchanged) names the field."""

from __future__ import annotations

import math

import openral_hal as hal
import pytest
from conftest import ROBOT_YAML

WIRE_ORDER = [
    "base_x", "base_y", "base_yaw",
    *(f"panda_joint{i}" for i in range(1, 8)),
    "panda_gripper",
]


def test_shipped_description_has_eleven_joints_in_wire_order(description):
    assert description.name == "panda_mobile"
    assert description.joint_names == WIRE_ORDER
    assert [j.name for j in description.joints] == WIRE_ORDER
    assert description.joint_index("panda_gripper") == 10


def test_shipped_description_carries_the_franka_limits(description):
    j4 = description.joints[description.joint_index("panda_joint4")]
    assert (j4.lower, j4.upper) == (-3.0718, -0.0698)
    grip = description.joints[10]
    assert (grip.lower, grip.upper) == (0.0, 0.08)
    assert description.max_linear_speed == 1.0 and description.max_angular_speed == 1.5
    assert description.gains.kp == 150.0
    assert list(description.gains.output_max) == [0.05, 0.05, 0.05, 0.5, 0.5, 0.5]
    assert "panda_hand" in description.end_effectors and "base_link" in description.frames


def test_model_path_resolves_next_to_the_description(description):
    assert description.model_path.is_absolute() or str(description.model_path).startswith("/")
    assert description.model_path.name == "panda_mobile.xml"


def test_shipped_layouts_are_the_adr_and_panda_omron_ones(description):
    assert set(description.layouts) == {"adr_panda_mobile", "robosuite_panda_omron"}
    assert description.default_layout == "adr_panda_mobile"
    adr = description.layout()
    assert adr.size == 10 and len(adr) == 10
    assert [(s.name, s.start, s.width) for s in adr.slices] == [
        ("base", 0, 3), ("arm", 3, 6), ("gripper", 9, 1)]
    omron = description.layout("robosuite_panda_omron")
    assert omron.size == 12
    assert [(s.name, s.start, s.width) for s in omron.slices] == [
        ("arm", 0, 6), ("torso", 6, 1), ("base", 7, 3), ("gripper", 10, 1), ("mode", 11, 1)]
    assert omron.find("mode").defaults == [-1.0]
    assert omron.find("nope") is None
    base = omron.find("base")
    assert base.source == hal.SliceSource.BODY_TWIST
    assert base.fields == [0, 1, 5]  # vx, vy, wz
    assert math.isclose(base.scale[2], 1 / 1.5)


def test_unknown_layout_and_joint_raise_config_error(description):
    with pytest.raises(hal.ConfigError, match="no layout named 'nope'"):
        description.layout("nope")
    with pytest.raises(hal.ConfigError, match="no joint named 'elbow'"):
        description.joint_index("elbow")


def test_config_error_is_a_value_error():
    assert issubclass(hal.ConfigError, ValueError)


def test_missing_file_is_refused_with_its_path(tmp_path):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(hal.ConfigError) as e:
        hal.RobotDescription.load(str(missing))
    assert str(missing) in str(e.value)


SHIPPED = ROBOT_YAML.read_text()


def edited(old: str, new: str) -> str:
    assert old in SHIPPED, f"test bug: {old!r} not in robot.yaml"
    return SHIPPED.replace(old, new, 1)


# (edit of the shipped file, substrings the message must contain)
MALFORMED = {
    "missing name": (edited("name: panda_mobile\n", ""), ["field 'name'", "present"]),
    "missing model": (edited("model: ../../sim_backend", "# model: ../../sim_backend"),
                      ["field 'model'"]),
    "joint lower not a number": (edited("lower: -31.4", "lower: minus_pi"),
                                 ["joints[2].lower", "number"]),
    "joint missing upper": (edited("lower: -1.7628, upper: 1.7628,", "lower: -1.7628,"),
                            ["joints[4].upper"]),
    "inverted limits": (edited("lower: -10.0,   upper: 10.0", "lower: 10.0,   upper: -10.0"),
                        ["joints[0].upper"]),
    "wrong joint order": (edited("{name: base_x, ", "{name: base_q, "), ["joints[0].name", "'base_x'"]),
    "unknown source": (edited("source: body_twist,      start: 0",
                              "source: joint_velocity,  start: 0"),
                       ["layouts.adr_panda_mobile.slices[0].source", "'joint_velocity'"]),
    "unknown field": (edited("fields: [vx, vy, wz]}", "fields: [vx, vy, yaw]}"),
                      ["layouts.adr_panda_mobile.slices[0].fields[2]", "'yaw'"]),
    "slice past the end": (edited("source: gripper,         start: 9",
                                  "source: gripper,         start: 10"),
                           ["layouts.adr_panda_mobile.slices[2].start"]),
    "size not a number": (edited("size: 10", "size: ten"), ["layouts.adr_panda_mobile.size"]),
    "bad default layout": (edited("default_layout: adr_panda_mobile", "default_layout: other"),
                           ["'default_layout'", "'other'"]),
    "negative speed limit": (edited("max_linear_speed: 1.0", "max_linear_speed: -1.0"),
                             ["command_limits.max_linear_speed"]),
    "not yaml": ("joints: [unterminated\n  - {", ["not valid YAML"]),
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_malformed_description_names_the_field(case):
    text, needles = MALFORMED[case]
    with pytest.raises(hal.ConfigError) as e:
        hal.RobotDescription.parse(text, str(ROBOT_YAML.parent), "robot.yaml")
    msg = str(e.value)
    assert msg.startswith("robot.yaml"), msg
    for n in needles:
        assert n in msg, f"{n!r} missing from: {msg}"


def test_the_shipped_text_parses_from_a_string():
    d = hal.RobotDescription.parse(SHIPPED, str(ROBOT_YAML.parent), "robot.yaml")
    assert d.joint_names == WIRE_ORDER
