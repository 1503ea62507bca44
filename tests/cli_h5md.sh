#!/bin/sh
# cli_h5md.sh - H5MD trajectories (--trajectory, --trajectory-every) and
# extended XYZ for ASE: the trajectory frame by frame against the
# snapshots of the same run, its H5MD 1.1 layout (groups, attributes,
# shapes, chunking, compression), a killed and resumed run's trajectory
# against an uninterrupted run's (no frame duplicated or lost, also with
# frames written past the checkpoint), bad input, roughgas analyse of a
# trajectory, and ASE reading final.xyz (velocities, no element).
# Debian's /usr/bin/python3 with python3-h5py, python3-numpy and
# python3-ase (tools/deps.sh).
#   usage: sh tests/cli_h5md.sh build/roughgas   (from the repo root)
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/.." && pwd)
PY=/usr/bin/python3
for m in h5py numpy ase; do
    "$PY" -c "import $m" 2>/dev/null ||
        setup_fail "$PY cannot import $m (tools/deps.sh installs python3-$m)"
done
make_tmp h5md
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM
py() { PYTHONPATH="$ROOT/python" PYTHONDONTWRITEBYTECODE=1 "$PY" "$@" 2>&1; }

# every measured sample a frame and a snapshot; then frames every 3rd and
# snapshots every 2nd sample of one run
P="--N 300 --phi 0.1 --e 0.85 --beta 0.3 --seed 5 --warmup 2 --collisions 12 --sample-every 0.5 --quiet"
rg run $P --snapshot-every 1 --trajectory-every 1 --out "$T/u"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
[ -f "$T/u/trajectory.h5" ] || why="${why}no trajectory.h5; "
report "--trajectory-every 1 writes DIR/trajectory.h5" "$why"

# frame k of FILE against snapshot k * A / B of DIR, where B divides k * A
cmp_frames='
import os, sys, numpy as np, roughgas
tr = roughgas.read_trajectory(sys.argv[1])
sd, a, b = sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
snaps = sorted(n for n in os.listdir(sd) if n.endswith(".xyz"))
F = len(tr["time"])
want = len([s for s in range(0, 10**6, a) if s <= (len(snaps) - 1) * b])
if F != want:
    sys.exit("%d frames, %d expected from %d snapshots" % (F, want, len(snaps)))
n = 0
for k in range(F):
    if (k * a) % b:
        continue
    x = roughgas.read_xyz(os.path.join(sd, "snap-%06d.xyz" % (k * a // b)))
    for key, got in (("positions", "position"), ("velocities", "velocity"),
                     ("spins", "spin")):
        if not np.array_equal(x[key], tr[got][k]):
            sys.exit("frame %d: %s differ from the snapshot" % (k, got))
    if x["time"] != tr["time"][k] or \
            x["shear_offset"] != tr["lees_edwards_offset"][k]:
        sys.exit("frame %d: time or shear offset differ" % k)
    n += 1
if n < 3 or not np.all(np.diff(tr["step"]) > 0):
    sys.exit("%d frames compared; steps %s" % (n, tr["step"]))
'
report "every frame equals its snapshot (positions, velocities, spins, time, offset)" \
    "$(py -c "$cmp_frames" "$T/u/trajectory.h5" "$T/u/snapshots" 1 1)"
rg run $P --snapshot-every 2 --trajectory-every 3 --trajectory "$T/mixed.h5" --out "$T/m"
report "frames every 3rd sample, snapshots every 2nd: the shared ones agree" \
    "$([ "$rc" -eq 0 ] || errtext)$(py -c "$cmp_frames" "$T/mixed.h5" "$T/m/snapshots" 3 2)"

# the H5MD 1.1 layout
layout='
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
N, walled = int(sys.argv[2]), sys.argv[3] == "1"
bad = []
def need(c, what):
    if not c:
        bad.append(what)
need(list(f["h5md"].attrs["version"]) == [1, 1], "h5md version [1, 1]")
need("name" in f["h5md/author"].attrs, "h5md/author name")
need(f["h5md/creator"].attrs["name"] in (b"roughgas", "roughgas"), "creator name")
need("version" in f["h5md/creator"].attrs, "creator version")
box = f["particles/all/box"]
need(int(box.attrs["dimension"]) == 3, "box dimension 3")
bnd = [s.decode() if isinstance(s, bytes) else s for s in box.attrs["boundary"]]
need(bnd == ["periodic", "none" if walled else "periodic", "periodic"], "boundary %s" % bnd)
need(box["edges"].shape == (3,), "edges [3]")
F = f["particles/all/position/value"].shape[0]
for el in ("position", "velocity", "spin"):
    g = f["particles/all/" + el]
    need(g["value"].shape == (F, N, 3), el + " value [F][N][3]")
    need(g["step"].shape == (F,) and g["time"].shape == (F,), el + " step, time [F]")
    need(g["step"].dtype.kind == "i" and g["time"].dtype.kind == "f", el + " step int, time float")
    need(g["value"].chunks is not None and g["value"].compression == "gzip", el + " chunked, deflate")
    need(g["value"].maxshape[0] is None, el + " extendible")
for el in ("species", "diameter", "mass"):
    need(f["particles/all/" + el].shape == (N,), el + " [N]")
le = f["observables/lees_edwards_offset"]
need(le["value"].shape == (F,) and le["step"].shape == (F,), "lees_edwards_offset [F]")
p = f["parameters/roughgas"].attrs
need("shear" in p and "kappa" in p, "parameters shear, kappa")
need(("floor_y" in p and p["ceiling_y"] > p["floor_y"]) == walled, "walls floor_y < ceiling_y")
need(F > 0, "frames")
if bad:
    sys.exit("; ".join(bad))
'
report "H5MD 1.1 layout: h5md, box, position/velocity/spin, species, observables" \
    "$(py -c "$layout" "$T/u/trajectory.h5" 300 0)"
if command -v h5dump >/dev/null 2>&1; then
    h5dump -A "$T/u/trajectory.h5" >"$T/dump" 2>&1
    report "h5dump reads it (attributes)" \
        "$(grep -q 'ATTRIBUTE "version"' "$T/dump" || echo "no version attribute in h5dump -A")"
fi
rg run --N 200 --phi 0.1 --shear 0 --walls thermal --warmup 1 --collisions 4 --quiet \
    --trajectory-every 2 --out "$T/w"
report "walled run: boundary none in y, walls' heights" \
    "$([ "$rc" -eq 0 ] || errtext)$(py -c "$layout" "$T/w/trajectory.h5" 200 1)"

# ------------------------------------------------------------------
# resumed runs: the same frames as the uninterrupted one

same_traj='
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
for p in ("particles/all/position/step", "particles/all/position/time",
          "particles/all/position/value", "particles/all/velocity/value",
          "particles/all/spin/value", "observables/lees_edwards_offset/value",
          "particles/all/species", "particles/all/mass"):
    if a[p].shape != b[p].shape:
        sys.exit("%s: shape %s, uninterrupted %s" % (p, b[p].shape, a[p].shape))
    if not np.array_equal(a[p][()], b[p][()]):
        sys.exit("%s differs" % p)
'
# frames a killed writer appended past the checkpoint (in some datasets)
extra='
import sys, h5py
f = h5py.File(sys.argv[1], "r+")
for p in ("particles/all/position/step", "particles/all/position/time",
          "particles/all/position/value", "particles/all/velocity/value"):
    d = f[p]
    d.resize(d.shape[0] + int(sys.argv[2]), axis=0)
    d[-1] = 7.5
'
frames() { py -c 'import sys, h5py; print(h5py.File(sys.argv[1], "r")["particles/all/position/value"].shape[0])' "$1"; }

R="--N 400 --phi 0.1 --e 0.85 --beta 0.3 --seed 7 --warmup 2 --collisions 300 --sample-every 0.5 --quiet --trajectory-every 1"
rg run $R --out "$T/ref"
"$BIN" run $R --checkpoint-every 0.002 --out "$T/k" >/dev/null 2>&1 &
pid=$!
k=0
while [ ! -f "$T/k/.checkpoint" ] && [ $k -lt 300 ]; do sleep 0.02; k=$((k + 1)); done
sleep 0.4
kill -TERM "$pid" 2>/dev/null
wait "$pid"
krc=$?
if [ "$krc" -eq 143 ]; then
    cp -a "$T/k" "$T/k2"
    n=$(frames "$T/k/trajectory.h5")
    rg run --resume "$T/k"
    report "SIGTERM, --resume: the trajectory equals the uninterrupted run's" \
        "$([ "$rc" -eq 0 ] || errtext)$(py -c "$same_traj" "$T/ref/trajectory.h5" "$T/k/trajectory.h5")"
    # frames past the checkpoint, as a kill between a frame and the next
    # checkpoint leaves: trimmed on resume
    py -c "$extra" "$T/k2/trajectory.h5" 3 >/dev/null
    rg run --resume "$T/k2"
    report "frames past the checkpoint ($n + 3) are trimmed: none duplicated" \
        "$([ "$rc" -eq 0 ] || errtext)$(py -c "$same_traj" "$T/ref/trajectory.h5" "$T/k2/trajectory.h5")"
else
    skip "SIGTERM, --resume: the trajectory equals the uninterrupted run's" "the run ended (status $krc) first"
fi

# SIGKILL at any moment: frames after the last checkpoint go on resume
"$BIN" run $R --checkpoint-every 0.002 --out "$T/kk" >/dev/null 2>&1 &
pid=$!
k=0
while [ ! -f "$T/kk/.checkpoint" ] && [ $k -lt 300 ]; do sleep 0.02; k=$((k + 1)); done
sleep 0.53
kill -KILL "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
krc=$?
if [ "$krc" -eq 137 ]; then
    cp -a "$T/kk" "$T/lost"
    rg run --resume "$T/kk"
    report "SIGKILL, --resume: the trajectory equals the uninterrupted run's" \
        "$([ "$rc" -eq 0 ] || errtext)$(py -c "$same_traj" "$T/ref/trajectory.h5" "$T/kk/trajectory.h5")"
    # fewer frames than the checkpoint saw: refused, the file kept
    py -c 'import sys, h5py
f = h5py.File(sys.argv[1], "r+")
for p in ("particles/all/position/step", "particles/all/position/time", "particles/all/position/value", "particles/all/velocity/value", "particles/all/spin/value", "observables/lees_edwards_offset/value"):
    f[p].resize(0, axis=0)' "$T/lost/trajectory.h5" >/dev/null
    rg run --resume "$T/lost"
    why=
    [ "$rc" -ne 0 ] || why="exit status 0; "
    [ "$(nlines "$T/err")" -eq 1 ] || why="${why}$(nlines "$T/err") lines on stderr; "
    grep -q "frames are lost" "$T/err" || why="${why}message: $(errtext); "
    [ -f "$T/lost/trajectory.h5" ] && [ -f "$T/lost/.checkpoint" ] || why="${why}a file was removed; "
    report "a trajectory shorter than the checkpoint's is refused in one line, kept" "$why"
else
    skip "SIGKILL, --resume: the trajectory equals the uninterrupted run's" "the run ended (status $krc) first"
fi

# ------------------------------------------------------------------
# bad input: one line, non-zero, nothing destroyed

rg run --N 100 --phi 0.1 --collisions 2 --quiet --trajectory "$T/x.h5" --out "$T/b1"
report "--trajectory without --trajectory-every is refused" \
    "$([ "$rc" -eq 2 ] && [ "$(nlines "$T/err")" -eq 1 ] || echo "exit $rc: $(errtext)")"
cp "$T/u/trajectory.h5" "$T/keep.h5"
rg run --N 100 --phi 0.1 --collisions 2 --quiet --trajectory "$T/keep.h5" --trajectory-every 1 --out "$T/b2"
why=
[ "$rc" -eq 2 ] && [ "$(nlines "$T/err")" -eq 1 ] || why="exit $rc: $(errtext); "
cmp -s "$T/keep.h5" "$T/u/trajectory.h5" || why="${why}the existing file was changed; "
report "an existing trajectory is refused without --force, and kept" "$why"
rg run --N 100 --phi 0.1 --collisions 2 --quiet --trajectory "$T/nodir/x.h5" --trajectory-every 1 --out "$T/b3"
report "an unwritable trajectory path: one line, exit 1" \
    "$([ "$rc" -eq 1 ] && [ "$(nlines "$T/err")" -eq 1 ] && grep -q "nodir/x.h5" "$T/err" || echo "exit $rc: $(errtext)")"
printf 'not hdf5\n' >"$T/bad.h5"
rg analyse "$T/u" --out "$T/ab" "$T/bad.h5"
report "analyse refuses a file that is not HDF5 in one line" \
    "$([ "$rc" -eq 2 ] && [ "$(nlines "$T/err")" -eq 1 ] || echo "exit $rc: $(errtext)")"

# ------------------------------------------------------------------
# roughgas analyse: the trajectory as the snapshots

rg analyse "$T/u" --out "$T/a1"
a1=$rc
rg analyse "$T/u" --out "$T/a2" "$T/u/trajectory.h5"
why=
[ "$a1" -eq 0 ] && [ "$rc" -eq 0 ] || why="exit $a1 / $rc: $(errtext); "
for f in cell_series.tsv corr.tsv hist_T.tsv vdf_C.tsv tailfit.tsv; do
    cmp -s "$T/a1/$f" "$T/a2/$f" || why="${why}$f differs; "
done
report "analyse of the trajectory equals analyse of the snapshots" "$why"
rm -rf "$T/u/snapshots"
rg analyse "$T/u" --out "$T/a3"
report "analyse DIR without snapshots reads the run's trajectory" \
    "$([ "$rc" -eq 0 ] && cmp -s "$T/a1/cell_series.tsv" "$T/a3/cell_series.tsv" || echo "exit $rc: $(errtext)")"

# ------------------------------------------------------------------
# ASE reads final.xyz: dummy atoms, not elements; velocities and masses

rg run --N 300 --phi 0.1 --species small:0.5:1:1,big:0.5:1.5:4 --warmup 1 --collisions 2 --quiet --out "$T/mix"
ase='
import sys, ase.io, numpy as np, roughgas
for path in sys.argv[1:]:
    a = ase.io.read(path)
    x = roughgas.read_xyz(path)
    if set(a.get_chemical_symbols()) != {"X"}:
        sys.exit("%s: ASE symbols %s" % (path, set(a.get_chemical_symbols())))
    if not np.allclose(a.get_velocities(), x["velocities"], rtol=1e-14, atol=0):
        sys.exit("%s: ASE velocities differ from velo" % path)
    if not np.allclose(a.get_positions(), x["positions"] + x["L"] / 2, rtol=0, atol=1e-12 * x["L"]) and \
       not np.allclose(a.get_positions(), x["positions"], rtol=0, atol=1e-12 * x["L"]):
        sys.exit("%s: ASE positions differ" % path)
a = ase.io.read(sys.argv[1])
if sorted(set(a.arrays["type"])) != ["big", "small"] or sorted(set(a.get_masses())) != [1, 4]:
    sys.exit("mixture: types %s masses %s" % (set(a.arrays["type"]), set(a.get_masses())))
'
report "ASE: dummy atoms with the species names, the run's velocities and masses" \
    "$(py -c "$ase" "$T/mix/final.xyz" "$T/ref/final.xyz")"

finish
