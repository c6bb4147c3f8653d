"""Vectorised CDR encoding of fixed-layout stamped messages (outputs, replay, reference model).

A topic of WrenchStamped, Imu, TwistStamped or of a JointState with fixed
joint names has one byte layout for every message: only the stamp and some
float64 runs change. :class:`FixedLayout` builds that layout once (with
:class:`~wr_force_monitor.cdr.cursor.Writer`, so the alignment is the one rule
of :mod:`wr_force_monitor.cdr.cursor`) and fills an ``(n, size)`` byte array
for ``n`` messages at a time. The bytes are plain little-endian CDR (XCDR1,
what rmw writes), padding zeroed, ending at the message's real end; tests
deserialize them with rclpy and compare them with rclpy's serialization
(test/cdr/test_fixed_layout.py).
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from wr_force_monitor.cdr.cursor import Writer
from wr_force_monitor.cdr.encapsulation import HEADER_SIZE

WRENCH_STAMPED = "geometry_msgs/msg/WrenchStamped"
TWIST_STAMPED = "geometry_msgs/msg/TwistStamped"
JOINT_STATE = "sensor_msgs/msg/JointState"
IMU = "sensor_msgs/msg/Imu"

#: (offset in the message, number of float64 values) of one run of values.
Run = tuple[int, int]


@dataclass(frozen=True)
class FixedLayout:
    """One topic's message bytes with the offsets of its stamp and of its value runs.

    The values of a message are the float64 of ``runs`` in order (a row of
    ``value_count`` numbers); every other byte is the template's.
    """

    type_name: str
    template: bytes
    stamp_offset: int
    runs: tuple[Run, ...]
    #: The whole message as one struct (template bytes, stamp, template bytes, values,
    #: template bytes ...) so that :meth:`encode_one` is a single C call.
    _one: struct.Struct = field(init=False, repr=False, compare=False)
    _parts: tuple[bytes, ...] = field(init=False, repr=False, compare=False)
    _bounds: tuple[int, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        pos, parts, fmt, bounds = self.stamp_offset + 8, [], "<", [0]
        if self.stamp_offset < 0:
            raise ValueError(f"{self.type_name}: stamp offset {self.stamp_offset} < 0")
        parts.append(self.template[: self.stamp_offset])
        fmt += f"{len(parts[0])}s i I"
        for offset, count in self.runs:
            if offset < pos or count <= 0:
                raise ValueError(
                    f"{self.type_name}: value run ({offset}, {count}) overlaps the stamp or "
                    "the run before it, or is empty"
                )
            parts.append(self.template[pos:offset])
            fmt += f" {offset - pos}s {count}d"
            pos = offset + 8 * count
            bounds.append(bounds[-1] + count)
        if pos > len(self.template):
            raise ValueError(f"{self.type_name}: stamp/values offsets outside the template")
        parts.append(self.template[pos:])
        fmt += f" {len(self.template) - pos}s"
        object.__setattr__(self, "_one", struct.Struct(fmt))
        object.__setattr__(self, "_parts", tuple(parts))
        object.__setattr__(self, "_bounds", tuple(bounds))

    @property
    def size(self) -> int:
        return len(self.template)

    @property
    def value_count(self) -> int:
        return self._bounds[-1]

    def rows(
        self, stamp_ns: npt.NDArray[np.int64], values: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.uint8]:
        """``(n, size)`` bytes: row ``i`` is the message of ``stamp_ns[i]`` and ``values[i]``."""
        out = np.empty((int(stamp_ns.shape[0]), self.size), dtype=np.uint8)
        self.encode_into(out, stamp_ns, values)
        return out

    def encode(self, stamp_ns: npt.NDArray[np.int64], values: npt.NDArray[np.float64]) -> bytes:
        """All messages concatenated (``size`` bytes each), in row order."""
        return self.rows(stamp_ns, values).tobytes()

    def _pieces(
        self, stamp_ns: npt.NDArray[np.int64], values: npt.NDArray[np.float64]
    ) -> list[tuple[int, npt.NDArray[np.uint8]]]:
        """(offset, bytes) of every run of a message, in order, together covering it once:
        the template's pieces (``(width,)``, the same in every message), the stamp and the
        value runs (``(n, width)``, one row per message)."""
        n = int(stamp_ns.shape[0])
        raw = np.ascontiguousarray(values, dtype="<f8").reshape(n, self.value_count).view(np.uint8)
        stamp = np.empty((n, 8), dtype=np.uint8)
        stamp[:, :4] = (stamp_ns // 1_000_000_000).astype("<i4").view(np.uint8).reshape(n, 4)
        stamp[:, 4:] = (stamp_ns % 1_000_000_000).astype("<u4").view(np.uint8).reshape(n, 4)
        s, parts = self.stamp_offset, self._parts
        out: list[tuple[int, npt.NDArray[np.uint8]]] = []
        if s:
            out.append((0, np.frombuffer(parts[0], dtype=np.uint8)))
        out.append((s, stamp))
        pos = s + 8
        for i, ((offset, count), first) in enumerate(zip(self.runs, self._bounds, strict=False)):
            if offset > pos:
                out.append((pos, np.frombuffer(parts[i + 1], dtype=np.uint8)))
            out.append((offset, raw[:, 8 * first : 8 * (first + count)]))
            pos = offset + 8 * count
        if pos < self.size:
            out.append((pos, np.frombuffer(parts[-1], dtype=np.uint8)))
        return out

    def encode_into(
        self,
        out: npt.NDArray[np.uint8],
        stamp_ns: npt.NDArray[np.int64],
        values: npt.NDArray[np.float64],
    ) -> None:
        """Write the messages into the rows of ``out`` (shape ``(n, size)``, may be a view
        of wider rows, e.g. MCAP records with their header in front).

        Every byte of a row is written once: the template's pieces between the
        stamp and the value runs, the stamp, the runs.
        """
        n = int(stamp_ns.shape[0])
        if out.shape != (n, self.size):
            raise ValueError(f"{self.type_name}: out has shape {out.shape}, not ({n}, {self.size})")
        for offset, piece in self._pieces(stamp_ns, values):
            out[:, offset : offset + piece.shape[-1]] = piece

    def scatter_into(
        self,
        buffer: npt.NDArray[np.uint8],
        dest: npt.NDArray[np.int64],
        stamp_ns: npt.NDArray[np.int64],
        values: npt.NDArray[np.float64],
        head: npt.NDArray[np.uint8] | None = None,
    ) -> None:
        """Write message ``i`` at ``buffer[dest[i] : dest[i] + size]`` (``dest`` ascending, the
        messages not overlapping, inside the buffer): the bytes of :meth:`encode_into`, put
        in place segment by segment (each one numpy assignment of items of its width over
        the buffer), with no ``(n, size)`` array in between. ``head`` (``(n, h)`` bytes, e.g.
        the MCAP record headers) goes right before each message, at ``dest[i] - h``.

        A template piece of more than :data:`BROADCAST_MIN_BYTES` is put on its own (the
        same item in every message); the shorter pieces, the stamp, the values and
        ``head`` next to each other are first joined into rows and put as one segment:
        every assignment of items costs a copy call per message, whatever its width.
        """
        n = int(stamp_ns.shape[0])
        h = 0 if head is None else int(head.shape[1])
        if dest.shape != (n,) or (head is not None and head.shape[0] != n):
            raise ValueError(f"{self.type_name}: {dest.shape[0]} destinations for {n} messages")
        if n == 0:
            return
        if int(dest[0]) - h < 0 or int(dest[-1]) + self.size > buffer.shape[0]:
            raise ValueError(
                f"{self.type_name}: messages at {int(dest[0]) - h} .. {int(dest[-1]) + self.size} "
                f"outside the buffer of {buffer.shape[0]} bytes"
            )
        if n > 1 and int(np.diff(dest).min()) < self.size + h:
            raise ValueError(
                f"{self.type_name}: destinations closer than the size {self.size}"
                + (f" + head {h}" if h else "")
            )
        pieces = self._pieces(stamp_ns, values)
        if head is not None:
            pieces.insert(0, (-h, head))
        for offset, piece in _segments(pieces, n):
            width = piece.shape[-1]
            item = np.dtype((np.void, width))
            items: npt.NDArray[np.void] = np.ndarray(
                (buffer.shape[0] - width + 1,), dtype=item, buffer=buffer, strides=(1,)
            )
            if piece.ndim == 1:  # the template's: the same bytes in every message
                items[dest + offset] = piece.view(item)[0]
            else:
                items[dest + offset] = np.ascontiguousarray(piece).view(item).reshape(n)

    def encode_one(self, stamp_ns: int, values: Sequence[float]) -> bytes:
        """One message (the live node's path; equal bytes to :meth:`encode`)."""
        # Hot path (three messages per live sample): one precompiled Struct.pack, no
        # template copy or format string per call.
        sec, nsec = divmod(stamp_ns, 1_000_000_000)
        parts = self._parts
        if len(parts) == 3:  # one run of values (every output message)
            return self._one.pack(parts[0], sec, nsec, parts[1], *values, parts[2])
        args: list[object] = [parts[0], sec, nsec]
        bounds = self._bounds
        for i in range(len(self.runs)):
            args.append(parts[i + 1])
            args.extend(values[bounds[i] : bounds[i + 1]])
        args.append(parts[-1])
        return self._one.pack(*args)

    def split(self, data: bytes) -> list[bytes]:
        size = self.size
        return [data[i : i + size] for i in range(0, len(data), size)]


#: Template pieces longer than this are put into the messages on their own by
#: :meth:`FixedLayout.scatter_into` (one broadcast item); shorter ones are joined with the
#: rows next to them. Measured 2026-12-17 on replay's steps (2777 messages of a topic, CPU
#: time, load average 2.5): WrenchStamped (84 bytes, pieces of 4, 8, 24, 48 bytes) with
#: its record header 0.54-0.58 ms per step piece by piece, 0.41-0.46 ms as whole rows;
#: the safety JointState (1236 bytes, names 800) 1.23-1.69 ms with the names broadcast,
#: 1.87-2.09 ms as whole rows.
BROADCAST_MIN_BYTES = 64


def _segments(
    pieces: list[tuple[int, npt.NDArray[np.uint8]]], n: int
) -> list[tuple[int, npt.NDArray[np.uint8]]]:
    """``pieces`` (offset, bytes; in order, adjacent) with the runs between long template
    pieces joined into ``(n, width)`` rows: fewer, wider assignments, the same bytes."""
    out: list[tuple[int, npt.NDArray[np.uint8]]] = []
    run: list[tuple[int, npt.NDArray[np.uint8]]] = []

    def close() -> None:
        if len(run) == 1:
            out.append(run[0])
        elif run:
            start = run[0][0]
            last_at, last = run[-1]
            rows = np.empty((n, last_at + last.shape[-1] - start), dtype=np.uint8)
            for at, piece in run:
                rows[:, at - start : at - start + piece.shape[-1]] = piece
            out.append((start, rows))
        run.clear()

    for at, piece in pieces:
        if piece.ndim == 1 and piece.shape[0] > BROADCAST_MIN_BYTES:
            close()
            out.append((at, piece))
        else:
            run.append((at, piece))
    close()
    return out


def _header(body: Writer, frame_id: str) -> int:
    """std_msgs/Header; returns the body offset of the stamp."""
    at = body.zeros(8, 4)  # builtin_interfaces/Time: int32 sec, uint32 nanosec
    body.string(frame_id)
    return at


def _layout(type_name: str, body: Writer, stamp: int, runs: Sequence[Run]) -> FixedLayout:
    """Body offsets -> message offsets (after the encapsulation header)."""
    return FixedLayout(
        type_name,
        body.message(),
        HEADER_SIZE + stamp,
        tuple((HEADER_SIZE + at, count) for at, count in runs),
    )


def wrench_stamped_layout(frame_id: str) -> FixedLayout:
    """Values: force x, y, z, torque x, y, z."""
    body = Writer()
    stamp = _header(body, frame_id)
    values = body.zeros(8 * 6, 8)
    return _layout(WRENCH_STAMPED, body, stamp, [(values, 6)])


def twist_stamped_layout(frame_id: str) -> FixedLayout:
    """Values: linear x, y, z, angular x, y, z."""
    body = Writer()
    stamp = _header(body, frame_id)
    values = body.zeros(8 * 6, 8)
    return _layout(TWIST_STAMPED, body, stamp, [(values, 6)])


def joint_state_layout(
    frame_id: str, names: Sequence[str], *, velocity: bool = False
) -> FixedLayout:
    """Values: the positions of ``names``, then (``velocity``) their velocities; no efforts."""
    body = Writer()
    stamp = _header(body, frame_id)
    body.u32(len(names))
    for name in names:
        body.string(name)
    runs: list[Run] = []
    for present in (True, velocity):  # position, velocity
        count = len(names) if present else 0
        body.u32(count)
        if count:
            runs.append((body.zeros(8 * count, 8), count))
    body.u32(0)  # effort
    return _layout(JOINT_STATE, body, stamp, runs)


def imu_layout(frame_id: str, *, orientation: bool) -> FixedLayout:
    """sensor_msgs/Imu; covariances zero ("unknown"), REP 145.

    Values: with ``orientation``, the quaternion x, y, z, w, then angular velocity
    x, y, z [rad/s] and linear acceleration x, y, z [m/s^2]; without, only the
    last six, the quaternion left at identity and ``orientation_covariance[0] = -1``
    (orientation not measured, as sensor_msgs/Imu's definition asks).
    """
    body = Writer()
    stamp = _header(body, frame_id)
    runs: list[Run] = []
    quaternion = body.float64s((0.0, 0.0, 0.0, 1.0))
    if orientation:
        runs.append((quaternion, 4))
    body.float64s((0.0 if orientation else -1.0, *(0.0,) * 8))
    runs.append((body.zeros(8 * 3, 8), 3))  # angular_velocity
    body.zeros(8 * 9, 8)
    runs.append((body.zeros(8 * 3, 8), 3))  # linear_acceleration
    body.zeros(8 * 9, 8)
    return _layout(IMU, body, stamp, runs)
