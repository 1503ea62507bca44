"""Sim(measure=True).run(): warm-up and measurement in this process, the
same averages with error bars as the summary.json of `roughgas run` with the
same parameters (mixtures, polydispersity, friction, walls, gravity,
driving); progress as a callback, a tqdm bar or a plain text bar; errors
as exceptions with the library's message; `with` closes."""
import math
import subprocess
import sys

import pytest

import roughgas

TIMING = ("wall_seconds", "cpu_seconds")

# (keywords of Sim, the same as roughgas run flags)
CASES = [
    (dict(mu=0.3, beta=0.4, e=0.8, seed=5),
     ["--mu", "0.3", "--beta", "0.4", "--e", "0.8", "--seed", "5"]),
    (dict(species="small:0.5,big:0.5:1.6:3", seed=3),
     ["--species", "small:0.5,big:0.5:1.6:3", "--seed", "3"]),
    (dict(species="small:0.5,big:0.5:1.6:3", seed=7,
          pairs={("small", "big"): {"e": 0.6}, ("big", "big"): {"mu": 0.2}}),
     ["--species", "small:0.5,big:0.5:1.6:3", "--pair.small-big.e", "0.6",
      "--pair.big-big.mu", "0.2", "--seed", "7"]),
    (dict(poly="lognormal:0.2", shear=0, seed=9),
     ["--poly", "lognormal:0.2", "--shear", "0", "--seed", "9"]),
    (dict(species={"a": {"count": 150}, "b": {"count": 150, "diameter": 1.3,
                                              "distribution": "uniform",
                                              "width": 0.1}}, seed=4),
     None),  # a polydisperse species in a mixture: a config file's keys
    (dict(walls="flat", shear=0, gravity=0.5, phi=0.05, seed=2),
     ["--walls", "flat", "--shear", "0", "--gravity", "0.5", "--phi", "0.05",
      "--seed", "2"]),
    (dict(drive_white=1.0, shear=0, seed=6),
     ["--drive-white", "1", "--shear", "0", "--seed", "6"]),
]

INI = """[species a]
count = 150
[species b]
count = 150
diameter = 1.3
distribution = uniform
width = 0.1
"""


@pytest.mark.parametrize("kw,flags", CASES)
def test_same_summary_as_roughgas_run(tmp_path, binary, kw, flags):
    args = [binary, "run"]
    if flags is None:  # the config file first
        (tmp_path / "c.ini").write_text(INI)
        args += [str(tmp_path / "c.ini"), "--seed", str(kw["seed"])]
    else:
        args += flags
    args += ["--N", "300", "--warmup", "10", "--collisions", "20", "--out",
             str(tmp_path / "r"), "--quiet"]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    want = roughgas.load(str(tmp_path / "r")).summary
    kw = dict(kw)
    if "species" not in kw or isinstance(kw["species"], str):
        kw["N"] = 300
    with roughgas.Sim(warmup=10, collisions=20, measure=True, **kw) as s:
        got = s.run()
    assert got["events"] > 0 and got["samples"] == 21
    for k in TIMING:
        assert got[k] >= 0
    same = {k: v for k, v in got.items() if k not in TIMING}
    assert same == {k: v for k, v in want.items() if k not in TIMING}
    assert "T_err" in got and got["T_err"] > 0


def test_summary_numbers():
    with roughgas.Sim(N=200, warmup=5, collisions=10, measure=True) as s:
        got = s.run()
    assert got["mu"] == math.inf and got["parameters"]["mu"] == math.inf
    assert got["theta_over_T_theory"] > 0
    with roughgas.Sim(N=200, mu=0.5, warmup=5, collisions=10,
                      measure=True) as s:
        got = s.run()
    assert got["mu"] == 0.5 and got["theta_over_T_theory"] is None


def test_progress_callback():
    seen = []
    with roughgas.Sim(N=300, warmup=200, collisions=40, measure=True) as s:
        s.run(progress=seen.append, every=0)
        assert s.progress() == (240.0, 240.0, True)
    assert len(seen) >= 3
    cpp = [p.cpp for p in seen]
    assert cpp == sorted(cpp) and cpp[-1] == 240 and seen[-1].total == 240
    assert seen[0].stage == "warm-up" and seen[-1].stage == "measure"
    assert seen[-1].events > 0


def test_text_bar_without_tqdm(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "tqdm", None)  # import tqdm fails
    with roughgas.Sim(N=200, warmup=5, collisions=10, measure=True) as s:
        s.run(progress=True, every=0)
    err = capsys.readouterr().err
    assert "100%" in err and "15/15 cpp" in err and err.endswith("\n")


def test_tqdm_bar(monkeypatch):
    made = []

    class Bar:
        def __init__(self, total, unit, desc):
            self.total, self.n, self.closed = total, 0, False
            made.append(self)

        def update(self, k):
            self.n += k

        def set_description(self, d):
            self.desc = d

        def close(self):
            self.closed = True

    mod = type(sys)("tqdm")
    mod.tqdm = Bar
    monkeypatch.setitem(sys.modules, "tqdm", mod)
    with roughgas.Sim(N=200, warmup=5, collisions=10, measure=True) as s:
        s.run(progress=True, every=0)
    assert len(made) == 1 and made[0].total == 15
    assert made[0].n == 15 and made[0].closed


def test_with_closes():
    with roughgas.Sim(N=200, measure=True) as s:
        assert s.progress()[1] == 1200
    with pytest.raises(ValueError, match="closed"):
        s.run()
    assert repr(s) == "<roughgas.Sim closed>"


@pytest.mark.parametrize("kw,msg", [
    (dict(species="a:0.5,b:0.4"), "the species' fractions add up to 0.9, not 1"),
    (dict(species="a:0.5:2,b:0.5"), "length unit"),
    (dict(species={"a": {"fraction": 1, "colour": 2}}), "unknown key 'colour'"),
    (dict(species={"a": {"fraction": 1, "distribution": "normal"}}),
     "distribution = normal: need uniform, lognormal or none"),
    (dict(poly="gauss:0.1"), "is not lognormal:WIDTH"),
    (dict(poly="lognormal:0.2", species="a:1"), "--poly is the distribution"),
    (dict(species="a:0.5,b:0.5", pairs={("a", "z"): {"e": 0.5}}),
     "is not a pair A-B of the species"),
    (dict(species="a:0.5,b:0.5", pairs={("a", "b"): {"kappa": 0.5}}),
     "a pair's keys are e, beta and mu"),
    (dict(pairs={("a", "b"): {"e": 0.5}}), "is not a pair A-B of the species"),
    (dict(species="a:1", **{"species_b": None}), None),
])
def test_errors(kw, msg):
    if msg is None:  # a registry name that is not one
        with pytest.raises(roughgas.ParamError, match="species_b|species-b"):
            roughgas.Sim(N=200, measure=True, **kw)
        return
    with pytest.raises(roughgas.ParamError) as e:
        roughgas.Sim(N=200, measure=True, **kw)
    assert msg in str(e.value) and e.value.status_name == "RG_ERR_PARAM"


def test_run_needs_a_measurement(tmp_path, binary):
    with roughgas.Sim(N=200, e=0.8, beta=0.1, seed=2, mu=0.2) as s:
        with pytest.raises(roughgas.ParamError, match="measures nothing"):
            s.run()
    # the bare engine with a measurement named runs
    with roughgas.Sim(N=200, collisions=10, sample_every=1) as s:
        assert s.run()["samples"] == 11
    # a roughgas run stopped half way, continued in process: its summary
    d = str(tmp_path / "r")
    subprocess.run([binary, "run", "--N", "200", "--warmup", "5",
                    "--collisions", "20", "--out", d, "--quiet"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    want = roughgas.load(d).summary
    with roughgas.Sim(N=200, warmup=5, collisions=20, measure=True) as s:
        s.step(20000)
        s.checkpoint(str(tmp_path / "half"))
    with roughgas.Sim.from_checkpoint(str(tmp_path / "half")) as s:
        got = s.run()
    assert {k: v for k, v in got.items() if k not in TIMING} == \
        {k: v for k, v in want.items() if k not in TIMING}


def test_collapse_is_a_state_error():
    # e = 0.1 in a dense box collapses within the warm-up
    with roughgas.Sim(N=300, phi=0.3, e=0.1, shear=0, rescale=0,
                      warmup=50, collisions=50, measure=True) as s:
        with pytest.raises(roughgas.StateError) as e:
            s.run()
    assert e.value.status_name == "RG_ERR_STATE" and str(e.value)
