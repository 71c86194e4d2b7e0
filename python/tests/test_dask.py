"""The shards of a sweep as tasks on Dask (a LocalCluster of two worker processes) merged to the
bytes of the unsharded sweep, with the example's own code (examples/dask_sweep.py)."""

import importlib.util

import pytest

import sordalen as so
from conftest import ROOT

distributed = pytest.importorskip("dask.distributed")

spec = importlib.util.spec_from_file_location(
    "dask_sweep", ROOT / "python" / "examples" / "dask_sweep.py"
)
dask_sweep = importlib.util.module_from_spec(spec)
spec.loader.exec_module(dask_sweep)

POINT = ROOT / "scenarios" / "robustness_point.toml"


def test_dask_shards_merge_to_the_unsharded_bytes(tmp_path):
    """Checks proofs/python.md §2: 4 shards run as Dask tasks on 2 worker processes merge to the
    unsharded sweep's bytes.
    """
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        merged = dask_sweep.sharded_sweep(client, POINT, shards=4, runs=3)
    whole = so.robustness(POINT, runs=3)
    assert merged.runs_csv == whole.runs_csv
    assert merged.cells_json == whole.cells_json
    assert merged.svg == whole.svg
