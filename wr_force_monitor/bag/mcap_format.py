"""The MCAP constants of the project's own readers and writer, one home each.

The opcodes are the mcap package's (:class:`mcap.opcode.Opcode`), as plain ints
for the scanning loops (an int compares faster than an IntEnum member); the
magic is the one the mcap package writes. MCAP spec: https://mcap.dev/spec.
"""

from __future__ import annotations

from typing import Final

import numpy as np
from mcap.opcode import Opcode
from mcap.writer import MCAP0_MAGIC

#: The 8 bytes that open and close an MCAP file.
MAGIC: Final[bytes] = MCAP0_MAGIC

OP_HEADER: Final = int(Opcode.HEADER)
OP_FOOTER: Final = int(Opcode.FOOTER)
OP_SCHEMA: Final = int(Opcode.SCHEMA)
OP_CHANNEL: Final = int(Opcode.CHANNEL)
OP_MESSAGE: Final = int(Opcode.MESSAGE)
OP_CHUNK: Final = int(Opcode.CHUNK)
OP_MESSAGE_INDEX: Final = int(Opcode.MESSAGE_INDEX)
OP_METADATA: Final = int(Opcode.METADATA)
OP_DATA_END: Final = int(Opcode.DATA_END)

#: A Message record's fields before its data, packed little-endian (MCAP spec, op 0x05).
MESSAGE_HEADER: Final = np.dtype(
    [
        ("opcode", "u1"),
        ("length", "<u8"),
        ("channel_id", "<u2"),
        ("sequence", "<u4"),
        ("log_time", "<u8"),
        ("publish_time", "<u8"),
    ]
)
MESSAGE_HEADER_SIZE: Final = MESSAGE_HEADER.itemsize  # 31
#: Message record: opcode u8, length u64, channel u16, sequence u32, log u64, publish u64.
MESSAGE_DATA_OFFSET: Final = MESSAGE_HEADER_SIZE
