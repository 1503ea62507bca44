"""Reading what roughgas writes: a run directory (roughgas.load), an
analysis directory, extended XYZ configurations and the TSV tables.

Tables become Table objects: a dict of column name -> numpy array (floats,
or strings for text columns such as tailfit.tsv's "what"), with the
comment lines in .comments. Files in blocks (the VDFs: x, y, z, pooled,
separated by two blank lines as gnuplot's index) become a dict of Tables.
"""
import importlib
import json
import os
import re
import struct

import numpy as np

from .errors import FormatError, MissingError


_SPECIAL = {"inf": float("inf"), "-inf": float("-inf"), "nan": float("nan")}


def numbers(obj):
    """obj (parsed JSON) with the strings "inf", "-inf" and "nan" as floats
    (summary.json writes mu = inf as "inf", JSON having no infinity),
    throughout its dicts and lists."""
    if isinstance(obj, dict):
        return {k: numbers(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [numbers(v) for v in obj]
    if isinstance(obj, str) and obj in _SPECIAL:
        return _SPECIAL[obj]
    return obj


class Run(dict):
    """A dict whose keys are also attributes (run.summary, run.timeseries)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __dir__(self):
        return list(self.keys()) + list(super().__dir__())

    def to_pandas(self):
        """The tables of a run directory (load, load_analysis) as pandas
        DataFrames with named columns: each Table as one; the VDFs' blocks
        as one DataFrame with a column "block" (x, y, z, pooled) first;
        the summary's numbers and strings as a Series (its nested objects,
        species or walls, as the Series' dict values). Keys without a table
        (final, snapshots, files) are left out; an analysis as a dict of
        its own. Needs pandas."""
        import pandas as pd
        out = Run()
        for key, val in self.items():
            if isinstance(val, Table):
                out[key] = val.to_pandas()
            elif key == "summary" and isinstance(val, dict):
                out[key] = pd.Series(val, dtype=object)
            elif key == "analysis" and isinstance(val, Run):
                out[key] = val.to_pandas()
            elif isinstance(val, Run) and val and \
                    all(isinstance(t, Table) for t in val.values()):
                frames = []
                for name, t in val.items():
                    df = t.to_pandas()
                    df.insert(0, "block", name)
                    frames.append(df)
                out[key] = pd.concat(frames, ignore_index=True)
        return out


class Table(dict):
    """Columns of a TSV file: name -> numpy array; .comments the '#' lines,
    .names the column names in file order."""

    def __init__(self, names, columns, comments):
        super().__init__(zip(names, columns))
        self.names = list(names)
        self.comments = list(comments)

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __len__(self):
        return len(self[self.names[0]]) if self.names else 0

    @property
    def nrows(self):
        return len(self)

    def array(self):
        """The numeric columns as one 2-d array of floats (rows x
        columns)."""
        cols = [self[n].astype(np.float64) for n in self.names
                if self[n].dtype.kind in "fiub"]
        return np.column_stack(cols) if cols else np.empty((0, 0))

    def to_pandas(self):
        """The table as a pandas DataFrame, its columns named and in file
        order (pandas must be installed)."""
        import pandas as pd
        return pd.DataFrame({n: self[n] for n in self.names},
                            columns=self.names)

    def __repr__(self):
        return "<Table %d rows: %s>" % (len(self), " ".join(self.names))


_NA = ("NA", "")  # roughgas collect's missing value, and an empty cell
_BOOLS = {"true": True, "false": False}
_INT = re.compile(r"[+-]?[0-9]+")


def _number(x):
    """A cell as a float (NA and empty as nan, "inf" as inf), else None."""
    if x in _NA:
        return float("nan")
    try:
        return float(x)
    except ValueError:
        return None


def _column(values):
    """A column's cells as numbers where every cell is one (float64; an
    integer column beyond 2^53, the seeds of collect's table, as uint64 or
    int64), as booleans where every cell is true or false, as strings
    where none is a number, else as objects (floats and strings mixed:
    a wall's e "same" beside numbers)."""
    nums = [_number(x) for x in values]
    if all(v is not None for v in nums):
        if any(abs(v) > 2.0**53 for v in nums if v == v) and \
                all(_INT.fullmatch(x) for x in values):
            big = [int(x) for x in values]
            return np.array(big, dtype=np.uint64 if min(big) >= 0
                            else np.int64)
        return np.array(nums, dtype=np.float64)
    if values and all(x in _BOOLS for x in values):
        return np.array([_BOOLS[x] for x in values], dtype=bool)
    if all(v is None for v in nums):
        return np.array(values, dtype=str)
    return np.array([v if v is not None else x for v, x in zip(nums, values)],
                    dtype=object)


def _is_header(fields):
    """A line of column names: none of its fields is a number (nor NA,
    true or false)."""
    return all(_number(f) is None and f not in _BOOLS for f in fields)


def _names(comments, ncol):
    """Column names: the last comment line with as many tab-separated words
    as there are columns; else the "bin centre, probability density,
    count" of the histograms; else col0, col1, ..."""
    for c in reversed(comments):
        words = c.lstrip("#").strip().split("\t")
        if len(words) == ncol:
            return [w.strip() for w in words]
    for c in comments:
        if "bin centre, probability density, count" in c and ncol == 3:
            return ["centre", "density", "count"]
    return ["col%d" % k for k in range(ncol)]


def _parse_block(lines, comments, path, names=None):
    rows = [ln.split("\t") for ln in lines]
    if names is not None:
        ncol = len(names)
    else:
        ncol = len(rows[0]) if rows else len(_names(comments, 0))
    for k, r in enumerate(rows):
        if len(r) != ncol:
            raise FormatError("%s: a row of %d fields among rows of %d"
                              % (path, len(r), ncol), 8, "RG_ERR_FORMAT")
    if names is None:
        names = _names(comments, ncol)
    cols = [_column([r[j] for r in rows]) for j in range(ncol)]
    return Table(names, cols, comments)


def read_table(path, blocks=False):
    """A TSV file of roughgas as a Table; with blocks=True a list of Tables,
    one per block (blocks are separated by blank lines).

    Every table the project writes: the run's (timeseries.tsv, profile.tsv,
    the cell-wise files; comment lines '#' first, then a line of column
    names, then the rows), roughgas collect's table.tsv and a sweep's
    sweep.tsv (a line of names, then rows), and tables whose names stand
    only in their last '#' line. The names line is the first
    line after the comments none of whose fields is a number. Cells
    become numbers where a whole column is (NA as nan, inf as inf),
    booleans for true/false, strings else (see _column)."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise MissingError("%s: no such file" % path, 7, "RG_ERR_MISSING") from None
    return parse_table(text, blocks, os.fspath(path))


def parse_table(text, blocks=False, path="<text>"):
    """read_table of a table's text (roughgas collect's stdout, say)."""
    comments, chunks, cur, names = [], [], [], None
    for ln in text.split("\n"):
        ln = ln.rstrip("\r")
        if ln.startswith("#"):
            comments.append(ln)
        elif ln.strip() == "":
            if cur:
                chunks.append(cur)
                cur = []
        elif names is None and not chunks and not cur and \
                _is_header(ln.split("\t")):
            names = [w.strip() for w in ln.split("\t")]
        else:
            cur.append(ln)
    if cur:
        chunks.append(cur)
    if not blocks:
        rows = [ln for c in chunks for ln in c]
        return _parse_block(rows, comments, path, names)
    return [_parse_block(c, comments, path, names) for c in chunks]


_KV = re.compile(r'(\w+)=("([^"]*)"|\S+)')


def read_xyz(path):
    """An extended XYZ configuration of roughgas (final.xyz, a snapshot):
    a dict with N, L (the x side), box (the sides LX, LY, LZ), time,
    shear_offset, positions, velocities, spins, radius (numpy arrays) and
    the comment line's key=value pairs in properties."""
    try:
        with open(path, encoding="utf-8") as f:
            first = f.readline()
            comment = f.readline()
            body = f.read()
    except FileNotFoundError:
        raise MissingError("%s: no such file" % path, 7, "RG_ERR_MISSING") from None
    try:
        N = int(first)
    except ValueError:
        raise FormatError("%s: the first line is not a count" % path,
                          8, "RG_ERR_FORMAT") from None
    props = {m.group(1): m.group(3) if m.group(3) is not None else m.group(2)
             for m in _KV.finditer(comment)}
    spec = props.get("Properties", "").split(":")
    cols, k = {}, 0
    for name, kind, n in zip(spec[0::3], spec[1::3], spec[2::3]):
        cols[name] = (k, int(n), kind)
        k += int(n)
    rows = [ln.split() for ln in body.split("\n") if ln.strip()]
    if len(rows) != N or any(len(r) != k for r in rows):
        raise FormatError("%s: %d particle lines of %d fields expected"
                          % (path, N, k), 8, "RG_ERR_FORMAT")
    num = np.array([[float(x) for x in r[1:]] for r in rows]) if N else \
        np.empty((0, k - 1))

    def block(name):
        if name not in cols:
            return None
        start, n, _ = cols[name]
        return num[:, start - 1:start - 1 + n].copy()
    lattice = [float(x) for x in props.get("Lattice", "nan").split()]
    # the sides LX, LY, LZ of the diagonal Lattice (NaN without one)
    box = [lattice[k] if len(lattice) == 9 else float("nan")
           for k in (0, 4, 8)]
    cfg = Run(N=N, L=lattice[0], box=np.array(box), properties=props,
              time=float(props.get("Time", "nan")),
              shear_offset=float(props.get("shear_offset", "0")),
              positions=block("pos"), velocities=block("velo"),
              spins=block("omega"), path=os.fspath(path))
    r = block("radius")
    cfg["radius"] = r[:, 0] if r is not None else None
    return cfg


def read_checkpoint_header(path):
    """The header and the program's record of a checkpoint file
    (src/lib/checkpoint.h): format version, payload length, checksum, wall
    and CPU seconds, sessions and the writing program's version. The run
    itself is read by roughgas.Sim.from_checkpoint."""
    with open(path, "rb") as f:
        head = f.read(32 + 40)
    if len(head) < 72 or head[:8] != b"RGCKPT\n\032":
        raise FormatError("%s: not a roughgas checkpoint" % path,
                          8, "RG_ERR_FORMAT")
    version, bom, plen, fnv = struct.unpack("=IIQQ", head[8:32])
    if bom != 0x01020304:
        raise FormatError("%s: written on a machine of another byte order"
                          % path, 8, "RG_ERR_FORMAT")
    wall, cpu, sessions = struct.unpack("=ddQ", head[32:56])
    prog = head[56:72].split(b"\0")[0].decode(errors="replace")
    return Run(format_version=version, payload_bytes=plen, checksum=fnv,
               wall_seconds=wall, cpu_seconds=cpu, sessions=sessions,
               program_version=prog, path=os.fspath(path))


# the cell-wise data files a run (and roughgas analyse) writes
_CELL_FILES = ("cell_series", "hist_T", "hist_theta", "hist_phi",
               "hist_cos2psi", "hist_cospsi", "tailfit", "corr")
_VDF_BLOCKS = ("x", "y", "z", "pooled")


def _vdf(path):
    tabs = read_table(path, blocks=True)
    if len(tabs) != len(_VDF_BLOCKS):
        raise FormatError("%s: %d blocks, expected x, y, z, pooled"
                          % (path, len(tabs)), 8, "RG_ERR_FORMAT")
    return Run(zip(_VDF_BLOCKS, tabs))


def _cell_data(d, out, files):
    for name in _CELL_FILES:
        p = os.path.join(d, name + ".tsv")
        if os.path.exists(p):
            out[name] = read_table(p)
            files.append(name + ".tsv")
    for name in ("vdf_C", "vdf_Omega"):
        p = os.path.join(d, name + ".tsv")
        if os.path.exists(p):
            out[name] = _vdf(p)
            files.append(name + ".tsv")
    if "tailfit" in out:
        out["tails"] = _tails(out["tailfit"])


def _tails(t):
    """tailfit.tsv as {"C": {"all": {...}, "0": {...}}, "Omega": ...}."""
    res = {}
    windows = "x_min" in t.names  # one row per fit window (issue 14)
    for k in range(len(t)):
        if windows and (str(t["component"][k]) != "pooled" or
                        float(t["x_min"][k]) != 2.0 or
                        float(t["min_count"][k]) != 20.0):
            continue  # the default window only, as before windows
        row = {n: t[n][k] for n in t.names
               if n not in ("what", "block", "component")}
        row = {n: (float(v) if not isinstance(v, str) else v)
               for n, v in row.items()}
        res.setdefault(str(t["what"][k]), {})[str(t["block"][k])] = row
    return res


def load_analysis(d):
    """An analysis directory of roughgas analyse: analysis.json as
    "summary" and its cell-wise data files."""
    d = os.fspath(d)
    files = []
    with open(os.path.join(d, "analysis.json"), encoding="utf-8") as f:
        out = Run(summary=numbers(json.load(f)), path=d)
    files.append("analysis.json")
    _cell_data(d, out, files)
    out["files"] = files
    return out


def _trajectory(d, out, files):
    """The first *.h5 of d (by name) as out["trajectory"], through
    roughgas.h5md (imported only here: it needs h5py)."""
    names = sorted(n for n in os.listdir(d) if n.endswith(".h5") and
                   os.path.isfile(os.path.join(d, n)))
    if not names:
        return
    try:
        h5md = importlib.import_module(__package__ + ".h5md")
        read = h5md.read_trajectory
    except (ImportError, AttributeError):
        return
    out["trajectory"] = read(os.path.join(d, names[0]))
    files.append(names[0])


def load(run_dir, snapshots=True):
    """Everything a run directory of `roughgas run` holds:
      summary      summary.json as a dict
      timeseries   timeseries.tsv (t, cpp, measuring, T, theta, Lambda, ...)
      profile      profile.tsv (y, v_x)
      profile_y    profile_y.tsv of a walled gas (n, T, theta, v_x by y)
      final        final.xyz (read_xyz)
      snapshots    the snapshots/snap-NNNNNN.xyz in order (a list)
      cell_series, hist_T, hist_theta, hist_phi, hist_cos2psi, hist_cospsi,
      corr, tailfit   the cell-wise data (Tables); tails: tailfit by
                   quantity and block; vdf_C, vdf_Omega: {x, y, z, pooled}
      checkpoint   the checkpoint's header (read_checkpoint_header)
      analysis     an analysis/ directory of roughgas analyse, if any
      trajectory   an H5MD trajectory (*.h5) in the directory, through
                   roughgas.h5md.read_trajectory where that module and
                   h5py can be imported (else the file is listed in other)
      files        the files read; other: files found but not known
    Missing files are left out (a run still going has no summary.json)."""
    d = os.fspath(run_dir)
    if not os.path.isdir(d):
        raise MissingError("%s: no such run directory" % d, 7,
                           "RG_ERR_MISSING")
    out = Run(path=d)
    files = []
    p = os.path.join(d, "summary.json")
    if os.path.exists(p):
        with open(p, encoding="utf-8") as f:
            out["summary"] = numbers(json.load(f))
        files.append("summary.json")
    for name in ("timeseries", "profile", "profile_y"):
        p = os.path.join(d, name + ".tsv")
        if os.path.exists(p):
            out[name] = read_table(p)
            files.append(name + ".tsv")
    _cell_data(d, out, files)
    p = os.path.join(d, "final.xyz")
    if os.path.exists(p):
        out["final"] = read_xyz(p)
        files.append("final.xyz")
    sd = os.path.join(d, "snapshots")
    if os.path.isdir(sd):
        names = sorted(n for n in os.listdir(sd)
                       if re.fullmatch(r"snap-\d+\.xyz", n))
        out["snapshots"] = ([read_xyz(os.path.join(sd, n)) for n in names]
                            if snapshots else
                            [os.path.join(sd, n) for n in names])
        files += ["snapshots/" + n for n in names]
    p = os.path.join(d, ".checkpoint")
    if os.path.exists(p):
        out["checkpoint"] = read_checkpoint_header(p)
        files.append(".checkpoint")
    ad = os.path.join(d, "analysis")
    if os.path.exists(os.path.join(ad, "analysis.json")):
        out["analysis"] = load_analysis(ad)
        files += ["analysis/" + n for n in out["analysis"]["files"]]
    _trajectory(d, out, files)
    known = set(files) | {".lock", "snapshots", "analysis"}
    other = []
    for root, _dirs, names in os.walk(d):
        for n in names:
            rel = os.path.relpath(os.path.join(root, n), d)
            if rel not in known:
                other.append(rel)
    out["files"] = files
    out["other"] = sorted(other)
    return out
