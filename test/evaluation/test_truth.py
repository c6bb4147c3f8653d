"""Truth topics aligned to the estimator's samples."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from test.evaluation import synthetic as syn
from test.evaluation.conftest import Grid
from wr_force_monitor.errors import InputDataError
from wr_force_monitor.evaluation.runs import load_mcap_run
from wr_force_monitor.evaluation.truth import truth_wheelsets


def test_truth_is_aligned_and_in_the_documented_signs(grid: Grid) -> None:
    run = load_mcap_run(grid.runs[1], grid.params)
    assert run.name == "g15_89"  # left curve, no cant: cant deficiency
    assert run.scenario["speed_kmh"] == "15.0"
    assert truth_wheelsets(grid.runs[0]) == ["ws1", "ws2"]
    for wid in ("ws1", "ws2"):
        t = run.truth[wid]
        n = len(run.recording.signals[wid])
        assert len(t) == n
        assert np.isfinite(t.Q_L).all() and np.isfinite(t.section).all()
        # static wheel load is about half the axle load: Q = force.z > 0
        assert 15e3 < float(np.median(t.Q_L)) < 35e3
        # the wheelset pushes the rails outwards (to the right, H < 0)
        arc = t.section == 2
        assert float(np.mean(t.H[arc])) < 0.0
        assert set(np.unique(t.section)) == {0.0, 1.0, 2.0}


def test_recording_without_truth_is_refused(grid: Grid, tmp_path: Path) -> None:
    sc = syn.Scenario("bare", 20.0, 200.0, 0.0)
    path = syn.make_run(sc, grid.params, tmp_path, with_truth=False)
    with pytest.raises(InputDataError, match=r"bare.mcap: has no truth topic /truth/ws1/left"):
        load_mcap_run(path, grid.params)


def test_a_run_of_fewer_wheelsets_is_read_for_those_with_truth(grid: Grid, tmp_path: Path) -> None:
    """A recording of two wheelsets (the reference model's one-bogie set-up) read with the
    six-wheelset tram file: ws1 and ws2, the same samples as with the two-wheelset file."""
    from wr_force_monitor.config.params import load_params

    tram = load_params(
        syn.write_params(tmp_path / "tram.yaml", wheelsets=[f"ws{i}" for i in range(1, 7)])
    )
    run = load_mcap_run(grid.runs[1], tram)
    assert list(run.recording.signals) == ["ws1", "ws2"] and list(run.truth) == ["ws1", "ws2"]
    two = load_mcap_run(grid.runs[1], grid.params)
    for wid in ("ws1", "ws2"):
        np.testing.assert_array_equal(run.truth[wid].Q_L, two.truth[wid].Q_L)
        assert len(run.recording.signals[wid]) == len(two.recording.signals[wid])


def test_a_truth_wheelset_the_file_does_not_list_is_refused(grid: Grid, tmp_path: Path) -> None:
    from wr_force_monitor.config.params import load_params

    one = load_params(syn.write_params(tmp_path / "one.yaml", wheelsets=["ws1"]))
    with pytest.raises(
        InputDataError, match=r"g15_89.mcap: has truth of wheelset\(s\) ws2 that the parameter file"
    ):
        load_mcap_run(grid.runs[1], one)
