"""Vectorised CDR encoding of fixed-layout stamped messages (replay's fast path).

A topic of WrenchStamped or of a JointState with fixed joint names has one
byte layout for every message: only the stamp and the float64 block change.
:class:`FixedLayout` builds that layout once and fills an ``(n, size)`` byte
array for ``n`` messages at a time. The bytes are plain little-endian CDR
(XCDR1, what rmw writes); tests deserialize them with rclpy and compare.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from wr_force_monitor.cdr.cursor import Writer

WRENCH_STAMPED = "geometry_msgs/msg/WrenchStamped"
JOINT_STATE = "sensor_msgs/msg/JointState"


@dataclass(frozen=True)
class FixedLayout:
    type_name: str
    template: bytes
    stamp_offset: int
    values_offset: int
    value_count: int
    #: The whole message as one struct (template bytes, stamp, template bytes, values,
    #: template bytes) so that :meth:`encode_one` is a single C call.
    _one: struct.Struct = field(init=False, repr=False, compare=False)
    _parts: tuple[bytes, bytes, bytes] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        s, v, end = self.stamp_offset, self.values_offset, self.values_offset + 8 * self.value_count
        if not (s >= 0 and s + 8 <= v and end <= len(self.template)):
            raise ValueError(f"{self.type_name}: stamp/values offsets outside the template")
        head, mid, tail = self.template[:s], self.template[s + 8 : v], self.template[end:]
        fmt = f"<{len(head)}s i I {len(mid)}s {self.value_count}d {len(tail)}s"
        object.__setattr__(self, "_one", struct.Struct(fmt))
        object.__setattr__(self, "_parts", (head, mid, tail))

    @property
    def size(self) -> int:
        return len(self.template)

    def encode(self, stamp_ns: npt.NDArray[np.int64], values: npt.NDArray[np.float64]) -> bytes:
        """All messages concatenated (``size`` bytes each), in row order."""
        out = np.empty((int(stamp_ns.shape[0]), self.size), dtype=np.uint8)
        self.encode_into(out, stamp_ns, values)
        return out.tobytes()

    def encode_into(
        self,
        out: npt.NDArray[np.uint8],
        stamp_ns: npt.NDArray[np.int64],
        values: npt.NDArray[np.float64],
    ) -> None:
        """Write the messages into the rows of ``out`` (shape ``(n, size)``, may be a view
        of wider rows, e.g. MCAP records with their header in front)."""
        n = int(stamp_ns.shape[0])
        if out.shape != (n, self.size):
            raise ValueError(f"{self.type_name}: out has shape {out.shape}, not ({n}, {self.size})")
        vals = np.ascontiguousarray(values, dtype="<f8").reshape(n, self.value_count)
        s, v = self.stamp_offset, self.values_offset
        end = v + 8 * self.value_count
        head, mid, tail = self._parts
        if s:
            out[:, :s] = np.frombuffer(head, dtype=np.uint8)
        out[:, s + 8 : v] = np.frombuffer(mid, dtype=np.uint8)
        if tail:
            out[:, end:] = np.frombuffer(tail, dtype=np.uint8)
        out[:, s : s + 4] = (stamp_ns // 1_000_000_000).astype("<i4").view(np.uint8).reshape(n, 4)
        nsec = (stamp_ns % 1_000_000_000).astype("<u4")
        out[:, s + 4 : s + 8] = nsec.view(np.uint8).reshape(n, 4)
        out[:, v:end] = vals.view(np.uint8).reshape(n, 8 * self.value_count)

    def encode_one(self, stamp_ns: int, values: Sequence[float]) -> bytes:
        """One message (the live node's path; equal bytes to :meth:`encode`)."""
        # Hot path (three messages per live sample): one precompiled Struct.pack, no
        # template copy or format string per call.
        head, mid, tail = self._parts
        sec, nsec = divmod(stamp_ns, 1_000_000_000)
        return self._one.pack(head, sec, nsec, mid, *values, tail)

    def split(self, data: bytes) -> list[bytes]:
        size = self.size
        return [data[i : i + size] for i in range(0, len(data), size)]


def _header(body: Writer, frame_id: str) -> int:
    at = body.zeros(8, 4)  # builtin_interfaces/Time: int32 sec, uint32 nanosec
    body.string(frame_id)
    return at


def wrench_stamped_layout(frame_id: str) -> FixedLayout:
    """Values: force x, y, z, torque x, y, z."""
    body = Writer()
    stamp = _header(body, frame_id)
    values = body.zeros(8 * 6, 8)
    return FixedLayout(WRENCH_STAMPED, body.message(), 4 + stamp, 4 + values, 6)


def joint_state_layout(frame_id: str, names: Sequence[str]) -> FixedLayout:
    """Values: the positions of ``names``; no velocities, no efforts."""
    body = Writer()
    stamp = _header(body, frame_id)
    body.u32(len(names))
    for name in names:
        body.string(name)
    body.u32(len(names))
    values = body.zeros(8 * len(names), 8) if names else body.pos
    body.u32(0)  # velocity
    body.u32(0)  # effort
    return FixedLayout(JOINT_STATE, body.message(), 4 + stamp, 4 + values, len(names))
