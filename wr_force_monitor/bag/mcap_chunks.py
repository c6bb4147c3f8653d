"""An MCAP file writer that builds its chunks with numpy, many messages per call.

mcap-python's ``Writer.add_message`` costs some microseconds per message (one
``Message`` object, one ``struct.pack`` per field, one index tuple); a replay
writes millions. This writer packs the 31-byte Message record headers of a
whole batch into one numpy structured array, joins them with the payloads per
chunk, and writes per chunk one Chunk record followed by one MessageIndex
record per channel (packed with numpy too). The small records (Header,
Schema, Channel, Metadata, Statistics, ChunkIndex, SummaryOffset, Footer) are
written with ``mcap.records``.

Layout (MCAP spec, https://mcap.dev/spec): magic, Header, then in the order of
the calls Schema / Channel / Metadata records and chunks (each Chunk directly
followed by its MessageIndex records), DataEnd, summary (schemas, channels,
statistics, chunk indexes, metadata indexes, summary offsets), Footer, magic.
Schemas and channels are written outside chunks, before the first message
that needs them, so a streaming reader of a cut-off file knows them.

After every chunk the stream's ``flush()`` is called, so a process killed
between calls leaves every finished chunk on disk.
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Callable, Sequence
from typing import IO, Final

import numpy as np
import numpy.typing as npt
from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (
    Channel,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)

from wr_force_monitor.bag.mcap_format import MAGIC, MESSAGE_HEADER, MESSAGE_HEADER_SIZE

#: Message record length field counts channel id, sequence and both times besides the data.
_MESSAGE_FIXED: Final = 2 + 4 + 8 + 8
_INDEX_ENTRY: Final = np.dtype([("log_time", "<u8"), ("offset", "<u8")])
#: A Chunk record's opcode, length, start and end time, uncompressed size and CRC, and the
#: length of the compression name (which follows, then the length of the records).
_CHUNK_HEAD: Final = struct.Struct("<BQQQQII")


def message_headers(
    channel_ids: npt.ArrayLike,
    sequences: npt.ArrayLike,
    log_times: npt.ArrayLike,
    publish_times: npt.ArrayLike,
    data_sizes: npt.ArrayLike,
) -> npt.NDArray[np.void]:
    """The Message records' fields before their data, one row per message (scalars broadcast)."""
    headers = np.empty(np.shape(log_times), dtype=MESSAGE_HEADER)
    headers["opcode"] = Opcode.MESSAGE
    headers["length"] = np.asarray(data_sizes, dtype=np.uint64) + _MESSAGE_FIXED
    headers["channel_id"] = channel_ids
    headers["sequence"] = sequences
    headers["log_time"] = log_times
    headers["publish_time"] = publish_times
    return headers


def message_records(
    channel_id: int,
    first_sequence: int,
    log_times: npt.NDArray[np.uint64],
    publish_times: npt.NDArray[np.uint64],
    data_size: int,
    fill: Callable[[npt.NDArray[np.uint8]], None],
) -> npt.NDArray[np.uint8]:
    """Complete Message records of ``n`` messages of one channel whose data are all
    ``data_size`` bytes, one row each (``(n, 31 + data_size)``): the header fields
    packed with numpy, then ``fill`` writes the data into the ``(n, data_size)`` view
    after them (no copy of the data in between). Sequences count up from
    ``first_sequence``."""
    n = len(log_times)
    out = np.empty((n, MESSAGE_HEADER_SIZE + data_size), dtype=np.uint8)
    sequences = np.arange(first_sequence, first_sequence + n, dtype=np.uint32)
    headers = message_headers(channel_id, sequences, log_times, publish_times, data_size)
    out[:, :MESSAGE_HEADER_SIZE] = headers.view(np.uint8).reshape(n, MESSAGE_HEADER_SIZE)
    fill(out[:, MESSAGE_HEADER_SIZE:])
    return out


def _no_compression(data: bytes | memoryview) -> bytes | memoryview:
    return data


#: zstd level of the chunks: -3, one of zstd's fast (negative) levels. Compressing the
#: chunks is the largest single cost of writing replay output (3.2 GB of records per hour
#: of a six-wheelset recording). Measured 2026-12-17 on 133 MB of replay chunks, CPU time,
#: median of 3 interleaved rounds, load average 6.8: level 3 0.23 GB/s (ratio 6.43),
#: level 1 0.49 GB/s (6.56), -1 0.65 (6.46), -3 0.76 (6.26), -4 0.85 (5.59): -3 is 1.55x
#: level 1 for files 4.8 % larger; below -3 the ratio drops faster than the time.
ZSTD_LEVEL: Final = -3
#: zstd chunks carry zstd's own content checksum (xxh64 of the uncompressed records, computed
#: inside the compression pass and verified by zstd's decoder whenever it decompresses) and
#: 0 as the Chunk record's CRC32, which the MCAP spec defines as "no CRC validation". The
#: CRC32 was a second pass over the 3.2 GB of records of an hour of replay output (zlib,
#: about 3 GB/s here: 1.1 s per hour); the checksum costs no measurable time (zstd -3 on
#: 544 MB of replay chunks: 0.561 s without, 0.556 s with, CPU time, load average 5.9).
#: lz4 and uncompressed chunks keep the CRC32 (lz4.frame's checksum is off by default).
ZSTD_CONTENT_CHECKSUM: Final = True


def _compressor(compression: str) -> tuple[str, Callable[[bytes | memoryview], bytes | memoryview]]:
    """(name in the Chunk record, compress function); the names mcap-python writes."""
    if compression == "zstd":
        import zstandard

        compressor = zstandard.ZstdCompressor(
            level=ZSTD_LEVEL, write_checksum=ZSTD_CONTENT_CHECKSUM
        )
        return "zstd", compressor.compress
    if compression == "lz4":
        import lz4.frame

        compress: Callable[[bytes | memoryview], bytes | memoryview] = lz4.frame.compress
        return "lz4", compress
    return "", _no_compression


def _end(builder: RecordBuilder) -> bytes:
    return bytes(builder.end())  # type: ignore[no-untyped-call]


_MESSAGE_INDEX_HEAD: Final = struct.Struct("<BQHI")


def message_index_records(
    channel_ids: npt.NDArray[np.uint16],
    log_times: npt.NDArray[np.uint64],
    offsets: npt.NDArray[np.uint64],
) -> list[tuple[int, int, bytes]]:
    """(channel id, message count, MessageIndex record (op 0x07)) of each channel in a chunk,
    by channel id; entries ordered by log time, then offset. One sort for all channels."""
    if len(log_times) < 2 or (
        bool(np.all(log_times[1:] >= log_times[:-1])) and bool(np.all(offsets[1:] > offsets[:-1]))
    ):  # records in log-time order (the usual case): by channel alone, stably, is the same
        order = np.argsort(channel_ids, kind="stable")
    else:
        order = np.lexsort((offsets, log_times, channel_ids))
    entries = np.empty(len(order), dtype=_INDEX_ENTRY)
    entries["log_time"] = log_times[order]
    entries["offset"] = offsets[order]
    body = entries.tobytes()
    ids, starts, counts = np.unique(channel_ids[order], return_index=True, return_counts=True)
    size = _INDEX_ENTRY.itemsize
    out = []
    for cid, start, count in zip(ids.tolist(), starts.tolist(), counts.tolist(), strict=True):
        part = body[start * size : (start + count) * size]
        head = _MESSAGE_INDEX_HEAD.pack(Opcode.MESSAGE_INDEX, 2 + 4 + len(part), cid, len(part))
        out.append((cid, count, head + part))
    return out


class _OpenChunk:
    """Messages collected for the next Chunk record."""

    def __init__(self) -> None:
        self.pieces: list[bytes | memoryview] = []
        self.size = 0
        self.count = 0
        self.channel_ids: list[npt.NDArray[np.uint16]] = []
        self.log_times: list[npt.NDArray[np.uint64]] = []
        self.offsets: list[npt.NDArray[np.uint64]] = []


class ChunkedMcapWriter:
    """Write an MCAP file to ``stream``; chunks of about ``chunk_size`` uncompressed bytes.

    ``compression`` is ``"zstd"``, ``"lz4"`` or ``"none"``. Ids of schemas and
    channels count from 1 in the order of registration.
    """

    def __init__(self, stream: IO[bytes], chunk_size: int, compression: str) -> None:
        self._stream = stream
        self._chunk_size = chunk_size
        self._compression, self._compress = _compressor(compression)
        self._schemas: list[Schema] = []
        self._channels: list[Channel] = []
        self._chunk_indexes: list[ChunkIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self._channel_counts: dict[int, int] = {}
        self._message_count = 0
        self._start_time = 0
        self._end_time = 0
        self._position = 0
        self._chunk = _OpenChunk()
        # single messages wait here as Python values until a batch of them is packed
        self._pending: tuple[list[int], list[int], list[int], list[int], list[bytes]] = (
            [],
            [],
            [],
            [],
            [],
        )
        self._pending_size = 0

    # -- plain records -------------------------------------------------------------
    def _write(self, data: bytes | memoryview) -> None:
        self._stream.write(data)
        self._position += len(data)

    @staticmethod
    def _record(record: Header | Schema | Channel | Metadata | DataEnd | Footer) -> bytes:
        builder = RecordBuilder()
        record.write(builder)
        return _end(builder)

    def start(self, profile: str, library: str) -> None:
        self._write(MAGIC + self._record(Header(profile=profile, library=library)))

    def register_schema(self, name: str, encoding: str, data: bytes) -> int:
        schema = Schema(id=len(self._schemas) + 1, name=name, encoding=encoding, data=data)
        self._schemas.append(schema)
        self._write(self._record(schema))
        return schema.id

    def register_channel(
        self, topic: str, message_encoding: str, schema_id: int, metadata: dict[str, str]
    ) -> int:
        channel = Channel(
            id=len(self._channels) + 1,
            topic=topic,
            message_encoding=message_encoding,
            schema_id=schema_id,
            metadata=dict(metadata),
        )
        self._channels.append(channel)
        self._write(self._record(channel))
        return channel.id

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        record = self._record(Metadata(name=name, metadata=dict(data)))
        self._metadata_indexes.append(
            MetadataIndex(offset=self._position, length=len(record), name=name)
        )
        self._write(record)

    # -- messages --------------------------------------------------------------------
    @property
    def open_chunk_bytes(self) -> int:
        """Uncompressed bytes of the chunk not yet written."""
        return self._chunk.size + self._pending_size

    def add_message(
        self, channel_id: int, log_time: int, data: bytes, publish_time: int, sequence: int = 0
    ) -> None:
        """Append one message (arguments as mcap-python's ``Writer.add_message``).

        It is packed with the next batch, or when the chunk fills up, or at the end.
        """
        channels, sequences, logs, publishes, datas = self._pending
        channels.append(channel_id)
        sequences.append(sequence)
        logs.append(log_time)
        publishes.append(publish_time)
        datas.append(data)
        self._pending_size += MESSAGE_HEADER_SIZE + len(data)
        if self.open_chunk_bytes > self._chunk_size:
            self._pack_pending()

    def _pack_pending(self) -> None:
        channels, sequences, logs, publishes, datas = self._pending
        if not datas:
            return
        self._pending = ([], [], [], [], [])
        self._pending_size = 0
        self._add(
            np.array(channels, dtype=np.uint16),
            np.array(sequences, dtype=np.uint32),
            np.array(logs, dtype=np.uint64),
            np.array(publishes, dtype=np.uint64),
            datas,
        )

    def add_messages(
        self,
        channel_ids: npt.NDArray[np.uint16],
        sequences: npt.NDArray[np.uint32],
        log_times: npt.NDArray[np.uint64],
        publish_times: npt.NDArray[np.uint64],
        datas: Sequence[bytes],
    ) -> None:
        """Append messages in the given order (arrays of equal length; values checked by caller)."""
        self._pack_pending()
        self._add(channel_ids, sequences, log_times, publish_times, datas)

    def add_record_buffer(
        self,
        buffer: bytes | memoryview,
        record_sizes: npt.NDArray[np.int64],
        channel_ids: npt.NDArray[np.uint16],
        log_times: npt.NDArray[np.uint64],
    ) -> None:
        """Append complete Message records (:func:`message_records`) that lie back to back
        in ``buffer``, in that order; ``record_sizes``, ``channel_ids`` and ``log_times`` are
        theirs, one per record (their sizes add up to the buffer's length).

        The chunks finished here are compressed straight from views of ``buffer``; the
        records left in the open chunk are copied, so the caller may reuse ``buffer``
        once this returns (``write_blocks`` does: a fresh buffer per step cost the
        kernel's zeroing of its pages, about a sixth of replay's writing).
        """
        self._pack_pending()
        view = memoryview(buffer)
        self._add_pieces(lambda j0, j1, b0, b1: view[b0:b1], record_sizes, channel_ids, log_times)
        pieces = self._chunk.pieces
        if pieces and isinstance(pieces[-1], memoryview) and pieces[-1].obj is view.obj:
            pieces[-1] = bytes(pieces[-1])  # at most one piece of this call stays open

    def _add(
        self,
        channel_ids: npt.NDArray[np.uint16],
        sequences: npt.NDArray[np.uint32],
        log_times: npt.NDArray[np.uint64],
        publish_times: npt.NDArray[np.uint64],
        datas: Sequence[bytes],
    ) -> None:
        n = len(datas)
        if n == 0:
            return
        sizes = np.fromiter(map(len, datas), dtype=np.uint64, count=n)
        headers = message_headers(channel_ids, sequences, log_times, publish_times, sizes)
        raw = headers.tobytes()
        h = MESSAGE_HEADER_SIZE
        pieces: list[bytes] = [b""] * (2 * n)  # header, data, header, data ...
        pieces[0::2] = [raw[i * h : (i + 1) * h] for i in range(n)]
        pieces[1::2] = datas
        record_sizes = (sizes + h).astype(np.int64)
        self._add_pieces(
            lambda j0, j1, b0, b1: b"".join(pieces[2 * j0 : 2 * j1]),
            record_sizes,
            channel_ids,
            log_times,
        )

    def _add_pieces(
        self,
        records: Callable[[int, int, int, int], bytes | memoryview],
        record_sizes: npt.NDArray[np.int64],
        channel_ids: npt.NDArray[np.uint16],
        log_times: npt.NDArray[np.uint64],
    ) -> None:
        """Records into chunks; ``records(j0, j1, b0, b1)`` gives the bytes of records
        ``j0 .. j1 - 1`` (bytes ``b0 .. b1 - 1`` counted from the first record's start)."""
        n = len(record_sizes)
        if n == 0:
            return
        ends = np.cumsum(record_sizes)  # end of record j counted from the batch's start
        start = 0
        while start < n:
            before = int(ends[start - 1]) if start else 0
            # mcap-python's rule: a chunk is finished by the message that makes it exceed the size
            limit = self._chunk_size - self._chunk.size + before
            stop = min(int(np.searchsorted(ends, limit, side="right")) + 1, n)
            chunk = self._chunk
            chunk.pieces.append(records(start, stop, before, int(ends[stop - 1])))
            offsets = ends[start:stop] - record_sizes[start:stop] - before + chunk.size
            chunk.offsets.append(offsets.astype(np.uint64))
            chunk.channel_ids.append(np.asarray(channel_ids[start:stop], dtype=np.uint16))
            chunk.log_times.append(np.asarray(log_times[start:stop], dtype=np.uint64))
            chunk.size += int(ends[stop - 1]) - before
            chunk.count += stop - start
            if chunk.size > self._chunk_size:
                self._finish_chunk()
            start = stop

    def _finish_chunk(self) -> None:
        chunk = self._chunk
        if chunk.count == 0:
            return
        self._chunk = _OpenChunk()
        records = chunk.pieces[0] if len(chunk.pieces) == 1 else b"".join(chunk.pieces)
        channel_ids = np.concatenate(chunk.channel_ids)
        log_times = np.concatenate(chunk.log_times)
        offsets = np.concatenate(chunk.offsets)
        compressed = self._compress(records)
        start_time, end_time = int(log_times.min()), int(log_times.max())
        compression = self._compression.encode()
        # the Chunk record (op 0x06) written out: its fields, then the compressed records
        chunk_head = (
            _CHUNK_HEAD.pack(
                Opcode.CHUNK,
                _CHUNK_HEAD.size - 9 + len(compression) + 8 + len(compressed),
                start_time,
                end_time,
                len(records),
                0 if self._compression == "zstd" and ZSTD_CONTENT_CHECKSUM else zlib.crc32(records),
                len(compression),
            )
            + compression
            + struct.pack("<Q", len(compressed))
        )
        chunk_length = len(chunk_head) + len(compressed)
        chunk_start = self._position
        index_start = chunk_start + chunk_length
        index_offsets: dict[int, int] = {}
        index_parts: list[bytes] = []
        index_length = 0
        for cid, count, part in message_index_records(channel_ids, log_times, offsets):
            index_offsets[cid] = index_start + index_length
            index_parts.append(part)
            index_length += len(part)
            self._channel_counts[cid] = self._channel_counts.get(cid, 0) + count
        self._write(chunk_head)
        self._write(compressed)
        self._write(b"".join(index_parts))
        self._chunk_indexes.append(
            ChunkIndex(
                message_start_time=start_time,
                message_end_time=end_time,
                chunk_start_offset=chunk_start,
                chunk_length=chunk_length,
                message_index_offsets=index_offsets,
                message_index_length=index_length,
                compression=self._compression,
                compressed_size=len(compressed),
                uncompressed_size=len(records),
            )
        )
        if self._message_count == 0:
            self._start_time, self._end_time = start_time, end_time
        else:
            self._start_time = min(self._start_time, start_time)
            self._end_time = max(self._end_time, end_time)
        self._message_count += chunk.count
        self._stream.flush()

    # -- end ---------------------------------------------------------------------------
    def finish(self) -> None:
        """Write the open chunk, DataEnd, the summary, the footer and the closing magic."""
        self._pack_pending()
        self._finish_chunk()
        self._write(self._record(DataEnd(data_section_crc=0)))
        summary_start = self._position
        summary = RecordBuilder()
        offsets: list[SummaryOffset] = []

        def group(opcode: Opcode, records: Sequence[Schema | Channel | Statistics]) -> None:
            begin = summary.count
            for record in records:
                record.write(summary)
            offsets.append(SummaryOffset(opcode, summary_start + begin, summary.count - begin))

        group(Opcode.SCHEMA, self._schemas)
        group(Opcode.CHANNEL, self._channels)
        statistics = Statistics(
            attachment_count=0,
            channel_count=len(self._channels),
            channel_message_counts=dict(sorted(self._channel_counts.items())),
            chunk_count=len(self._chunk_indexes),
            message_count=self._message_count,
            message_end_time=self._end_time,
            message_start_time=self._start_time,
            metadata_count=len(self._metadata_indexes),
            schema_count=len(self._schemas),
        )
        group(Opcode.STATISTICS, [statistics])
        for opcode, indexes in (
            (Opcode.CHUNK_INDEX, self._chunk_indexes),
            (Opcode.METADATA_INDEX, self._metadata_indexes),
        ):
            begin = summary.count
            for index in indexes:
                index.write(summary)
            offsets.append(SummaryOffset(opcode, summary_start + begin, summary.count - begin))
        summary_offset_start = summary_start + summary.count
        for offset in offsets:
            offset.write(summary)
        summary_data = _end(summary)
        footer_head = struct.pack(
            "<BQQQ", Opcode.FOOTER, 8 + 8 + 4, summary_start, summary_offset_start
        )
        crc = zlib.crc32(footer_head, zlib.crc32(summary_data))
        footer = Footer(
            summary_start=summary_start, summary_offset_start=summary_offset_start, summary_crc=crc
        )
        self._write(summary_data + self._record(footer) + MAGIC)
        self._stream.flush()
