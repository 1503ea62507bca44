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


class Sim:
    """N rough inelastic hard spheres (d = m = 1) in a cubic box, sheared by
    Lees-Edwards boundaries (shear > 0) or freely cooling (shear = 0).

    Sim(N=8000, phi=0.01, e=0.9, beta=0, kappa=0.4, shear=1, T0=1, seed=1,
    cell=0, tc=0) is a random initial state from the seed (the defaults of
    roughgas run); any other parameter of the library's registry
    (PARAMETERS) as a keyword too, e.g. mu=0.3 or theta0=0.5 ('_' for '-').
    Bad values raise ParamError with the library's message.
    """

    def __init__(self, N=8000, phi=0.01, e=0.9, beta=0.0, kappa=0.4,
                 shear=1.0, T0=1.0, seed=1, cell=0.0, tc=0.0, _handle=None,
                 **params):
        self._h = None
        if _handle is not None:
            self._h = _handle
            return
        if params:
            # any other parameter of the registry (mu=0.3, theta0=0.5;
            # '_' for '-' in a name: sample_every)
            given = dict(N=N, phi=phi, e=e, beta=beta, kappa=kappa,
                         shear=shear, T0=T0, seed=seed, cell=cell, tc=tc)
            for k, v in params.items():
                given[k if k in _BY_NAME else k.replace("_", "-")] = v
            names = (ctypes.c_char_p * len(given))(
                *(k.encode() for k in given))
            vals = (ctypes.c_char_p * len(given))(
                *(_text(v).encode() for v in given.values()))
            h = ctypes.c_void_p()
            _lib.call(_lib.lib.rgapi_create_params, len(given), names, vals,
                      ctypes.byref(h))
            self._h = h
            return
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
        if self._h is None:
            return "<roughgas.Sim closed>"
        p = self.params
        return ("<roughgas.Sim N=%d phi=%g e=%g beta=%g shear=%g t=%.6g "
                "events=%d>" % (p["N"], p["phi"], p["e"], p["beta"],
                                p["shear"], self.time, self.events))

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
