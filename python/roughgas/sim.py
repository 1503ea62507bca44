"""roughgas.Sim: the event-driven engine in this process, through the flat C
interface of libroughgas (src/lib/capi.h).

Arrays are numpy float64 of shape (N, 3): positions in public coordinates
(box centre at the origin, -L/2 <= x, y, z < L/2), velocities in the lab
frame (the mean flow shear * y along x included), spins. Every getter
returns a fresh copy. The same seed gives the same event stream as a C
program calling rgs_create and rgs_step: the same bits.
"""
import ctypes
import math
import os

import numpy as np

from . import _lib
from .errors import ParamError

_INT, _U64, _DOUBLE, _BOOL = range(4)  # the registry's types (params.h)
TRAJECTORY, MEASURE, SESSION, START = 1, 2, 4, 8  # its flags


def _registry():
    """The library's parameter registry (src/lib/run/params.h), one dict a
    row in its order: name, type ("int", "u64", "double", "bool"),
    default, min, max, unit, help, flags."""
    rows = []
    names = ("int", "u64", "double", "bool")
    for k in range(_lib.lib.rgapi_param_count()):
        name, unit, help_ = (ctypes.c_char_p() for _ in range(3))
        typ = ctypes.c_int()
        d, lo, hi = (ctypes.c_double() for _ in range(3))
        rng, flags = ctypes.c_uint(), ctypes.c_uint()
        _lib.lib.rgapi_param_info(k, ctypes.byref(name), ctypes.byref(typ),
                                  ctypes.byref(d), ctypes.byref(lo),
                                  ctypes.byref(hi), ctypes.byref(rng),
                                  ctypes.byref(flags), ctypes.byref(unit),
                                  ctypes.byref(help_))
        rows.append({"name": name.value.decode(), "type": names[typ.value],
                     "default": d.value, "min": lo.value, "max": hi.value,
                     "unit": unit.value.decode(), "help": help_.value.decode(),
                     "flags": flags.value})
    return tuple(rows)


PARAMETERS = _registry()
_BY_NAME = {p["name"]: p for p in PARAMETERS}


def _text(value):
    """A parameter's value as the library reads it ("inf" for infinity,
    None for "same": a wall's law taken from the particles'; a name such
    as "flat" for a named value)."""
    if value is None:
        return "same"
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    x = float(value)
    return "inf" if x == math.inf else repr(x)


def _as_state(a, N, what):
    a = np.ascontiguousarray(a, dtype=np.float64)
    if a.shape != (N, 3):
        raise ParamError("%s: need an array of shape (%d, 3), not %s"
                         % (what, N, a.shape))
    return a


def _dp(a):
    return a.ctypes.data_as(_lib.DP)


def _species_items(species, poly, pairs=None):
    """(name, text) pairs of a mixture or a polydisperse gas as the C API
    reads them (capi.h, rgapi_create_params): species as the text of
    roughgas run --species, as a dict of species (name -> dict of their
    keys: fraction or count, diameter, mass, kappa, distribution, width,
    min, max, mass_law), or a list of such dicts each with its "name";
    poly as the text of --poly; pairs a dict (A, B) -> dict of the pair's
    law (e, beta, mu)."""
    items = []
    for (a, b), law in (pairs or {}).items():
        for key, value in law.items():
            items.append(("pair.%s-%s.%s" % (a, b, key), _text(value)))
    if isinstance(species, str):
        items.append(("species", species))
    elif species is not None:
        if isinstance(species, dict):
            rows = [dict(keys, name=name) for name, keys in species.items()]
        else:
            rows = [dict(row) for row in species]
        for row in rows:
            if "name" not in row:
                raise ParamError("species: each species needs a name, not %r"
                                 % (row,))
            name = str(row.pop("name"))
            if not row:
                raise ParamError("species '%s': no fraction (or count) given"
                                 % name)
            for key, value in row.items():
                items.append(("species.%s.%s" % (name, key), _text(value)))
    if poly is not None:
        items.append(("poly", str(poly)))
    return items


class Progress(tuple):
    """What Sim.run hands its progress callback: collisions per particle so
    far (cpp) of the run's total (warm-up and measurement), the stage
    ("warm-up" or "measure"), the events processed and the seconds since
    run() began."""
    __slots__ = ()
    _fields = ("cpp", "total", "stage", "events", "seconds")

    def __new__(cls, cpp, total, stage, events, seconds):
        return tuple.__new__(cls, (cpp, total, stage, events, seconds))

    cpp = property(lambda self: self[0])
    total = property(lambda self: self[1])
    stage = property(lambda self: self[2])
    events = property(lambda self: self[3])
    seconds = property(lambda self: self[4])

    def __repr__(self):
        return ("Progress(cpp=%g, total=%g, stage=%r, events=%d, seconds=%.3g)"
                % self)


class Sim:
    """N rough inelastic hard spheres (d = m = 1) in a cubic box, sheared by
    Lees-Edwards boundaries (shear > 0) or freely cooling (shear = 0).

    Sim(N=8000, phi=0.01, e=0.9, beta=0, kappa=0.4, shear=1, T0=1, seed=1,
    cell=0, tc=0) is a random initial state from the seed (the defaults of
    roughgas run); any other parameter of the library's registry
    (PARAMETERS) as a keyword too, e.g. mu=0.3, theta0=0.5, walls="flat"
    ('_' for '-'). species= a mixture (the text of roughgas run --species,
    "small:0.5,big:0.5:2", or a dict name -> {fraction, diameter, mass,
    kappa, distribution, width, min, max, mass_law}); poly= the one
    species' size distribution (the text of --poly, "lognormal:0.2");
    pairs= each pair's own law, {("small", "big"): {"e": 0.7, "mu": 0.2}}
    (the [pair A B] sections; the others take e, beta and mu).

    measure=False: the bare engine (no warm-up, no rescaling, nothing
    measured unless warmup, collisions, sample_every or rescale are named),
    for step() and advance_to(). measure=True: a run as roughgas run makes
    it, with its defaults for what is not named (warm-up 200, 1000
    collisions per particle, a sample every one); run() goes through it and
    returns summary.json's averages with their errors. Bad values raise
    ParamError with the library's message. `with Sim(...) as s:` closes it.
    """

    def __init__(self, N=None, phi=0.01, e=0.9, beta=0.0, kappa=0.4,
                 shear=1.0, T0=1.0, seed=1, cell=0.0, tc=0.0, species=None,
                 poly=None, pairs=None, measure=False, _handle=None,
                 **params):
        self._h = None
        if _handle is not None:
            self._h = _handle
            return
        if (params or measure or species is not None or poly is not None
                or pairs):
            # any other parameter of the registry (mu=0.3, theta0=0.5;
            # '_' for '-' in a name: sample_every)
            given = dict(N=N, phi=phi, e=e, beta=beta, kappa=kappa,
                         shear=shear, T0=T0, seed=seed, cell=cell, tc=tc)
            if N is None:  # the default, or the species' counts
                del given["N"]
            for k, v in params.items():
                given[k if k in _BY_NAME else k.replace("_", "-")] = v
            items = [(k, _text(v)) for k, v in given.items()]
            items += _species_items(species, poly, pairs)
            names = (ctypes.c_char_p * len(items))(
                *(k.encode() for k, _ in items))
            vals = (ctypes.c_char_p * len(items))(
                *(v.encode() for _, v in items))
            h = ctypes.c_void_p()
            create = (_lib.lib.rgapi_create_run if measure
                      else _lib.lib.rgapi_create_params)
            _lib.call(create, len(items), names, vals, ctypes.byref(h))
            self._h = h
            return
        if N is None:
            N = 8000
        if not isinstance(N, (int, np.integer)) or isinstance(N, bool):
            raise ParamError("N must be an integer, not %r" % (N,))
        if not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**64:
            raise ParamError("seed must be an integer 0..2^64-1, not %r"
                             % (seed,))
        if not -2**31 <= N < 2**31:
            raise ParamError("N = %d is out of range" % N)
        h = ctypes.c_void_p()
        _lib.call(_lib.lib.rgapi_create, int(N), float(phi), float(e),
                  float(beta), float(kappa), float(shear), float(T0),
                  int(seed), float(cell), float(tc), ctypes.byref(h))
        self._h = h

    @classmethod
    def from_arrays(cls, r, v, w, phi=None, L=None, e=0.9, beta=0.0,
                    kappa=0.4, shear=1.0, T0=1.0, cell=0.0, tc=0.0,
                    shear_offset=0.0):
        """A simulation from a given state: positions r, lab velocities v and
        spins w, (N, 3) each; the box from phi or its side L;
        shear_offset the Lees-Edwards offset at time 0 (a sheared run's
        final.xyz has it; 0 without shear)."""
        r = np.asarray(r)
        if r.ndim != 2 or r.shape[1] != 3:
            raise ParamError("positions: need an array of shape (N, 3), not %s"
                             % (r.shape,))
        N = r.shape[0]
        if (phi is None) == (L is None):
            raise ParamError("give either phi or the box side L")
        if phi is None:
            phi = N * math.pi / 6.0 / float(L) ** 3
        r = _as_state(r, N, "positions")
        v = _as_state(v, N, "velocities")
        w = _as_state(w, N, "spins")
        h = ctypes.c_void_p()
        _lib.call(_lib.lib.rgapi_create_state, int(N), float(phi), float(e),
                  float(beta), float(kappa), float(shear), float(T0),
                  float(cell), float(tc), float(shear_offset), _dp(r), _dp(v),
                  _dp(w), ctypes.byref(h))
        return cls(_handle=h)

    @classmethod
    def from_config(cls, config, e=None, beta=None, kappa=None, shear=None,
                    **kw):
        """A simulation from a configuration of roughgas.read_xyz (a run's
        final.xyz or a snapshot): its box, time offset and, unless given,
        its e, beta, kappa and shear."""
        p = config["properties"]

        def pick(given, key, default):
            if given is not None:
                return given
            return float(p[key]) if key in p else default
        return cls.from_arrays(
            config["positions"], config["velocities"], config["spins"],
            L=config["L"], e=pick(e, "e", 0.9), beta=pick(beta, "beta", 0.0),
            kappa=pick(kappa, "kappa", 0.4), shear=pick(shear, "shear", 0.0),
            shear_offset=config.get("shear_offset", 0.0), **kw)

    @classmethod
    def from_checkpoint(cls, path):
        """Read a checkpoint: a file, or a run directory (its .checkpoint).
        A `roughgas run` checkpoint continues that run up to its end."""
        path = os.fspath(path)
        if os.path.isdir(path):
            path = os.path.join(path, ".checkpoint")
        h = ctypes.c_void_p()
        _lib.call(_lib.lib.rgapi_checkpoint_read, path.encode(),
                  ctypes.byref(h))
        return cls(_handle=h)

    def checkpoint(self, directory):
        """Write directory/.checkpoint atomically (the directory is created
        if missing) and return its path."""
        directory = os.fspath(directory)
        os.makedirs(directory, exist_ok=True)
        _lib.call(_lib.lib.rgapi_checkpoint_write, self._handle(),
                  directory.encode())
        return os.path.join(directory, ".checkpoint")

    # ------------------------------------------------------------------
    def _handle(self):
        if self._h is None:
            raise ValueError("the simulation is closed")
        return self._h

    def close(self):
        if getattr(self, "_h", None) is not None:
            _lib.lib.rgapi_destroy(self._h)
            self._h = None

    def __del__(self):
        try:
            self.close()
        except Exception:  # at interpreter exit the module may be gone
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        if getattr(self, "_h", None) is None:
            return "<roughgas.Sim closed>"
        p = self.params
        return ("<roughgas.Sim N=%d phi=%g e=%g beta=%g shear=%g t=%.6g "
                "events=%d>" % (p["N"], p["phi"], p["e"], p["beta"],
                                p["shear"], self.time, self.events))

    # ------------------------------------------------------------------
    def progress(self):
        """(collisions per particle so far, the run's total, done)."""
        cpp, total, done = ctypes.c_double(), ctypes.c_double(), ctypes.c_int()
        _lib.lib.rgapi_progress(self._handle(), ctypes.byref(cpp),
                                ctypes.byref(total), ctypes.byref(done))
        return cpp.value, total.value, bool(done.value)

    def run(self, progress=None, every=0.5):
        """Go through the run's warm-up and measurement to its end, in this
        process, and return summary() (with wall_seconds and cpu_seconds
        of this call). progress: None (quiet); True, a bar on stderr (tqdm's
        when tqdm is installed, else a line of text); or a callable given a
        Progress (cpp, total, stage, events, seconds) at most every `every`
        seconds of wall time and once at the end. A Sim made with
        measure=False runs only when collisions and sample_every were
        named (else it would measure for 1e9 collisions per particle); a
        run's checkpoint read back (from_checkpoint) runs to its end. A failure (inelastic
        collapse, a non-finite value) raises StateError with the library's
        message; the samples before it stay for summary()."""
        import time
        h = self._handle()
        if self.params["collisions"] >= 1e9:  # capi.c's quiet_config
            raise ParamError("run: this Sim measures nothing (give "
                             "measure=True, or collisions= and "
                             "sample_every=, to Sim)")
        report = _reporter(progress)
        wall0, cpu0 = time.perf_counter(), time.process_time()
        last = -math.inf
        chunk = 1 << 16
        try:
            while True:
                st = _lib.call(_lib.lib.rgapi_step, h, chunk)
                now = time.perf_counter()
                if report and (st == 1 or now - last >= every):
                    last = now
                    cpp, total, _ = self.progress()
                    warm = self.params["warmup"]
                    report(Progress(cpp, total,
                                    "warm-up" if cpp < warm else "measure",
                                    self.events, now - wall0))
                if st == 1:
                    break
        finally:
            if report:
                report(None)
        self._seconds = (time.perf_counter() - wall0,
                         time.process_time() - cpu0)
        return self.summary()

    def summary(self):
        """summary.json of the run so far as roughgas run writes it, as a
        dict: the averages of the measured samples with their errors (T,
        T_err, theta, theta_over_T, Lambda, P_xy, ..., the species and
        size classes of a mixture or a polydisperse gas), the state and
        the parameters; "inf" as float('inf'), JSON's null as None."""
        import json
        from .data import numbers
        wall, cpu = getattr(self, "_seconds", (0.0, 0.0))
        need = ctypes.c_size_t()
        _lib.call(_lib.lib.rgapi_summary, self._handle(), wall, cpu, None, 0,
                  ctypes.byref(need))
        buf = ctypes.create_string_buffer(need.value)
        _lib.call(_lib.lib.rgapi_summary, self._handle(), wall, cpu, buf,
                  need.value, ctypes.byref(need))
        return numbers(json.loads(buf.value.decode()))

    # ------------------------------------------------------------------
    def step(self, n=1):
        """Process n events; returns how many were processed (fewer than n
        only when no event is left). A failure (a non-finite value,
        inelastic collapse) raises StateError and stops the simulation."""
        if not isinstance(n, (int, np.integer)) or n < 0 or n >= 2**64:
            raise ParamError("step: n must be an integer >= 0, not %r" % (n,))
        before = self.events
        _lib.call(_lib.lib.rgapi_step, self._handle(), int(n))
        return self.events - before

    def advance_to(self, t):
        """Process every event up to time t and view the gas at exactly t
        (free flight since the last event). Returns the events processed."""
        before = self.events
        _lib.call(_lib.lib.rgapi_advance_to, self._handle(), float(t))
        return self.events - before

    def run_for(self, dt):
        """advance_to(time + dt)."""
        return self.advance_to(self.time + float(dt))

    def _state(self, which):
        N = self.N
        out = [None, None, None]
        ptr = [None, None, None]
        for k in which:
            out[k] = np.empty((N, 3))
            ptr[k] = _dp(out[k])
        _lib.lib.rgapi_state(self._handle(), *ptr)
        return out

    @property
    def positions(self):
        return self._state((0,))[0]

    @property
    def velocities(self):
        return self._state((1,))[1]

    @property
    def spins(self):
        return self._state((2,))[2]

    def state(self):
        """(positions, velocities, spins) at the current time."""
        return tuple(self._state((0, 1, 2)))

    def peculiar_velocities(self):
        """C = v - shear y x_hat, against the imposed flow."""
        r, v, _ = self._state((0, 1))[:3]
        v[:, 0] -= self.params["shear"] * r[:, 1]
        return v

    def observe(self):
        """Instantaneous observables (src/lib/observe.h): T = <C.C>/3,
        theta = (I/m) <Omega.Omega>/3, T_xx, T_yy, T_zz, T_xy, Lambda =
        <cos^2 Psi>, energy per particle."""
        out = (ctypes.c_double * 8)()
        _lib.lib.rgapi_observe(self._handle(), out)
        keys = ("T", "theta", "T_xx", "T_yy", "T_zz", "T_xy", "Lambda",
                "energy_per_particle")
        return dict(zip(keys, list(out)))

    def hash(self):
        """FNV-1a 64 of the engine's state at its last event (positions,
        velocities, spins, time): equal hashes, the same event stream."""
        return int(_lib.lib.rgapi_hash(self._handle()))

    def check(self):
        """Raise StateError unless every invariant of the engine holds."""
        msg = ctypes.create_string_buffer(512)
        if _lib.lib.rgapi_check(self._handle(), msg, ctypes.sizeof(msg)):
            from .errors import StateError
            raise StateError(msg.value.decode(), 4, "RG_ERR_STATE")

    # ------------------------------------------------------------------
    @property
    def params(self):
        """Every parameter of the registry (PARAMETERS) by name: int for
        integers and switches, float else (mu inf: math.inf; None for a
        wall law's "same", the particles' value)."""
        buf = ctypes.create_string_buffer(64)
        d = {}
        for p in PARAMETERS:
            _lib.call(_lib.lib.rgapi_get_param, self._handle(),
                      p["name"].encode(), buf, ctypes.sizeof(buf))
            v = buf.value.decode()
            if v == "same":
                d[p["name"]] = None
            else:
                d[p["name"]] = float(v) if p["type"] == "double" else int(v)
        return d

    @property
    def N(self):
        return int(_lib.lib.rgapi_N(self._handle()))

    @property
    def L(self):
        return float(_lib.lib.rgapi_L(self._handle()))

    @property
    def time(self):
        """The time the gas is viewed at."""
        return float(_lib.lib.rgapi_time(self._handle()))

    @property
    def event_time(self):
        """The time of the last event processed."""
        return float(_lib.lib.rgapi_event_time(self._handle()))

    @property
    def next_time(self):
        """The time of the next event (inf when none is left)."""
        return float(_lib.lib.rgapi_next_time(self._handle()))

    @property
    def shear_offset(self):
        """The Lees-Edwards offset delta in [0, L) at the current time."""
        return float(_lib.lib.rgapi_shear_offset(self._handle()))

    @property
    def events(self):
        return int(_lib.lib.rgapi_events(self._handle()))

    @property
    def collisions(self):
        """Binary collisions so far (collisions per particle: 2 C / N)."""
        return int(_lib.lib.rgapi_collisions(self._handle()))


def _reporter(progress):
    """A function of a Progress (None: the end) from run()'s progress
    argument."""
    if progress is None or progress is False:
        return None
    if callable(progress):
        def call(p):
            if p is not None:
                progress(p)
        return call
    if progress is not True:
        raise ParamError("progress: None, True or a callable, not %r"
                         % (progress,))
    try:
        from tqdm import tqdm
    except ImportError:
        return _TextBar()
    bar = {}

    def tq(p):
        if p is None:
            if bar:
                bar["b"].close()
            return
        if not bar:
            bar["b"] = tqdm(total=p.total, unit="cpp", desc="roughgas")
        b = bar["b"]
        b.set_description("roughgas " + p.stage)
        b.update(min(p.cpp, p.total) - b.n)
    return tq


class _TextBar:
    """A plain progress line on stderr, redrawn in place: the bar, the
    collisions per particle, the stage and the seconds so far."""

    def __init__(self, width=30):
        import sys
        self.f = sys.stderr
        self.width = width
        self.drawn = False

    def __call__(self, p):
        if p is None:
            if self.drawn:
                self.f.write("\n")
                self.f.flush()
            return
        frac = min(1.0, p.cpp / p.total) if p.total > 0 else 1.0
        k = int(round(frac * self.width))
        line = "[%s%s] %3d%% %.6g/%.6g cpp %s %.1f s" % (
            "#" * k, " " * (self.width - k), int(100 * frac), p.cpp, p.total,
            p.stage, p.seconds)
        # blanks over what a longer line before left
        self.f.write("\r" + line.ljust(getattr(self, "n", 0)))
        self.n = len(line)
        self.f.flush()
        self.drawn = True
