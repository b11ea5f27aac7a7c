"""Shared fixtures: the command line built beside the package."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli_path():
    given = os.environ.get("SLEWSWAY_BIN")
    if given:
        return given
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "slewsway"
        if p.exists():
            return str(p)
    pytest.skip("the slewsway command line is not built (cargo build, or set SLEWSWAY_BIN)")


@pytest.fixture(scope="session")
def cli():
    path = cli_path()

    def run(*args, check=True):
        r = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"slewsway {' '.join(map(str, args))}: {r.stderr}")
        return r

    return run
