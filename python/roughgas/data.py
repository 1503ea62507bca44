"""Reading what roughgas writes: a run directory (roughgas.load), an
analysis directory, extended XYZ configurations and the TSV tables.

Tables become Table objects: a dict of column name -> numpy array (floats,
or strings for text columns such as tailfit.tsv's "what"), with the
comment lines in .comments. Files in blocks (the VDFs: x, y, z, pooled,
separated by two blank lines as gnuplot's index) become a dict of Tables.
"""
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
        """The numeric columns as one 2-d array (rows x columns)."""
        cols = [self[n] for n in self.names if self[n].dtype.kind == "f"]
        return np.column_stack(cols) if cols else np.empty((0, 0))

    def __repr__(self):
        return "<Table %d rows: %s>" % (len(self), " ".join(self.names))


def _column(values):
    try:
        return np.array([float(x) for x in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)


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


def _parse_block(lines, comments, path):
    rows = [ln.split("\t") for ln in lines]
    ncol = len(rows[0]) if rows else len(_names(comments, 0))
    for k, r in enumerate(rows):
        if len(r) != ncol:
            raise FormatError("%s: a row of %d fields among rows of %d"
                              % (path, len(r), ncol))
    names = _names(comments, ncol)
    cols = [_column([r[j] for r in rows]) for j in range(ncol)]
    return Table(names, cols, comments)


def read_table(path, blocks=False):
    """A TSV file of roughgas as a Table; with blocks=True a list of Tables,
    one per block (blocks are separated by blank lines)."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise MissingError("%s: no such file" % path, 7, "RG_ERR_MISSING") from None
    comments, chunks, cur = [], [], []
    for ln in text.split("\n"):
        if ln.startswith("#"):
            comments.append(ln)
        elif ln.strip() == "":
            if cur:
                chunks.append(cur)
                cur = []
        else:
            cur.append(ln)
    if cur:
        chunks.append(cur)
    if not blocks:
        if len(chunks) > 1:
            return _parse_block([ln for c in chunks for ln in c], comments, path)
        return _parse_block(chunks[0] if chunks else [], comments, path)
    return [_parse_block(c, comments, path) for c in chunks]


_KV = re.compile(r'(\w+)=("([^"]*)"|\S+)')


def read_xyz(path):
    """An extended XYZ configuration of roughgas (final.xyz, a snapshot):
    a dict with N, L, time, shear_offset, positions, velocities, spins,
    radius (numpy arrays) and the comment line's key=value pairs in
    properties."""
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
    cfg = Run(N=N, L=lattice[0], properties=props,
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


def load(run_dir, snapshots=True):
    """Everything a run directory of `roughgas run` holds:
      summary      summary.json as a dict
      timeseries   timeseries.tsv (t, cpp, measuring, T, theta, Lambda, ...)
      profile      profile.tsv (y, v_x)
      final        final.xyz (read_xyz)
      snapshots    the snapshots/snap-NNNNNN.xyz in order (a list)
      cell_series, hist_T, hist_theta, hist_phi, hist_cos2psi, hist_cospsi,
      corr, tailfit   the cell-wise data (Tables); tails: tailfit by
                   quantity and block; vdf_C, vdf_Omega: {x, y, z, pooled}
      checkpoint   the checkpoint's header (read_checkpoint_header)
      analysis     an analysis/ directory of roughgas analyse, if any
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
    for name in ("timeseries", "profile"):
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
