"""The examples are the package's documentation: each runs, and the notebook executes with nbclient."""

import os
import pathlib
import subprocess
import sys

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def _run(*args, cwd):
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, cwd=cwd, env=env,
                          timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_fig5_writes_its_figure(tmp_path):
    out = tmp_path / "fig5.png"
    assert "wrote" in _run(EXAMPLES / "fig5.py", out, cwd=tmp_path)
    from matplotlib.image import imread

    image = imread(out)
    assert image.shape[:2] == (700, 1100)


def test_tune_gains_finds_a_best_point_that_the_sweep_agrees_with(tmp_path):
    out = _run(EXAMPLES / "tune_gains.py", "20", cwd=tmp_path)
    assert "best K = " in out and "mm.sweep agrees at all 16 points" in out


def test_the_notebook_executes(tmp_path):
    import nbformat
    from nbclient import NotebookClient

    notebook = nbformat.read(EXAMPLES / "notebook.ipynb", as_version=4)
    NotebookClient(notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    images = [o for c in notebook.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if "image/png" in o.get("data", {})]
    assert len(images) == 3, f"{len(images)} inline figures"
