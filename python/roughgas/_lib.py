"""The shared library libroughgas through ctypes: where it is, and the flat
interface of src/lib/capi.h (prefix rgapi_) with its argument types.

Found, in this order: $ROUGHGAS_LIB (a path to the .so), the LIBDIR that
`make install` wrote into _config.py, the copy a pip install bundled
(_bundled/lib), the build/ directory of the source tree this package sits
in (python/roughgas -> build/), the system's loader.
"""
import ctypes
import os

from .errors import raise_status

SONAME = "libroughgas.so.0"
_HERE = os.path.dirname(os.path.abspath(__file__))


def _candidates():
    env = os.environ.get("ROUGHGAS_LIB")
    if env:
        yield env
        return
    try:
        from . import _config  # written by make install
        yield os.path.join(_config.LIBDIR, SONAME)
    except ImportError:
        pass
    bundled = os.path.join(_HERE, "_bundled", "lib", SONAME)
    if os.path.exists(bundled):
        yield bundled
    yield os.path.join(_HERE, "..", "..", "build", SONAME)
    yield SONAME


def _load():
    tried = []
    for path in _candidates():
        if os.sep in path and not os.path.exists(path):
            tried.append(path + " (no such file)")
            continue
        try:
            return ctypes.CDLL(path), os.path.normpath(path)
        except OSError as exc:
            tried.append("%s (%s)" % (path, exc))
    raise ImportError("roughgas: cannot load %s; tried: %s (set ROUGHGAS_LIB, "
                      "or build it with make shared)" % (SONAME, "; ".join(tried)))


lib, path = _load()  # path: as found, the soname's link

P = ctypes.c_void_p
I = ctypes.c_int
D = ctypes.c_double
U64 = ctypes.c_uint64
S = ctypes.c_char_p
Z = ctypes.c_size_t
DP = ctypes.POINTER(ctypes.c_double)
PP = ctypes.POINTER(ctypes.c_void_p)
SP = ctypes.POINTER(ctypes.c_char_p)
IP = ctypes.POINTER(ctypes.c_int)
UP = ctypes.POINTER(ctypes.c_uint)
ZP = ctypes.POINTER(ctypes.c_size_t)

_SIGNATURES = {
    "rgapi_version": (S, []),
    "rgapi_status_string": (S, [I]),
    "rgapi_create": (I, [I, D, D, D, D, D, D, U64, D, D, PP, S, Z]),
    "rgapi_create_state": (I, [I, D, D, D, D, D, D, D, D, D, DP, DP, DP, PP,
                               S, Z]),
    "rgapi_checkpoint_read": (I, [S, PP, S, Z]),
    "rgapi_checkpoint_write": (I, [P, S, S, Z]),
    "rgapi_destroy": (None, [P]),
    "rgapi_step": (I, [P, U64, S, Z]),
    "rgapi_advance_to": (I, [P, D, S, Z]),
    "rgapi_state": (None, [P, DP, DP, DP]),
    "rgapi_observe": (None, [P, DP]),
    "rgapi_hash": (U64, [P]),
    "rgapi_params": (None, [P, DP]),
    "rgapi_seed": (U64, [P]),
    "rgapi_N": (I, [P]),
    "rgapi_L": (D, [P]),
    "rgapi_time": (D, [P]),
    "rgapi_event_time": (D, [P]),
    "rgapi_next_time": (D, [P]),
    "rgapi_shear_offset": (D, [P]),
    "rgapi_events": (U64, [P]),
    "rgapi_collisions": (U64, [P]),
    "rgapi_check": (I, [P, S, Z]),
    "rgapi_param_count": (I, []),
    "rgapi_param_info": (I, [I, SP, IP, DP, DP, DP, UP, UP, SP, SP]),
    "rgapi_create_params": (I, [I, SP, SP, PP, S, Z]),
    "rgapi_get_param": (I, [P, S, S, Z, S, Z]),
    "rgapi_create_run": (I, [I, SP, SP, PP, S, Z]),
    "rgapi_progress": (None, [P, DP, DP, IP]),
    "rgapi_summary": (I, [P, D, D, S, Z, ZP, S, Z]),
}
for _name, (_res, _args) in _SIGNATURES.items():
    _f = getattr(lib, _name)
    _f.restype = _res
    _f.argtypes = _args

VERSION = lib.rgapi_version().decode()


def status_string(status):
    return lib.rgapi_status_string(status).decode()


def call(fn, *args):
    """Call an rgapi_ function whose last two arguments are the message
    buffer; raise the matching exception on an error status. Returns the
    status (0 RG_OK or 1 RG_END)."""
    err = ctypes.create_string_buffer(1024)
    st = fn(*args, err, ctypes.sizeof(err))
    if st >= 2:
        raise_status(st, err.value.decode(errors="replace"),
                     status_string(st))
    return st
