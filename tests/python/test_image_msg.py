"""ImageBytes_: sensor_msgs/Image with its pixels decoded as bytes, and otherwise the same type.
(That it matches the node's C writers is test_cameras' and test_env's, over the wire.)"""

from __future__ import annotations

import numpy as np
from builtin_interfaces.msg.dds_ import Time_
from openral_client.image_msg import ImageBytes_
from openral_client.observation import image_array
from sensor_msgs.msg.dds_ import Image_
from std_msgs.msg.dds_ import Header_

PIXELS = np.random.default_rng(3).integers(0, 256, size=5 * 7 * 3, dtype=np.uint8).tobytes()


def _fields(data) -> dict:
    return dict(header=Header_(stamp=Time_(sec=4, nanosec=5), frame_id="cam_optical_frame"), height=5, width=7,
                encoding="rgb8", is_bigendian=0, step=21, data=data)


def test_same_type_information_and_name_as_sensor_msgs_image():
    assert ImageBytes_.__idl__.get_type_info() == Image_.__idl__.get_type_info()
    assert ImageBytes_.__idl_typename__ == Image_.__idl_typename__


def test_decodes_the_generated_types_bytes_with_pixels_as_bytes():
    wire = Image_(**_fields(list(PIXELS))).serialize()
    got = ImageBytes_.deserialize(wire)
    assert isinstance(got.data, bytes) and got.data == PIXELS
    assert (got.header, got.height, got.width, got.encoding, got.step) == (
        _fields(None)["header"], 5, 7, "rgb8", 21)
    np.testing.assert_array_equal(image_array(got), image_array(Image_.deserialize(wire)))


def test_encodes_what_the_generated_type_encodes():
    # A bag stores an image as its sample's serialisation: it must be sensor_msgs/Image's CDR.
    assert ImageBytes_(**_fields(PIXELS)).serialize() == Image_(**_fields(list(PIXELS))).serialize()
    empty = ImageBytes_(**_fields(b""))
    assert Image_.deserialize(empty.serialize()).data == []
