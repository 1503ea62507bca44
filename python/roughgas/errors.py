"""The library's statuses (src/lib/status.h) as Python exceptions. Each
carries the library's one-line message and its status (``.status``, the
number, and ``.status_name``, e.g. "RG_ERR_PARAM")."""

STATUS_NAMES = ["RG_OK", "RG_END", "RG_ERR_PARAM", "RG_ERR_DENSITY",
                "RG_ERR_STATE", "RG_ERR_NOMEM", "RG_ERR_IO", "RG_ERR_MISSING",
                "RG_ERR_FORMAT"]


class RoughgasError(Exception):
    """An error of the library or of the roughgas program."""

    def __init__(self, message, status=None, status_name=None):
        super().__init__(message)
        self.message = message
        self.status = status
        self.status_name = status_name


class ParamError(RoughgasError, ValueError):
    """A parameter out of range (RG_ERR_PARAM, RG_ERR_DENSITY)."""


class StateError(RoughgasError):
    """An inconsistent state: overlap, a non-finite value, inelastic
    collapse (RG_ERR_STATE)."""


class FormatError(RoughgasError):
    """A truncated, corrupt or foreign file (RG_ERR_FORMAT)."""


class MissingError(RoughgasError, FileNotFoundError):
    """No such file (RG_ERR_MISSING)."""


class LibIOError(RoughgasError, OSError):
    """A file that cannot be read or written (RG_ERR_IO)."""


class NoMemoryError(RoughgasError, MemoryError):
    """Out of memory (RG_ERR_NOMEM)."""


class CommandError(RoughgasError):
    """The roughgas program exited with a failure; ``.returncode``,
    ``.stderr`` hold what it said."""

    def __init__(self, message, returncode, stderr):
        super().__init__(message)
        self.returncode = returncode
        self.stderr = stderr


_BY_STATUS = {2: ParamError, 3: ParamError, 4: StateError, 5: NoMemoryError,
              6: LibIOError, 7: MissingError, 8: FormatError}


def raise_status(status, message, text):
    name = STATUS_NAMES[status] if 0 <= status < len(STATUS_NAMES) else str(status)
    cls = _BY_STATUS.get(status, RoughgasError)
    raise cls(message or text, status, name)
