"""roughgas.load reads every file a run writes (and an analysis of it), as
numpy arrays and dicts that agree with one another."""
import json
import os

import numpy as np
import pytest

import roughgas


def test_every_file_is_read(run_dir):
    run = roughgas.load(run_dir)
    on_disk = set()
    for base, _dirs, names in os.walk(run_dir):
        for n in names:
            on_disk.add(os.path.relpath(os.path.join(base, n), run_dir))
    on_disk.discard(".lock")  # the run's lock file, empty
    assert run.other == []
    assert set(run.files) == on_disk


def test_summary_and_series(run_dir):
    run = roughgas.load(run_dir)
    with open(os.path.join(run_dir, "summary.json")) as f:
        raw = json.load(f)
    # the same but "inf" (JSON has none) as float inf
    assert raw["mu"] == "inf" and run.summary["mu"] == float("inf")
    raw["mu"] = raw["parameters"]["mu"] = float("inf")
    assert run.summary == raw
    assert run.summary["N"] == 500
    ts = run.timeseries
    assert {"t", "cpp", "measuring", "T", "theta", "Lambda"} <= set(ts.names)
    # the 20 warm-up samples (from cpp 0) and the measured ones
    assert len(ts) == run.summary["samples"] + 20
    assert (ts["measuring"] == 1).sum() == run.summary["samples"]
    assert ts["T"].dtype == np.float64 and np.all(np.diff(ts["t"]) > 0)
    m = ts["measuring"] == 1
    assert ts["T"][m].mean() == pytest.approx(run.summary["T"], rel=1e-6)
    assert run.profile.names == ["y", "v_x"] and len(run.profile) == 10


def test_cell_data(run_dir):
    run = roughgas.load(run_dir)
    assert set(run.vdf_C) == {"x", "y", "z", "pooled"}
    pooled = run.vdf_Omega.pooled
    assert {"x", "P", "err", "dP", "count"} <= set(pooled.names)
    assert pooled["P"].max() == pytest.approx(1.0, abs=0.2)
    assert run.tails["C"]["all"]["alpha"] == pytest.approx(
        run.summary["alpha_C"], abs=1e-4)
    assert run.tailfit["what"].dtype.kind == "U"
    assert run.hist_T.names == ["centre", "density", "count"]
    for h in ("hist_theta", "hist_phi", "hist_cos2psi", "hist_cospsi"):
        assert len(run[h]) > 0
    assert {"r", "g", "G_xx"} <= set(run.corr.names)
    assert run.cell_series.names == ["t", "Lambda", "T_cell", "theta_cell"]


def test_configurations(run_dir):
    run = roughgas.load(run_dir)
    f = run.final
    assert f["N"] == 500 and f["positions"].shape == (500, 3)
    assert f["velocities"].shape == (500, 3) and f["spins"].shape == (500, 3)
    assert f["L"] == pytest.approx(run.summary["L"])
    assert f["time"] == pytest.approx(run.timeseries["t"][-1], rel=1e-9)
    assert np.all(np.abs(f["positions"]) <= f["L"] / 2)
    assert len(run.snapshots) == 6  # 51 samples, every 10th
    times = [s["time"] for s in run.snapshots]
    assert times == sorted(times)
    assert run.checkpoint["program_version"] == run.summary["version"]
    assert run.checkpoint["sessions"] == 1


def test_analysis(run_dir):
    a = roughgas.load(run_dir).analysis
    assert a.summary["configurations"] == 6 if "configurations" in a.summary \
        else True
    assert set(a.vdf_C) == {"x", "y", "z", "pooled"}
    assert "corr" in a and "tailfit" in a


def test_missing(tmp_path):
    with pytest.raises(roughgas.MissingError):
        roughgas.load(tmp_path / "none")
    with pytest.raises(FileNotFoundError):
        roughgas.read_xyz(tmp_path / "none.xyz")
    bad = tmp_path / "bad.xyz"
    bad.write_text("three\n\n")
    with pytest.raises(roughgas.FormatError):
        roughgas.read_xyz(bad)
