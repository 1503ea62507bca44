"""roughgas.run() and roughgas.sweep(): the roughgas program from Python.

The program: $ROUGHGAS_BIN, else the BINDIR that `make install` wrote into
_config.py, else the copy a pip install bundled (_bundled/bin), else
build/roughgas of the source tree this package sits in, else roughgas on
PATH. Options are the program's (roughgas run --help),
written with underscores for dashes: sample_every=2 is --sample-every 2.
"""
import os
import shutil
import subprocess
import tempfile

import numpy as np

from .data import Run, load, parse_table
from .errors import CommandError, ParamError

_HERE = os.path.dirname(os.path.abspath(__file__))


def program_path():
    """The roughgas program these functions run."""
    env = os.environ.get("ROUGHGAS_BIN")
    if env:
        return env
    try:
        from . import _config
        p = os.path.join(_config.BINDIR, "roughgas")
        if os.path.exists(p):
            return p
    except ImportError:
        pass
    p = os.path.join(_HERE, "_bundled", "bin", "roughgas")
    if os.path.exists(p):
        return p
    p = os.path.normpath(os.path.join(_HERE, "..", "..", "build", "roughgas"))
    if os.path.exists(p):
        return p
    p = shutil.which("roughgas")
    if p:
        return p
    raise CommandError("roughgas: the program is not found (set ROUGHGAS_BIN "
                       "or install it with make install)", 127, "")


def _value(v):
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _flags(options, lists=False):
    argv = []
    for k, v in options.items():
        if v is None:
            continue
        flag = "--" + k.replace("_", "-")
        if lists and isinstance(v, (list, tuple, np.ndarray)):
            if len(v) == 0:
                raise ParamError("%s: an empty list of values" % flag)
            v = ",".join(_value(x) for x in v)
        else:
            v = _value(v)
        argv += [flag, v]
    return argv


def _call(argv, capture_stdout=False):
    p = subprocess.run(argv, stdout=subprocess.PIPE if capture_stdout else
                       subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        err = p.stderr.strip()
        last = [ln for ln in err.split("\n") if ln.startswith("roughgas:")]
        msg = last[-1] if last else (err.split("\n")[-1] if err else
                                     "%s exited with status %d"
                                     % (argv[1], p.returncode))
        if p.returncode == 2:
            raise ParamError(msg)
        raise CommandError(msg, p.returncode, p.stderr)
    return p


def run(out=None, config=None, load_result=True, quiet=True, **options):
    """roughgas run with these options (N=2000, e=0.7, collisions=500, ...)
    into out. Returns roughgas.load of the run directory, or its path with
    load_result=False. Without out the run goes to a temporary directory
    that is removed once its files are loaded (or when the run fails), so
    nothing is left behind; out is then required with load_result=False.
    Bad options raise ParamError with the program's message, a failed run
    CommandError."""
    tmp = None
    if out is None:
        if not load_result:
            raise ParamError("roughgas.run: load_result=False needs out= "
                             "(a temporary run would be removed at once)")
        tmp = tempfile.mkdtemp(prefix="roughgas-")
        out = os.path.join(tmp, "run")
    out = os.fspath(out)
    argv = [program_path(), "run"]
    if config is not None:
        argv.append(os.fspath(config))
    argv += _flags(options) + ["--out", out]
    if quiet:
        argv += ["--quiet"]
    try:
        _call(argv)
        if not load_result:
            return out
        result = load(out)
        if tmp is not None:
            result["path"] = None  # its directory is gone with the return
        return result
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)


def sweep(out, table=None, config=None, jobs=None, shard=None, quiet=True,
          **options):
    """roughgas sweep: options with a list of values span the grid
    (e=[0.9, 0.7], beta=[0, 0.5]), the others go to every point. Returns
    {"path", "table": the collect table (one row per point), "points": the
    point directories}; load a point with roughgas.load."""
    out = os.fspath(out)
    argv = [program_path(), "sweep"]
    if config is not None:
        argv.append(os.fspath(config))
    argv += _flags(options, lists=True) + ["--out", out]
    if table is not None:
        argv += ["--table", os.fspath(table)]
    if jobs is not None:
        argv += ["--jobs", str(jobs)]
    if shard is not None:
        argv += ["--shard", shard if isinstance(shard, str) else
                 "%d/%d" % tuple(shard)]
    if quiet:
        argv += ["--quiet"]
    _call(argv)
    p = _call([program_path(), "collect", out], capture_stdout=True)
    t = parse_table(p.stdout)
    points = [os.path.join(out, str(n)) for n in t.get("point", [])]
    return Run(path=out, table=t, points=points)
