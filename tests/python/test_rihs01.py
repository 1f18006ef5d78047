"""The REP-2011 hash rules (idl/cmake/rihs01.py) and the build-time hashes they produced.

The cross-check against ROS 2's own generator and the wheels' JSON is in
tests/ros2/test_type_hashes_ros2.py (it needs a ROS 2 venv)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("rihs01", REPO / "idl" / "cmake" / "rihs01.py")
rihs01 = importlib.util.module_from_spec(spec)
spec.loader.exec_module(rihs01)

KNOWN = {  # ROS 2's values (Jazzy and Kilted wheels agree)
    "sensor_msgs/msg/JointState": "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e",
    "geometry_msgs/msg/Twist": "RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a",
    "builtin_interfaces/msg/Time": "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197",
    "std_msgs/msg/Header": "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01",
}


def idl_registry() -> rihs01.Registry:
    reg = rihs01.Registry()
    for f in sorted((REPO / "idl").glob("*/msg/*.msg")):
        reg.add_file(REPO / "idl", f)
    return reg


@pytest.mark.parametrize("type_name", sorted(KNOWN))
def test_standard_types_hash_to_ros2s_values(type_name):
    assert idl_registry().type_hash(type_name) == KNOWN[type_name]


def test_field_types_follow_type_description_interfaces():
    ft = rihs01.field_type
    assert ft("float64", "p") == {"type_id": 11, "capacity": 0, "string_capacity": 0, "nested_type_name": ""}
    assert ft("float64[6]", "p")["type_id"] == 11 + 48 and ft("float64[6]", "p")["capacity"] == 6
    assert ft("int64[<=3]", "p") == {"type_id": 8 + 96, "capacity": 3, "string_capacity": 0, "nested_type_name": ""}
    assert ft("string[]", "p")["type_id"] == 17 + 144
    assert ft("string<=256", "p") == {"type_id": 21, "capacity": 0, "string_capacity": 256, "nested_type_name": ""}
    assert ft("char[16]", "p")["type_id"] == 3 + 48  # .msg char is uint8
    assert ft("byte", "p")["type_id"] == 16 and ft("bool", "p")["type_id"] == 15
    assert ft("Row[]", "pkg")["nested_type_name"] == "pkg/msg/Row"
    assert ft("std_msgs/Header", "pkg") == {"type_id": 1, "capacity": 0, "string_capacity": 0,
                                            "nested_type_name": "std_msgs/msg/Header"}
    for bad in ("float64<=3", "Row<=3", "9x", "float64[a]"):
        with pytest.raises(ValueError):
            ft(bad, "p")


def test_constants_comments_and_defaults_do_not_change_the_hash():
    a, b = rihs01.Registry(), rihs01.Registry()
    a.add("p/msg/T", "uint8 A=1\n# comment\nfloat64 x 0.5  # default\nuint8 mode\n")
    b.add("p/msg/T", "float64 x\nuint8 mode\n")
    assert a.type_hash("p/msg/T") == b.type_hash("p/msg/T")


def test_any_change_of_a_field_or_a_nested_type_changes_the_hash():
    def h(row, chunk="Row[] rows\n"):
        reg = rihs01.Registry()
        reg.add("p/msg/Row", row)
        reg.add("p/msg/Chunk", chunk)
        return reg.type_hash("p/msg/Chunk")

    base = h("float64[6] delta\n")
    assert h("int64[6] delta\n") != base            # a same-named wrong type (int64 rows)
    assert h("float64[5] delta\n") != base
    assert h("float64[6] d\n") != base
    assert h("float64[6] delta\n", "Row[<=64] rows\n") != base
    assert h("float64[6] delta\n") == base


def test_referenced_types_are_listed_once_and_sorted():
    d = idl_registry().hashable("openral_msgs/msg/DropEvent")
    names = [r["type_name"] for r in d["referenced_type_descriptions"]]
    assert names == ["builtin_interfaces/msg/Time", "std_msgs/msg/Header"]
    assert list(d["type_description"]) == ["type_name", "fields"]
    assert list(d["type_description"]["fields"][0]["type"]) == [
        "type_id", "capacity", "string_capacity", "nested_type_name"]


def test_undefined_reference_is_an_error():
    reg = rihs01.Registry()
    reg.add("p/msg/T", "Missing m\n")
    with pytest.raises(KeyError, match="p/msg/Missing"):
        reg.type_hash("p/msg/T")


def test_build_wrote_the_same_hashes_for_cpp_and_python(build_dir):
    import openral_type_hashes

    hashes = {rihs01.dds_type_name(t): idl_registry().type_hash(t) for t in idl_registry().fields}
    assert openral_type_hashes.TYPE_HASHES == hashes
    header = (build_dir / "idl" / "openral_msgs" / "type_hashes.hpp").read_text()
    for dds, h in hashes.items():
        assert f'"{dds}", "{h}"' in header
    assert json.dumps(openral_type_hashes.user_data("geometry_msgs::msg::dds_::Twist_").decode()) == json.dumps(
        "typehash=" + KNOWN["geometry_msgs/msg/Twist"] + ";")
