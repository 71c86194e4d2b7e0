"""`robustness` and `merge`: the sweep's three files byte for byte the command line's, and
shards merged to the bytes of the unsharded sweep; the merge's checks and the errors."""

import subprocess

import numpy as np
import pytest

import sordalen as so
from conftest import ROOT

POINT = ROOT / "scenarios" / "robustness_point.toml"
RUNS = 3  # per cell: 8 cells, 24 runs


@pytest.fixture(scope="module")
def whole():
    return so.robustness(POINT, runs=RUNS)


def test_the_sweep_is_byte_for_byte_the_cli(cli, whole, tmp_path):
    """Checks proofs/python.md §2: the sweep's runs.csv, cells.json and robustness.svg are byte for
    byte `sordalen robustness`'s.
    """
    out = tmp_path / "cli"
    subprocess.run(
        [cli, "robustness", str(POINT), "--runs", str(RUNS), "--out", str(out)],
        check=True,
        capture_output=True,
    )
    assert whole.runs_csv == (out / "runs.csv").read_text()
    assert whole.cells_json == (out / "cells.json").read_text()
    assert whole.svg == (out / "robustness.svg").read_text()


def test_shards_merge_to_the_unsharded_bytes(whole):
    """Checks proofs/python.md §2: 3 shards, merged in reverse order, give the unsharded sweep's
    bytes.
    """
    n = 3
    shards = [so.robustness(POINT, runs=RUNS, shard=(k, n)) for k in range(1, n + 1)]
    assert sum(len(s.runs["run"]) for s in shards) == len(whole.runs["run"]) == 8 * RUNS
    merged = so.merge(list(reversed(shards)))
    assert merged.shard is None
    assert merged.runs_csv == whole.runs_csv
    assert merged.cells_json == whole.cells_json
    assert merged.svg == whole.svg


def test_a_sweep_written_and_merged_from_directories(whole, tmp_path):
    """Checks proofs/python.md §2: shards written to directories merge from them to the unsharded
    bytes.
    """
    dirs = []
    for k in (1, 2):
        d = tmp_path / f"shard{k}"
        so.robustness(POINT, runs=RUNS, shard=(k, 2)).write(d)
        dirs.append(d)
    merged = so.merge(dirs)
    assert merged.cells_json == whole.cells_json and merged.runs_csv == whole.runs_csv


def test_the_runs_are_the_columns_of_runs_csv(whole):
    """Checks proofs/python.md §2: the runs' arrays are the columns of runs.csv."""
    r = whole.runs
    lines = whole.runs_csv.splitlines()
    header = lines[0].split(",")
    assert set(header) == set(r)
    for j, line in enumerate(lines[1:]):
        for name, field in zip(header, line.split(",")):
            value = r[name][j]
            if field == "":
                assert np.isnan(value), name
            elif field in ("true", "false"):
                assert bool(value) == (field == "true"), name
            else:
                assert float(value) == float(field), name
    assert len(whole.cells) == 8 and whole.header["runs_per_cell"] == RUNS


def test_merge_refuses_a_missing_or_repeated_shard():
    """Checks proofs/python.md §2: the merge refuses a missing or repeated shard and a shard of
    another sweep.
    """
    a = so.robustness(POINT, runs=1, shard=(1, 2))
    with pytest.raises(so.SordalenError, match="not the shards"):
        so.merge([a])
    with pytest.raises(so.SordalenError, match="given twice"):
        so.merge([a, a])
    other = so.robustness(POINT, runs=2, shard=(2, 2))
    with pytest.raises(so.SordalenError, match="another sweep"):
        so.merge([a, other])


def test_errors_name_the_argument():
    """Checks proofs/python.md §5: a bad shard or runs argument raises SordalenError naming it."""
    with pytest.raises(so.SordalenError, match=r"^shard"):
        so.robustness(POINT, runs=1, shard=(3, 2))
    with pytest.raises(so.SordalenError, match=r"^runs"):
        so.robustness(POINT, runs=0)
    with pytest.raises(so.SordalenError, match=r"robustness: missing"):
        so.robustness(ROOT / "scenarios" / "corridor.toml")
