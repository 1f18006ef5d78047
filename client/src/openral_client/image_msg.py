"""sensor_msgs/Image as the node's image readers take it: the pixels as `bytes`.

The cyclonedds binding decodes a sequence<uint8> into a list of Python ints, one per byte, though
it decodes an array of uint8 as bytes: the list, and turning it back into bytes, cost many times
what the bytes do per frame (camera_bench.decode_cost; the figures are in docs/benchmarks.md),
CPU time a policy process beside the node takes from the cores the node's tick runs on.

ImageBytes_ is sensor_msgs/Image with the same type name, fields and XTypes type information, so
it matches the same writers, ROS 2's included, and carries the same RIHS01 hash; only `data`
decodes with the binding's bytes machine, whose CDR (a uint32 length, then the bytes, 4-aligned)
is that of a sequence<uint8>.
"""

from dataclasses import dataclass

import cyclonedds.idl as idl
import cyclonedds.idl.annotations as annotate
import cyclonedds.idl.types as types
from cyclonedds.idl._machinery import BytesMachine
from sensor_msgs.msg.dds_ import Image_
from std_msgs.msg.dds_ import Header_


@dataclass
@annotate.final
@annotate.autoid("sequential")
class ImageBytes_(idl.IdlStruct, typename=Image_.__idl_typename__):
    header: Header_
    height: types.uint32
    width: types.uint32
    encoding: str
    is_bigendian: types.uint8
    step: types.uint32
    data: types.sequence[types.uint8]


def _decode_data_as_bytes() -> None:
    spec = ImageBytes_.__idl__
    spec.populate()
    if spec.get_type_info() != Image_.__idl__.get_type_info():
        raise RuntimeError("ImageBytes_ no longer has sensor_msgs/Image's type information: "
                           "its fields must follow the generated Image_")
    for machine in (spec.v0_machine, spec.v2_machine):
        machine.members_machines["data"] = BytesMachine()


_decode_data_as_bytes()
