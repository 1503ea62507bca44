"""The H5MD trajectory of a run (roughgas run --trajectory-every K) as
numpy arrays, through h5py (Debian's python3-h5py).

    from roughgas.h5md import read_trajectory
    tr = read_trajectory("runs/r1/trajectory.h5")
    tr["position"][f]          # (N, 3) positions of frame f
    tr["time"], tr["step"]     # (F,) true time, binary collisions

The file's layout is docs/formats.md's "Trajectory" (H5MD 1.1).
"""
import os

from .errors import FormatError, MissingError

_ALL = "particles/all"
_LE = "observables/lees_edwards_offset"


def read_trajectory(path):
    """Every frame of an H5MD trajectory of roughgas: a dict of numpy arrays

      time [F], step [F]                 true time, binary collisions
      position, velocity, spin [F, N, 3] public positions, lab velocities,
                                         spins (true units)
      lees_edwards_offset [F]            the shear offset delta of each frame
      species [N] (int), species_names   each particle's species and the
                                         species' names
      diameter [N], mass [N]
      box_edges [3], boundary            the box's sides and ("periodic" or
                                         "none") per axis
      parameters                         the run's parameters (a dict of
                                         floats; with walls floor_y and
                                         ceiling_y)
      creator_version, path

    Raises MissingError when there is no such file and FormatError when it
    is not an H5MD file of roughgas."""
    try:
        import h5py
    except ImportError as e:  # pragma: no cover - a missing package
        raise ImportError("roughgas.h5md needs h5py (Debian: apt install "
                          "python3-h5py)") from e
    path = os.fspath(path)
    if not os.path.exists(path):
        raise MissingError("%s: no such file" % path, 7, "RG_ERR_MISSING")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        # not HDF5, or locked by the run still writing it
        raise FormatError("%s: cannot be opened as HDF5 (%s)" % (path, e), 8,
                          "RG_ERR_FORMAT") from None
    with f:
        try:
            creator = f["h5md/creator"].attrs
            if _text(creator["name"]) != "roughgas":
                raise KeyError("h5md/creator name")
            p = f[_ALL]
            box = p["box"]
            out = {
                "path": path,
                "creator_version": _text(creator["version"]),
                "time": p["position/time"][()],
                "step": p["position/step"][()],
                "position": p["position/value"][()],
                "velocity": p["velocity/value"][()],
                "spin": p["spin/value"][()],
                "lees_edwards_offset": f[_LE + "/value"][()],
                "species": p["species"][()].astype(int),
                "species_names": [_text(s) for s in
                                  p["species"].attrs["names"]],
                "diameter": p["diameter"][()],
                "mass": p["mass"][()],
                "box_edges": box["edges"][()],
                "boundary": [_text(s) for s in box.attrs["boundary"]],
                "parameters": {k: float(v) for k, v in
                               f["parameters/roughgas"].attrs.items()},
            }
        except KeyError as e:
            raise FormatError("%s: not a trajectory of roughgas (%s missing)"
                              % (path, e.args[0] if e.args else "a dataset"),
                              8, "RG_ERR_FORMAT") from None
    # a frame is whole in every series (a killed writer's extra row in
    # some of them is not one)
    n = min(len(out[k]) for k in ("time", "step", "position", "velocity",
                                  "spin", "lees_edwards_offset"))
    for k in ("time", "step", "position", "velocity", "spin",
              "lees_edwards_offset"):
        out[k] = out[k][:n]
    return out


def _text(s):
    return s.decode() if isinstance(s, bytes) else str(s)


__all__ = ["read_trajectory"]
