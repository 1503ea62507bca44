"""roughgas.run and roughgas.sweep: the program from Python; its errors
as exceptions with the program's message."""
import numpy as np
import pytest

import roughgas


def test_run(tmp_path, monkeypatch):
    run = roughgas.run(N=200, warmup=5, collisions=20, seed=3,
                       out=tmp_path / "r")
    assert run.summary["N"] == 200 and run.summary["seed"] == 3
    assert run.summary["collisions_per_particle"] == 20
    assert run.final["positions"].shape == (200, 3)
    path = roughgas.run(N=200, warmup=0, collisions=5, load_result=False,
                        out=tmp_path / "p")
    assert roughgas.load(path).summary["warmup"] == 0


def test_run_leaves_no_temporary_directory(tmp_path, monkeypatch):
    # run() without out works in a temporary directory (here under
    # tmp_path), which is gone afterwards, after a failed run too
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    monkeypatch.setattr("tempfile.tempdir", str(tmp))
    run = roughgas.run(N=200, warmup=0, collisions=5, seed=4)
    assert run.summary["warmup"] == 0 and run.final["positions"].shape == (200, 3)
    assert list(tmp.iterdir()) == []
    with pytest.raises(roughgas.ParamError):
        roughgas.run(N=200, phi=2.0)
    assert list(tmp.iterdir()) == []
    with pytest.raises(roughgas.ParamError, match="out="):
        roughgas.run(N=200, load_result=False)


def test_run_errors(tmp_path):
    with pytest.raises(roughgas.ParamError, match="roughgas: .*phi"):
        roughgas.run(N=200, phi=2.0, out=tmp_path / "bad")
    with pytest.raises(roughgas.ParamError, match="no_such_option|unknown"):
        roughgas.run(no_such_option=1, out=tmp_path / "bad2")


def test_sweep(tmp_path):
    s = roughgas.sweep(tmp_path / "grid", N=100, e=[0.9, 0.7], beta=[0, 0.5],
                       warmup=2, collisions=10, jobs=2)
    t = s.table
    assert len(t) == 4 and len(s.points) == 4
    assert sorted(set(t["e"])) == [0.7, 0.9]
    assert np.all(np.isfinite(t["T"]))
    one = roughgas.load(s.points[0])
    assert one.summary["N"] == 100
    with pytest.raises(roughgas.ParamError):
        roughgas.sweep(tmp_path / "g2", e=[], collisions=10)
