"""The encapsulation header: written once, and read as plain CDR only when it is plain CDR."""

from __future__ import annotations

import numpy as np
import pytest

from wr_force_monitor.cdr.encapsulation import (
    CDR_BE,
    CDR_LE,
    HEADER,
    PL_CDR_BE,
    PL_CDR_LE,
    is_plain_little_endian,
)
from wr_force_monitor.cdr.fixed_layout import wrench_stamped_layout
from wr_force_monitor.cdr.layout import LayoutMismatchError
from wr_force_monitor.cdr.layout import wrench_stamped_layout as walk


def test_every_encoder_writes_the_one_header() -> None:
    from wr_force_monitor.cdr.diagnostics import DiagnosticArrayEncoder

    wrench = wrench_stamped_layout("ws1_left_contact").encode(
        np.array([5], dtype=np.int64), np.zeros((1, 6))
    )
    diag = DiagnosticArrayEncoder().encode(5, [(0, "n", "m", "ws1", [("k", "v")])])
    assert wrench[:4] == HEADER == diag[:4] == b"\x00\x01\x00\x00"


@pytest.mark.parametrize(
    ("ident", "plain"), [(CDR_LE, True), (CDR_BE, False), (PL_CDR_LE, False), (PL_CDR_BE, False)]
)
def test_only_little_endian_plain_cdr_is_read_as_plain(ident: bytes, plain: bool) -> None:
    data = wrench_stamped_layout("f").encode(np.array([5], dtype=np.int64), np.ones((1, 6)))
    other = ident + data[2:]
    assert is_plain_little_endian(other) is plain
    if plain:
        assert walk(other).fields["force"][1] == 3
    else:  # a parameter list or big endian is refused, never read at plain offsets
        with pytest.raises(LayoutMismatchError):
            walk(other)


def test_a_short_buffer_is_not_cdr() -> None:
    assert not is_plain_little_endian(b"\x00\x01")


@pytest.mark.parametrize("ident", [CDR_BE, PL_CDR_LE, PL_CDR_BE])
def test_every_decoder_leaves_other_encapsulations_to_rclpy(ident: bytes) -> None:
    """The node's input readers, the DiagnosticArray decoder and the layout walker all
    take `is_plain_little_endian` as the rule: a parameter list is not read as plain CDR."""
    from rclpy.serialization import serialize_message

    from test.live.synthetic import deflection, imu, speed
    from wr_force_monitor.cdr import inputs
    from wr_force_monitor.cdr.diagnostics import (
        DiagnosticArrayDecodeError,
        DiagnosticArrayEncoder,
        decode,
    )

    def other(data: bytes) -> bytes:
        return ident + data[2:]

    raw_imu = serialize_message(imu(5, "ws1_left_axlebox", (0.1, 0.2, 9.81), yaw=0.01))
    raw_js = serialize_message(deflection(5, (1e-3, 2e-3, 3e-4, 4e-4)))
    raw_speed = serialize_message(speed(5, 10.0))
    assert inputs.imu_values(raw_imu) is not None  # the plain bytes are read ...
    assert inputs.imu_values(other(raw_imu)) is None  # ... the others left to rclpy
    assert inputs.twist_speed(other(raw_speed)) is None
    assert inputs.joint_state_values(other(raw_js)) is None
    reader = inputs.JointStateReader()
    assert reader.read(raw_js) is not None
    assert reader.read(other(raw_js)) is None  # also once the layout is cached
    assert inputs.raw_stamp_ns(other(raw_js)) == 0
    for kind, raw in (("axlebox_imu", raw_imu), ("deflection", raw_js), ("speed", raw_speed)):
        assert inputs.malformed_reason(kind, other(raw)[:20]) is None  # rclpy's to judge
    diag = DiagnosticArrayEncoder().encode(5, [(0, "n", "m", "ws1", [("k", "v")])])
    with pytest.raises(DiagnosticArrayDecodeError, match="little-endian plain CDR"):
        decode(other(diag))


def test_an_unknown_encapsulation_is_named() -> None:
    from wr_force_monitor.cdr.inputs import malformed_reason

    assert malformed_reason("speed", b"\x00\x07\x00\x00" + bytes(60)) == (
        "unknown encapsulation 0007 (64 bytes)"
    )
