"""Shared fixtures: the repository's paths and the command-line binary the tests compare with."""

import os
import pathlib
import shutil

import pytest
from hypothesis import settings

# No example database in the checkout: every run draws fresh examples (a failure prints the
# drawn case and its reproduction blob instead).
settings.register_profile("sordalen", database=None, print_blob=True)
settings.load_profile("sordalen")

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").rglob("*.toml"))


def sordalen_bin():
    """The `sordalen` binary: $SORDALEN_BIN, else target/debug or target/release of the
    repository (the main CI's test step builds target/debug/sordalen), else `sordalen` on PATH."""
    env = os.environ.get("SORDALEN_BIN")
    if env:
        return env
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "sordalen"
        if p.is_file() and os.access(p, os.X_OK):
            return str(p)
    return shutil.which("sordalen")


@pytest.fixture(scope="session")
def cli():
    path = sordalen_bin()
    if path is None:
        pytest.skip("no sordalen binary: set SORDALEN_BIN or build it (cargo build -p sordalen-cli)")
    if not os.path.isfile(path):
        pytest.fail(f"SORDALEN_BIN={path} does not exist")
    return path
