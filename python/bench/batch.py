"""Benchmark (not a test): the batch point-law command over 1e5 poses against the Rust loop.

    python python/bench/batch.py [--poses 100000] [--rounds 201]

Each round times, back to back, `PointLaw.commands(poses)` (an (N, 3) array in, (N, 2) out,
called from Python) and the plain Rust loop of `PointLaw::command` over the same poses
(`sordalen._sordalen._rust_loop_seconds`, compiled in the same extension, so the same code and
flags), and the ratio of their throughputs; it prints the median ratio over the rounds, so that
the machine's changes of speed cancel out, with the machine it ran on. For scale it also times
the Python loop of `PointLaw.command` over the poses once.
"""

import argparse
import os
import platform
import statistics
import time

import numpy as np

import sordalen as so
from sordalen import _sordalen


def machine():
    cpu = platform.processor() or "?"
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} logical CPUs, {platform.system()} {platform.release()}, Python {platform.python_version()}, numpy {np.__version__}"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--poses", type=int, default=100_000)
    p.add_argument("--rounds", type=int, default=201)
    args = p.parse_args()

    rng = np.random.default_rng(1993)
    n = args.poses
    poses = np.column_stack(
        [rng.uniform(-2.0, 2.0, n), rng.uniform(-2.0, 2.0, n), rng.uniform(-np.pi, np.pi, n)]
    )
    law = so.PointLaw(so.Gains(1.35, 4.60), (0.0, 0.0, 0.0))
    law.commands(poses)  # warm up: page in the output, the code
    _sordalen._rust_loop_seconds(law, poses, 3)

    ratios, batch_times, rust_times = [], [], []
    for _ in range(args.rounds):
        start = time.perf_counter()
        law.commands(poses)
        batch = time.perf_counter() - start
        rust = _sordalen._rust_loop_seconds(law, poses, 1)
        batch_times.append(batch)
        rust_times.append(rust)
        ratios.append(rust / batch)  # throughput of the batch call / that of the Rust loop

    start = time.perf_counter()
    for row in poses:
        law.command(row)
    loop = time.perf_counter() - start

    med_b = statistics.median(batch_times)
    med_r = statistics.median(rust_times)
    print(f"machine: {machine()}")
    print(f"poses: {n}, rounds: {args.rounds}")
    print(f"Rust loop          median {med_r * 1e3:8.3f} ms  ({med_r / n * 1e9:6.1f} ns/pose)")
    print(f"PointLaw.commands  median {med_b * 1e3:8.3f} ms  ({med_b / n * 1e9:6.1f} ns/pose)")
    print(f"Python loop of PointLaw.command, once: {loop * 1e3:8.1f} ms  ({loop / n * 1e9:6.0f} ns/pose)")
    q = statistics.quantiles(ratios, n=10)
    print(
        f"throughput of the batch call / the Rust loop: median {statistics.median(ratios):.3f} "
        f"(10th-90th percentile {q[0]:.3f}-{q[-1]:.3f}); target >= 0.8"
    )


if __name__ == "__main__":
    main()
