"""The ROS 2 type hashes (RIHS01) of every wire type, as the node's build computed them
(idl/cmake/rihs01.py -> <build>/python/openral_type_hashes.py): TYPE_HASHES by DDS type name,
and user_data(type), the USER_DATA a writer announces so the node accepts it."""

from openral_type_hashes import TYPE_HASHES, user_data

__all__ = ["TYPE_HASHES", "user_data"]
