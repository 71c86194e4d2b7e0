"""A robustness sweep run as shards on Dask and merged, byte for byte the unsharded sweep.

    python python/examples/dask_sweep.py scenarios/robustness_point.toml --shards 8 --out out/dask
    python python/examples/dask_sweep.py SCENARIO --scheduler tcp://HOST:8786 --shards 64

Without --scheduler it starts a LocalCluster on this machine; with one it submits to that
cluster (the workers need `pip install ./python`, nothing else: the scenario travels as text).
Each task runs one shard k/n (`sordalen.robustness(..., shard=(k, n))`, the runs j with
j mod n = k - 1, in parallel on the worker's cores) and returns a picklable `Sweep`; the client
merges them with `sordalen.merge`, which checks that every shard came once, as
`sordalen robustness merge` does.
"""

import argparse
import pathlib

import sordalen


def sharded_sweep(client, scenario, *, shards, runs=None):
    """The sweep of `scenario` (a path) in `shards` tasks on the Dask `client`, merged."""
    path = pathlib.Path(scenario)
    text = path.read_text(encoding="utf-8")  # the workers need not see the file
    futures = [
        client.submit(
            sordalen.robustness,
            text,
            runs=runs,
            shard=(k, shards),
            name=path.name,  # the name cells.json records, as for the file itself
            pure=False,
            key=f"sordalen-shard-{k}-of-{shards}",
        )
        for k in range(1, shards + 1)
    ]
    return sordalen.merge(client.gather(futures))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario")
    p.add_argument("--shards", type=int, default=4)
    p.add_argument("--runs", type=int, default=None, help="runs per cell (default: the file's)")
    p.add_argument("--scheduler", default=None, help="a Dask scheduler address (default: a LocalCluster)")
    p.add_argument("--out", default="out/dask", help="where to write runs.csv, cells.json, robustness.svg")
    args = p.parse_args()

    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client = Client(args.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(processes=True, threads_per_worker=1)
        client = Client(cluster)
    try:
        merged = sharded_sweep(client, args.scenario, shards=args.shards, runs=args.runs)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    merged.write(args.out)
    print(merged.table, end="")
    print(f"merged {args.shards} shards into {args.out}")


if __name__ == "__main__":
    main()
