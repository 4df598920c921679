"""Fixtures of the Python suite: the built CLI, the jammed packing of the `packings`
fixture, and a runner for the CLI (the reference every Python result is checked against)."""
import os
import subprocess

import pytest


def _env_path(name):
    value = os.environ.get(name)
    if not value:
        pytest.skip(f"{name} is not set (ctest sets it)")
    return value


@pytest.fixture(scope="session")
def cli():
    path = _env_path("JAMVIB_CLI")

    def run(*args, cwd=None):
        done = subprocess.run([path, *map(str, args), "--quiet"], cwd=cwd, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done

    return run


@pytest.fixture(scope="session")
def jammed_dump():
    return _env_path("JAMVIB_JAMMED_DUMP")


@pytest.fixture(scope="session")
def jammed(jammed_dump):
    import jamvib

    frames = list(jamvib.read_dump(jammed_dump))
    assert len(frames) == 1
    return frames[0]
