"""Shared helpers of the Python tests: the programs ctest passes in the environment
(SAFEDOCK_CLI: the safedock command; SAFEDOCK_ENV_REFERENCE: the C++ truth of the
environment tests) and scratch folders."""

import os
import subprocess
import tempfile


def program(variable):
    """The path in environment variable `variable` (set by tests/python/CMakeLists.txt)."""
    path = os.environ.get(variable)
    if not path or not os.path.exists(path):
        raise RuntimeError(f"{variable} is not set to an existing program (run the tests through ctest)")
    return path


def run(args, **kwargs):
    """Runs `args`; raises with its output if it fails; returns its stdout."""
    done = subprocess.run(args, capture_output=True, text=True, **kwargs)
    if done.returncode != 0:
        raise RuntimeError(f"{args} failed ({done.returncode}):\n{done.stdout}\n{done.stderr}")
    return done.stdout


class TempFolder:
    """A fresh folder, removed with its contents at the end of a `with` block."""

    def __enter__(self):
        self._folder = tempfile.TemporaryDirectory(prefix="safedock_py_")
        return self._folder.name

    def __exit__(self, *exc):
        self._folder.cleanup()
