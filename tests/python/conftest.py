# Shared fixtures of the Python tests (run by ctest as `python_bindings`, with PYTHONPATH at the built module,
# T3TUNE_BINARY the built program and T3TUNE_SOURCE_DIR the source tree).
import contextlib
import os
import pathlib
import signal
import subprocess
import threading

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("T3TUNE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DATA_DIR = SOURCE_DIR / "tests" / "data"
DATASETS_DIR = SOURCE_DIR / "datasets"


@pytest.fixture(scope="session")
def binary():
    path = os.environ.get("T3TUNE_BINARY")
    if not path or not os.path.exists(path):
        pytest.fail("T3TUNE_BINARY must name the built t3tune program (ctest sets it)")
    return path


@pytest.fixture
def cli(binary, tmp_path):
    """Runs the program in tmp_path; returns the CompletedProcess (stdout/stderr as text)."""

    def run(*args, expect=0):
        p = subprocess.run([binary, *map(str, args)], cwd=tmp_path, capture_output=True, text=True)
        assert p.returncode == expect, f"t3tune {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
        return p

    return run


def cli_error_line(completed):
    """The one-line message the program printed for an InputError (after 't3tune: error: ')."""
    lines = [l for l in completed.stderr.splitlines() if l.startswith("t3tune: error: ")]
    assert len(lines) == 1, completed.stderr
    return lines[0][len("t3tune: error: "):]


def read_csv_columns(path):
    """A CSV written by the library as {name: float64 array} (numpy's parser rounds correctly, as strtod)."""
    with open(path) as f:
        lines = [l for l in f if l.strip() and not l.startswith("#")]
    names = lines[0].strip().split(",")
    values = np.array([[float(c) for c in l.strip().split(",")] for l in lines[1:]], dtype=np.float64)
    return {n: values[:, i].copy() for i, n in enumerate(names)}


@contextlib.contextmanager
def ctrl_c_after(seconds):
    """Sends SIGINT to this process (as Ctrl-C in a terminal) `seconds` after entering, from another thread."""
    timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
