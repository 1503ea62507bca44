"""The example of docs/python.md runs as written (matplotlib, Agg) and
draws its figure."""
import os
import re
import subprocess
import sys


def test_docs_example(root, tmp_path):
    with open(os.path.join(root, "docs", "python.md")) as f:
        text = f.read()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "docs/python.md has no ```python block"
    code = blocks[0]
    assert 15 <= len(code.strip().split("\n")) <= 45
    script = tmp_path / "example.py"
    script.write_text(code)
    env = dict(os.environ, MPLBACKEND="Agg",
               PYTHONPATH=os.path.join(root, "python"),
               MPLCONFIGDIR=str(tmp_path / "mpl"))
    p = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "theta/T" in p.stdout
    pngs = [n for n in os.listdir(tmp_path) if n.endswith(".png")]
    assert pngs, "no figure written"
    with open(tmp_path / pngs[0], "rb") as f:
        assert f.read(4) == b"\x89PNG"


def test_docs_run_example(root, tmp_path):
    """The second example, a whole run in process with a progress
    callback, runs as written and prints the averages with their errors."""
    with open(os.path.join(root, "docs", "python.md")) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    assert len(blocks) >= 2 and "measure=True" in blocks[1]
    script = tmp_path / "run_example.py"
    script.write_text(blocks[1])
    env = dict(os.environ, PYTHONPATH=os.path.join(root, "python"))
    p = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    out = p.stdout.split("\n")
    assert out[0].startswith("warm-up ") and "measure 150/150" in out
    assert re.search(r"T = \S+ \+- \S+, theta/T = \S+ \+- \S+", p.stdout)
    assert [ln.split()[0] for ln in out[-3:-1]] == ["small", "big"]
    assert os.listdir(tmp_path) == ["run_example.py"]  # nothing written
