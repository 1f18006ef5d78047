"""The constants generated from the .msg files (idl/cmake/msg_constants.py) are the ones the node
is built with: the control modes (ActionChunk.msg) and the chunk limits (ChunkHeader.msg), as the
C++ Mode enum and limits the bindings expose."""

from __future__ import annotations

import openral_chunk_limits as limits
import openral_hal as hal
import openral_modes as modes


def test_modes_are_the_node_modes_by_name_and_value():
    assert modes.NAMES == {int(m): name for name, m in hal.Mode.__members__.items()}
    assert all(hal.mode_name(hal.Mode(v)) == name for v, name in modes.NAMES.items())
    assert len(modes.NAMES) == hal.MODE_COUNT


def test_chunk_limits_are_the_node_limits():
    assert limits.MAX_HORIZON == hal.MAX_HORIZON
    assert limits.MAX_CHUNK_COUNT == hal.MAX_CHUNKS_PER_TRACE
    assert limits.MAX_NAME_LENGTH == hal.MAX_NAME_LENGTH
