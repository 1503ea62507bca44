"""roughgas.Sim: the engine in process. The same seed gives the same bits
as a C program on the engine (rgs_create, rgs_step); stepping to a time,
arrays in and out, checkpoints, and the library's errors as exceptions."""
import os
import subprocess

import numpy as np
import pytest

import roughgas

# a C program on the engine itself (sim.h), not the flat interface: the hash
# of the state after K events, as rgapi_hash computes it
STREAM_C = r"""
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include "checkpoint.h"
#include "sim.h"
int main(int argc, char **argv)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = atoi(argv[1]);
    p.phi = atof(argv[2]);
    p.e = atof(argv[3]);
    p.beta = atof(argv[4]);
    p.shear = atof(argv[5]);
    p.seed = strtoull(argv[6], NULL, 10);
    long K = atol(argv[7]);
    char err[256];
    rg_sim *s;
    if (rgs_create(&p, &s, err, sizeof err) != RG_OK) return 1;
    for (long k = 0; k < K; k++)
        if (rgs_step(s, NULL) != RG_OK) return 1;
    size_t n = (size_t)p.N * sizeof(rg_vec3);
    rg_vec3 *r = malloc(n), *v = malloc(n), *w = malloc(n);
    rgs_state(s, r, v, w);
    double t = rgs_time(s);
    uint64_t h = rgck_fnv1a(r, n, RGCK_FNV_OFFSET);
    h = rgck_fnv1a(v, n, h);
    h = rgck_fnv1a(w, n, h);
    h = rgck_fnv1a(&t, sizeof t, h);
    printf("%" PRIu64 " %" PRIu64 "\n", h, rgs_collisions(s));
    return 0;
}
"""


@pytest.fixture(scope="module")
def stream_c(tmp_path_factory, root):
    d = tmp_path_factory.mktemp("stream")
    src = d / "stream.c"
    src.write_text(STREAM_C)
    exe = str(d / "stream")
    subprocess.run(["gcc", "-std=c11", "-O2", "-ffp-contract=off",
                    "-fno-math-errno"] + ["-I" + os.path.join(root, "src", "lib", layer)
                   for layer in ("base", "engine", "analysis", "io", "run")] + [
                    str(src), os.path.join(root, "build", "libroughgas.a"),
                    "-lm", "-o", exe], check=True)
    return exe


@pytest.mark.parametrize("N,phi,e,beta,shear,seed,K", [
    (500, 0.1, 0.9, 0.0, 1.0, 7, 50000),      # sheared, Lees-Edwards
    (400, 0.05, 0.7, 0.5, 0.0, 11, 30000),    # free cooling, rough
    (300, 0.3, 0.99, -0.5, 2.0, 2**63 + 5, 20000),  # dense (SIMD scan)
])
def test_same_stream_as_c(stream_c, N, phi, e, beta, shear, seed, K):
    out = subprocess.run([stream_c, str(N), repr(phi), repr(e), repr(beta),
                          repr(shear), str(seed), str(K)], check=True,
                         stdout=subprocess.PIPE, text=True).stdout.split()
    s = roughgas.Sim(N=N, phi=phi, e=e, beta=beta, shear=shear, seed=seed)
    assert s.step(K) == K
    assert s.events == K
    assert s.collisions == int(out[1])
    assert s.hash() == int(out[0])


def test_seed_decides():
    a = roughgas.Sim(N=300, phi=0.05, seed=1)
    b = roughgas.Sim(N=300, phi=0.05, seed=1)
    c = roughgas.Sim(N=300, phi=0.05, seed=2)
    for s in (a, b, c):
        s.step(5000)
    assert a.hash() == b.hash() != c.hash()
    np.testing.assert_array_equal(a.positions, b.positions)


def test_state_arrays():
    s = roughgas.Sim(N=300, phi=0.05, shear=1.0, seed=4)
    s.step(3000)
    r, v, w = s.state()
    assert r.shape == v.shape == w.shape == (300, 3)
    assert r.dtype == np.float64
    assert np.all(np.abs(r) <= s.L / 2)
    np.testing.assert_array_equal(r, s.positions)
    np.testing.assert_array_equal(v, s.velocities)
    np.testing.assert_array_equal(w, s.spins)
    # observe() is observe.h on the same arrays: T = <C.C>/3
    C = s.peculiar_velocities()
    C -= C.mean(axis=0)
    o = s.observe()
    assert o["T"] == pytest.approx((C * C).sum(axis=1).mean() / 3, rel=1e-9)
    Om = w - w.mean(axis=0)
    assert o["theta"] == pytest.approx(0.1 * (Om * Om).sum(axis=1).mean() / 3,
                                       rel=1e-9)  # I/m = kappa/4 = 0.1


def test_advance_to_time():
    s = roughgas.Sim(N=300, phi=0.05, shear=1.0, seed=5)
    ref = roughgas.Sim(N=300, phi=0.05, shear=1.0, seed=5)
    s.step(2000)
    t = s.event_time + 0.3 * (s.next_time - s.event_time)  # between events
    r0, v0, _ = s.state()
    assert s.advance_to(t) == 0
    assert s.time == t
    np.testing.assert_allclose(s.positions, r0 + (t - s.event_time) * v0,
                               rtol=0, atol=1e-12)
    n = s.advance_to(t + 1.0)
    assert n > 0 and s.time == t + 1.0
    assert s.event_time <= s.time < s.next_time
    # looking ahead changes nothing: the same stream as plain steps
    ref.step(s.events)
    assert ref.hash() == s.hash()
    s.check()


def test_from_arrays_and_config(run_dir):
    a = roughgas.Sim(N=300, phi=0.05, shear=0.0, seed=9)
    r, v, w = a.state()
    b = roughgas.Sim.from_arrays(r, v, w, phi=0.05, shear=0.0)
    np.testing.assert_array_equal(b.positions, r)
    np.testing.assert_array_equal(b.velocities, v)
    assert b.L == pytest.approx(a.L, rel=1e-15)
    b.step(2000)
    b.check()
    cfg = roughgas.read_xyz(os.path.join(run_dir, "final.xyz"))
    c = roughgas.Sim.from_config(cfg)
    assert c.N == 500 and c.params["shear"] == 1.0
    assert c.shear_offset == pytest.approx(cfg["shear_offset"])
    # the box is re-made from its side: the same positions to round-off
    np.testing.assert_allclose(c.positions, cfg["positions"], rtol=0,
                               atol=1e-12)
    c.step(5000)
    c.check()


def test_checkpoint_round_trip(tmp_path):
    a = roughgas.Sim(N=400, phi=0.08, e=0.8, beta=0.3, shear=1.0, seed=21)
    a.step(7000)
    path = a.checkpoint(tmp_path / "ck")
    assert os.path.basename(path) == ".checkpoint"
    b = roughgas.Sim.from_checkpoint(tmp_path / "ck")
    assert b.params == a.params and b.events == a.events
    assert b.hash() == a.hash()
    a.step(7000)
    b.step(7000)
    assert b.hash() == a.hash()  # the future is bit-identical


def test_reads_a_run_checkpoint(run_dir):
    s = roughgas.Sim.from_checkpoint(run_dir)
    assert s.N == 500
    assert s.step(10) == 0  # the run is complete


def test_errors_carry_the_library_message(tmp_path):
    with pytest.raises(roughgas.ParamError, match=r"phi = 0\.9 is out of range") as ei:
        roughgas.Sim(N=500, phi=0.9)
    assert ei.value.status_name == "RG_ERR_PARAM"
    assert isinstance(ei.value, ValueError)
    with pytest.raises(roughgas.ParamError, match="e = 1.5"):
        roughgas.Sim(N=100, e=1.5)
    with pytest.raises(roughgas.ParamError, match="N"):
        roughgas.Sim(N=1)
    s = roughgas.Sim(N=100, phi=0.05)
    s.step(100)
    with pytest.raises(roughgas.ParamError, match="out of range"):
        s.advance_to(s.time - 1.0)
    with pytest.raises(roughgas.MissingError) as ei:
        roughgas.Sim.from_checkpoint(tmp_path / "nothing")
    assert isinstance(ei.value, FileNotFoundError)
    assert str(tmp_path / "nothing") in str(ei.value)
    bad = tmp_path / "bad.ck"
    bad.write_bytes(b"RGCKPT\n\032" + b"\0" * 100)
    with pytest.raises(roughgas.FormatError, match="bad.ck"):
        roughgas.Sim.from_checkpoint(bad)
    r = np.zeros((10, 3))  # all at one point: overlapping
    with pytest.raises(roughgas.RoughgasError, match="overlap"):
        roughgas.Sim.from_arrays(r, r, r, phi=0.01, shear=0.0)
    with pytest.raises(roughgas.ParamError, match="shape"):
        roughgas.Sim.from_arrays(np.zeros((10, 3)), np.zeros((9, 3)),
                                 np.zeros((10, 3)), phi=0.01)
    s.close()
    with pytest.raises(ValueError, match="closed"):
        s.step(1)


def test_registry_parameters():
    from roughgas import sim
    names = [p["name"] for p in sim.PARAMETERS]
    # the registry of the library, in the order of roughgas run --help
    assert names[:8] == ["N", "phi", "e", "beta", "mu", "kappa", "shear",
                         "seed"]
    assert {"tc", "theta0", "cell"} <= set(names)
    tc = next(p for p in sim.PARAMETERS if p["name"] == "tc")
    assert tc["type"] == "double" and tc["flags"] & sim.TRAJECTORY
    # a keyword of the registry makes the same stream as the positional one
    a = roughgas.Sim(N=200, phi=0.05, seed=3, tc=0.25)
    b = roughgas.Sim(N=200, phi=0.05, seed=3, tc=0.25, mu=float("inf"))
    a.step(2000)
    b.step(2000)
    assert a.hash() == b.hash()
    c = roughgas.Sim(N=200, phi=0.05, seed=3, mu=0.3, theta0=0.5)
    assert c.params["mu"] == 0.3 and c.params["theta0"] == 0.5
    assert a.params["tc"] == 0.25 and set(a.params) == set(names)
    with pytest.raises(roughgas.ParamError, match="unknown parameter"):
        roughgas.Sim(N=200, magnetic_field=1.0)


def test_walls_and_gravity():
    # a walled column from registry names: the kinds by name, the wall's
    # law "same" as None, and its floor between -L/2 and the ceiling
    s = roughgas.Sim(N=300, phi=0.05, shear=0.0, e=1.0, beta=-1.0,
                     walls="flat", gravity=0.5, seed=4)
    assert s.params["walls"] == 1 and s.params["gravity"] == 0.5
    assert s.params["wall-e"] is None
    s.step(20000)
    r, v, w = s.state()
    L = s.L
    assert (r[:, 1] >= -0.5 * L + 0.5 - 1e-9).all()
    assert (r[:, 1] <= 0.5 * L - 1.5 + 1e-9).all()
    with pytest.raises(roughgas.ParamError, match="gravity needs walls"):
        roughgas.Sim(N=200, shear=0.0, gravity=1.0)
