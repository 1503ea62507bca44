#!/bin/sh
# Installs the Debian packages roughgas needs, if any is missing:
#   gcc, make       to build
#   libinih-dev     INI config files (roughgas run config.ini)
#   libhdf5-dev     H5MD trajectories (roughgas run --trajectory-every;
#                   Debian's serial HDF5)
#   hdf5-tools      h5dump, h5ls: to look into them (tests/cli_h5md.sh)
#   gnuplot-nox     the figures of roughgas paper (PNG and SVG, no X11)
#   pkg-config      the installed library's flags (tests/t_install.sh)
#   python3-numpy   the Python package (python/roughgas), for /usr/bin/python3
#   python3-pytest  its tests (tests/t_python.sh)
#   python3-matplotlib  the example of docs/python.md, run by those tests
#   python3-pandas  .to_pandas() of the tables, run by those tests
#   python3-h5py    roughgas.read_trajectory (tests/cli_h5md.sh)
#   python3-ase     ASE reading final.xyz (tests/cli_h5md.sh)
#   python3-setuptools, python3-venv  pip install of python/ into a venv
#                   (tests/t_pip.sh), with no download
#   g++             the C++ callers of the installed headers (t_install.sh)
# (tests/t_slurm.sh and tests/t_parallel.sh install slurm-wlm, munge and
# parallel themselves, only when they run.)
# Runs apt-get as root, or through sudo when not root.
set -eu
need=""
command -v gcc >/dev/null 2>&1 || need="$need gcc"
command -v make >/dev/null 2>&1 || need="$need make"
[ -f /usr/include/ini.h ] || need="$need libinih-dev"
[ -f /usr/include/hdf5/serial/hdf5.h ] || need="$need libhdf5-dev"
command -v h5dump >/dev/null 2>&1 || need="$need hdf5-tools"
command -v gnuplot >/dev/null 2>&1 || need="$need gnuplot-nox"
command -v pkg-config >/dev/null 2>&1 || need="$need pkg-config"
# Debian's python3, not a pyenv or venv python3 that may come first on PATH
for m in numpy pytest matplotlib pandas setuptools h5py ase; do
    /usr/bin/python3 -c "import $m" >/dev/null 2>&1 || need="$need python3-$m"
done
/usr/bin/python3 -c "import venv, ensurepip" >/dev/null 2>&1 || need="$need python3-venv"
command -v g++ >/dev/null 2>&1 || need="$need g++"
[ -z "$need" ] && exit 0
echo "roughgas: installing Debian packages:$need" >&2
if [ "$(id -u)" -eq 0 ]; then
    sudo=""
elif command -v sudo >/dev/null 2>&1; then
    sudo="sudo"
else
    echo "roughgas: need root (or sudo) to install:$need" >&2
    exit 1
fi
$sudo apt-get update -qq
# shellcheck disable=SC2086
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq $need >/dev/null
