"""BagWriter.write_blocks (replay's path): the same file content as one write_serialized
per message in the same order.

Fixed-size blocks are encoded by FixedLayout.encode_into straight into the records;
the one-by-one reference takes each message from FixedLayout.encode_one, so the
comparison also checks the two encoders against each other. Files are read back by
mcap-python's streaming and indexed readers (every index checked against the
records) and by rosbags, which deserializes every message.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from test.bag.conftest import assert_rosbags_reads, check_indexes, chunk_layout, file_records
from wr_force_monitor.bag import writer
from wr_force_monitor.bag.definitions import message_class
from wr_force_monitor.bag.errors import BagError
from wr_force_monitor.bag.writer import BagWriter, MessageBlock, scatter_rows
from wr_force_monitor.cdr.diagnostics import DIAGNOSTIC_ARRAY, DiagnosticArrayEncoder
from wr_force_monitor.cdr.fixed_layout import FixedLayout, joint_state_layout, wrench_stamped_layout

T0 = 1_700_000_000_000_000_000


class _Case:
    """Three fixed-size topics sampled together and an irregular diagnostics topic."""

    def __init__(self, n: int, seed: int) -> None:
        rng = np.random.default_rng(seed)
        self.n = n
        self.stamps = T0 + 10_000_000 * np.arange(n, dtype=np.int64)
        self.layouts: list[tuple[str, FixedLayout, npt.NDArray[np.float64]]] = [
            ("/ws1/left", wrench_stamped_layout("ws1_left"), rng.normal(size=(n, 6))),
            ("/ws1/right", wrench_stamped_layout("ws1_right_x"), rng.normal(size=(n, 6))),
            (
                "/ws1/safety",
                joint_state_layout("ws1", ["a", "bb", "ccc"]),
                rng.normal(size=(n, 3)),
            ),
        ]
        k = max(1, n // 7)
        self.diag_stamps = np.sort(rng.choice(self.stamps, size=k)) + 1
        enc = DiagnosticArrayEncoder()
        self.diag_datas = [
            enc.encode(int(t), [(int(t) % 3, "n", "m" * int(t % 5), "ws1", [("k", str(t))])])
            for t in self.diag_stamps
        ]
        # the merge by stamp, a diagnostic before the samples stamped at or after it
        fixed = np.tile(np.arange(3), n)
        times = np.repeat(self.stamps, 3)
        at = np.searchsorted(times, self.diag_stamps, side="left")
        self.order = np.insert(fixed, at, 3)

    def blocks(self, place: bool = False) -> list[MessageBlock]:
        """The blocks; ``place``: the fixed ones also put their messages in place."""
        out = []
        for topic, layout, values in self.layouts:

            def fill(
                rows: npt.NDArray[np.uint8],
                start: int,
                stop: int,
                layout: FixedLayout = layout,
                values: npt.NDArray[np.float64] = values,
            ) -> None:
                layout.encode_into(rows, self.stamps[start:stop], values[start:stop])

            def put(
                buffer: npt.NDArray[np.uint8],
                dest: npt.NDArray[np.int64],
                start: int,
                stop: int,
                head: npt.NDArray[np.uint8],
                layout: FixedLayout = layout,
                values: npt.NDArray[np.float64] = values,
            ) -> None:
                stamps = self.stamps[start:stop]
                layout.scatter_into(buffer, dest, stamps, values[start:stop], head)

            out.append(
                MessageBlock(
                    topic,
                    layout.type_name,
                    self.stamps,
                    self.stamps + 3,
                    layout.size,
                    fill,
                    place=put if place else None,
                )
            )
        out.append(
            MessageBlock(
                "/diagnostics",
                DIAGNOSTIC_ARRAY,
                self.diag_stamps,
                self.diag_stamps + 3,
                datas=self.diag_datas,
            )
        )
        return out

    def messages(self) -> list[tuple[str, str, bytes, int]]:
        """(topic, type, data, log time) in the order of ``order``."""
        done = [0, 0, 0, 0]
        out = []
        for k in self.order.tolist():
            i = done[k]
            done[k] += 1
            if k == 3:
                t = int(self.diag_stamps[i])
                out.append(("/diagnostics", DIAGNOSTIC_ARRAY, self.diag_datas[i], t))
            else:
                topic, layout, values = self.layouts[k]
                t = int(self.stamps[i])
                out.append((topic, layout.type_name, layout.encode_one(t, values[i]), t))
        return out


def _one_by_one(target: Any, items: list[tuple[str, str, bytes, int]], **kw: Any) -> None:
    with BagWriter(target, **kw) as w:
        for topic, type_name, data, t in items:
            w.write_serialized(topic, type_name, data, t, t + 3)


@settings(max_examples=25, deadline=None)
@given(
    n=st.integers(1, 120),
    step=st.integers(1, 200),
    chunk_size=st.integers(64, 8000),
    seed=st.integers(0, 1000),
)
def test_blocks_equal_one_by_one(n: int, step: int, chunk_size: int, seed: int) -> None:
    """Also with the fixed messages put in place (FixedLayout.scatter_into): the same file."""
    case = _Case(n, seed)
    one, blocks, placed = io.BytesIO(), io.BytesIO(), io.BytesIO()
    _one_by_one(one, case.messages(), chunk_size=chunk_size, compression="none")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(writer, "BLOCK_STEP_MESSAGES", step)
        seen: list[int] = []
        with BagWriter(blocks, chunk_size=chunk_size, compression="none") as w:
            w.write_blocks(case.blocks(), case.order, progress=seen.append)
            assert w.message_count == len(case.order)
        with BagWriter(placed, chunk_size=chunk_size, compression="none") as w:
            w.write_blocks(case.blocks(place=True), case.order)
    assert placed.getvalue() == blocks.getvalue()
    assert file_records(blocks) == file_records(one)  # topic, bytes, times, sequence
    assert chunk_layout(blocks.getvalue()) == chunk_layout(one.getvalue())
    check_indexes(blocks.getvalue())
    assert seen[-1] == len(case.order) and seen == sorted(seen)


@pytest.mark.parametrize("compression", ["zstd", "lz4"])
def test_blocks_between_single_writes_read_by_rosbags(tmp_path: Path, compression: str) -> None:
    """Sequences count on across calls; compressed chunks; rosbags deserializes all."""
    case = _Case(300, 3)
    items = case.messages()
    first = ("/ws1/left", case.layouts[0][1].type_name, items[0][2], T0 - 5)
    path, ref = tmp_path / "blocks.mcap", tmp_path / "one.mcap"
    with BagWriter(path, chunk_size=4096, compression=compression) as w:
        w.write_serialized(*first, first[3] + 3)
        w.write_blocks(case.blocks(), case.order)
        w.write_serialized(*first[:3], T0 + 10**10, T0 + 10**10 + 3)
    last = (*first[:3], T0 + 10**10)
    _one_by_one(ref, [first, *items, last], chunk_size=4096, compression=compression)
    assert file_records(path) == file_records(ref)
    check_indexes(path.read_bytes())
    from rclpy.serialization import deserialize_message

    expected = [
        (topic, deserialize_message(data, message_class(ty)), t)
        for topic, ty, data, t in [first, *items, last]
    ]
    assert_rosbags_reads(path, expected)


def test_write_blocks_refuses_bad_input() -> None:
    case = _Case(10, 1)
    blocks = case.blocks()
    with BagWriter(io.BytesIO()) as w:
        with pytest.raises(BagError, match="order names it"):
            w.write_blocks(blocks, case.order[:-1])
        with pytest.raises(BagError, match=r"within 0 \.\. 3"):
            w.write_blocks(blocks, np.append(case.order, 4))
        with pytest.raises(BagError, match="one block per topic"):
            w.write_blocks([blocks[0], blocks[0]], np.tile([0, 1], 10))
        bad = MessageBlock("/x", DIAGNOSTIC_ARRAY, case.stamps, case.stamps)
        with pytest.raises(BagError, match="either size and fill, or datas"):
            w.write_blocks([bad], np.zeros(10, dtype=np.int64))
        no_fill = MessageBlock(
            "/x", DIAGNOSTIC_ARRAY, case.stamps, case.stamps, datas=[b"\0"] * 10, place=print
        )
        with pytest.raises(BagError, match="place needs size and fill"):
            w.write_blocks([no_fill], np.zeros(10, dtype=np.int64))
        assert w.message_count == 0


def test_scatter_rows_equals_a_copy_per_row() -> None:
    rng = np.random.default_rng(1)
    for _ in range(2000):
        m, w = int(rng.integers(1, 30)), int(rng.integers(1, 6))
        gaps = rng.choice([w, w + 1, w + 3], size=m - 1)
        dest = (int(rng.integers(0, 4)) + np.concatenate([[0], np.cumsum(gaps)])).astype(np.int64)
        size = int(dest[-1]) + w + int(rng.integers(0, 3))
        rows = rng.integers(0, 255, (m, w), dtype=np.uint8)
        got, want = np.zeros(size, np.uint8), np.zeros(size, np.uint8)
        for i in range(m):
            want[dest[i] : dest[i] + w] = rows[i]
        scatter_rows(got, dest, rows)
        assert np.array_equal(got, want)
    with pytest.raises(ValueError, match="outside the buffer"):
        scatter_rows(np.zeros(10, np.uint8), np.array([0, 8]), np.zeros((2, 3), np.uint8))
    with pytest.raises(ValueError, match="closer than the row width"):
        scatter_rows(np.zeros(10, np.uint8), np.array([0, 2]), np.zeros((2, 3), np.uint8))
