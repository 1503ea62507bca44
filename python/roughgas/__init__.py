"""roughgas from Python: rough inelastic hard spheres by event-driven MD.

    import roughgas
    run = roughgas.load("runs/r1")        # a run directory as numpy arrays
    run.summary["theta_over_T"], run.timeseries["T"], run.vdf_C.pooled["P"]
    run.to_pandas().timeseries            # DataFrames, where pandas is installed

    sim = roughgas.Sim(N=2000, phi=0.05, e=0.9, beta=0.5, seed=3)
    sim.step(100000)                      # events, in this process
    r, v, w = sim.state()                 # (N, 3) arrays
    sim.observe()["theta"] / sim.observe()["T"]

    with roughgas.Sim(N=2000, species="a:0.5,b:0.5:2", measure=True) as s:
        summary = s.run(progress=True)    # warm-up and measurement in process

    roughgas.run(N=2000, collisions=200, out="r2")   # the program
    roughgas.sweep("grid", e=[0.9, 0.7], beta=[0, 0.5], collisions=100)

Needs numpy only (pandas for to_pandas and tqdm for a tqdm bar are
optional); Sim loads the shared library libroughgas.so.0 (ctypes).
See docs/python.md.
"""
from .errors import (CommandError, FormatError, LibIOError, MissingError,
                     NoMemoryError, ParamError, RoughgasError, StateError)
from .data import (Run, Table, load, load_analysis, parse_table,
                   read_checkpoint_header, read_table, read_xyz)
from .cli import program_path, run, sweep
from .h5md import read_trajectory

__all__ = ["Sim", "load", "load_analysis", "read_table", "parse_table",
           "read_xyz", "read_trajectory",
           "read_checkpoint_header", "run", "sweep", "Run", "Table",
           "RoughgasError", "ParamError", "StateError", "FormatError",
           "MissingError", "LibIOError", "NoMemoryError", "CommandError",
           "library_path", "program_path", "__version__"]


def __getattr__(name):
    # the shared library is loaded on first use of Sim, so that load() and
    # run() work without it
    if name in ("Sim", "__version__"):
        from .sim import Sim
        from . import _lib
        globals()["Sim"] = Sim
        globals()["__version__"] = _lib.VERSION
        return globals()[name]
    raise AttributeError("module 'roughgas' has no attribute %r" % name)


def library_path():
    """The shared library Sim uses (loading it)."""
    from . import _lib
    return _lib.path
