"""Shared helpers: the command line to compare with (``MECANUM_MRAC_BIN``, set by ``tests/python.rs``; else the
debug build beside this checkout)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    """Runs ``mecanum-mrac ARGS`` and returns the completed process (check=False)."""
    binary = os.environ.get("MECANUM_MRAC_BIN") or str(ROOT / "target" / "debug" / "mecanum-mrac")
    if not os.path.exists(binary):
        pytest.fail(f"the command line is not built at {binary}: run `cargo build` or set MECANUM_MRAC_BIN")

    def run(*args, check=True):
        done = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"mecanum-mrac {' '.join(map(str, args))}: exit {done.returncode}\n{done.stderr}")
        return done

    return run


def read_csv(path):
    """A CSV of numbers as name → list of floats (Python's float() reads the shortest round-trip text exactly)."""
    lines = pathlib.Path(path).read_text().splitlines()
    names = lines[0].split(",")
    rows = [[float(c) for c in line.split(",")] for line in lines[1:] if line]
    return {name: [row[i] for row in rows] for i, name in enumerate(names)}
