"""Shared fixtures of the Python tests: the package of this tree (python/),
its build (build/libroughgas.so.0, build/roughgas, build/libroughgas.a) and
one small run directory with every file a run writes (and an analysis)."""
import os
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
BIN = os.environ.get("ROUGHGAS_BIN", os.path.join(ROOT, "build", "roughgas"))
os.environ["ROUGHGAS_BIN"] = BIN


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def binary():
    return BIN


@pytest.fixture(scope="session")
def run_dir(tmp_path_factory):
    """roughgas run --N 500 --warmup 20 --collisions 50 with snapshots, then
    roughgas analyse of it: every file a run directory can hold."""
    d = str(tmp_path_factory.mktemp("load") / "run")
    subprocess.run([BIN, "run", "--N", "500", "--warmup", "20",
                    "--collisions", "50", "--snapshot-every", "10",
                    "--out", d, "--quiet"], check=True,
                   stderr=subprocess.DEVNULL)
    subprocess.run([BIN, "analyse", d], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    return d
