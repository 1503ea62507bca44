"""Tables as users read them: read_table names the columns of every table
the project writes (a run's, collect's table.tsv, a sweep's sweep.tsv, and
tables whose names stand only in a '#' line) with numbers as numbers; pandas.read_csv(sep="\\t",
comment="#") names the run's columns too; load(DIR).to_pandas(); summary
"inf" as float inf; an H5MD trajectory attached through roughgas.h5md."""
import glob
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import roughgas

pd = pytest.importorskip("pandas")  # python3-pandas (tools/deps.sh)


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory, binary):
    d = str(tmp_path_factory.mktemp("tables") / "sweep")
    subprocess.run([binary, "sweep", "--out", d, "--N", "200", "--warmup", "5",
                    "--collisions", "10", "--mu", "0.3,inf", "--quiet"],
                   check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    table = os.path.join(d, "..", "table.tsv")
    subprocess.run([binary, "collect", d, "--out", table], check=True)
    return d, table


def test_collect_table(sweep_dir):
    _, path = sweep_dir
    t = roughgas.read_table(path)
    assert t.names[:9] == ["point", "N", "phi", "e", "beta", "mu", "kappa",
                           "shear", "seed"]
    assert len(t) == 2 and list(t["point"]) == ["N200_mu0.3", "N200_muinf"]
    assert t["mu"].dtype == np.float64 and t["mu"][0] == 0.3
    assert t["mu"][1] == math.inf
    assert t["T"].dtype == np.float64 and np.all(t["T"] > 0)
    assert t["steady"].dtype == bool
    assert t["state"].dtype.kind == "U"
    assert list(t["wall-e"]) == ["same", "same"]  # a wall's law: "same"
    # theta_over_T_theory: null (NA) with friction, a number without
    tt = t["theta_over_T_theory"]
    assert math.isnan(tt[0]) and tt[1] > 0
    df = t.to_pandas()
    assert list(df.columns) == t.names and df["mu"].iloc[1] == math.inf


def test_sweep_tsv(sweep_dir):
    d, _ = sweep_dir
    t = roughgas.read_table(os.path.join(d, "sweep.tsv"))
    assert t.names[:3] == ["index", "name", "N"]
    assert list(t["mu"]) == [0.3, math.inf]


def test_pandas_names_the_run_tables(run_dir):
    """Every table of a run, read by pandas as docs/python.md says, has the
    columns read_table gives."""
    files = sorted(glob.glob(os.path.join(run_dir, "*.tsv")))
    assert len(files) >= 11
    for f in files:
        t = roughgas.read_table(f)
        df = pd.read_csv(f, sep="\t", comment="#")
        assert list(df.columns) == t.names, f
        assert len(df) == len(t), f
    ts = pd.read_csv(os.path.join(run_dir, "timeseries.tsv"), sep="\t",
                     comment="#")
    assert ts["T"].dtype == np.float64 and ts["measuring"].iloc[-1] == 1


@pytest.mark.parametrize("flags", [
    ["--shear", "0", "--e", "0.8"],  # free cooling: hcs_series.tsv
    ["--shear", "0", "--walls", "flat", "--gravity", "0.1", "--phi",
     "0.05", "--vibrate-A", "0.5", "--vibrate-F", "0.3"],  # profile_y.tsv
])
def test_pandas_names_other_states(tmp_path, binary, flags):
    """The tables of a cooling and of a walled run, too."""
    d = str(tmp_path / "r")
    subprocess.run([binary, "run", "--N", "300", "--warmup", "5",
                    "--collisions", "20", "--out", d, "--quiet"] + flags,
                   check=True, stderr=subprocess.DEVNULL,
                   stdout=subprocess.DEVNULL)
    files = sorted(glob.glob(os.path.join(d, "*.tsv")))
    assert any(f.endswith(("hcs_series.tsv", "profile_y.tsv")) for f in files)
    for f in files:
        t = roughgas.read_table(f)
        df = pd.read_csv(f, sep="\t", comment="#")
        assert list(df.columns) == t.names, f
        assert len(df) == len(t), f


def test_load_to_pandas(run_dir):
    run = roughgas.load(run_dir)
    assert run.summary["mu"] == math.inf
    assert run.summary["parameters"]["mu"] == math.inf
    p = run.to_pandas()
    assert list(p.timeseries.columns) == run.timeseries.names
    assert np.array_equal(p.timeseries["T"].to_numpy(), run.timeseries["T"])
    assert list(p.profile.columns) == ["y", "v_x"]
    v = p.vdf_C
    assert list(v.columns[:3]) == ["block", "x", "P"]
    assert set(v["block"]) == {"x", "y", "z", "pooled"}
    assert p.summary["mu"] == math.inf and p.summary["N"] == 500
    assert p.tailfit["what"].iloc[0] in ("C", "Omega")
    assert "corr" in p.analysis and "final" not in p


def test_older_tables(tmp_path):
    # the names only in the last '#' line
    f = tmp_path / "old.tsv"
    f.write_text("# a series\n# t\tT\n0\t1.5\n1\tinf\n")
    t = roughgas.read_table(f)
    assert t.names == ["t", "T"] and t["T"][1] == math.inf
    f.write_text("# x: bin centre, probability density, count\n1\t2\t3\n")
    assert roughgas.read_table(f).names == ["centre", "density", "count"]
    # a first row of text and numbers is data, not names
    f.write_text("# what\tx\nC\t1\nOmega\t2\n")
    t = roughgas.read_table(f)
    assert t.names == ["what", "x"] and list(t["what"]) == ["C", "Omega"]
    f.write_text("a\tb\n1\tNA\n2\tx\n")
    t = roughgas.read_table(f)
    assert t["a"].dtype == np.float64 and math.isnan(t["b"].astype(object)[0])
    assert t["b"][1] == "x"  # mixed: numbers and text as objects


@pytest.fixture()
def h5_run(tmp_path, binary):
    d = str(tmp_path / "r")
    subprocess.run([binary, "run", "--N", "100", "--warmup", "2",
                    "--collisions", "4", "--out", d, "--quiet"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(d, "traj.h5"), "wb") as f:
        f.write(b"\x89HDF\r\n\x1a\n")
    return d


def test_trajectory_attached(h5_run, monkeypatch):
    seen = []
    mod = type(sys)("roughgas.h5md")
    mod.read_trajectory = lambda path: seen.append(path) or {"frames": 3}
    monkeypatch.setitem(sys.modules, "roughgas.h5md", mod)
    run = roughgas.load(h5_run)
    assert run.trajectory == {"frames": 3}
    assert seen == [os.path.join(h5_run, "traj.h5")]
    assert "traj.h5" in run.files and "traj.h5" not in run.other


def test_trajectory_without_h5md(h5_run, monkeypatch):
    monkeypatch.setitem(sys.modules, "roughgas.h5md", None)  # import fails
    run = roughgas.load(h5_run)
    assert "trajectory" not in run and "traj.h5" in run.other
