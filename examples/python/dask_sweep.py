"""A mimic sweep as Dask tasks: one task per random teacher, on any Dask cluster.

Locally (a LocalCluster of two worker processes):

    python examples/python/dask_sweep.py --n 3,6,13 --count 50 --seed 0 --out rows.csv

On a cluster, pass its scheduler (Kubernetes via dask-kubernetes, Slurm via dask-jobqueue, …):

    python examples/python/dask_sweep.py --scheduler tcp://scheduler:8786 --n 13 --count 10000

The rows, and the CSV, are exactly those of `mimic sweep` with the same --n, --count and --seed:
the teachers and their seeds come from `mimic.sweep_teachers`, each row from
`mimic.sweep_teacher`, the file from `mimic.sweep_csv`.
"""
import argparse

import mimic
from dask.distributed import Client, LocalCluster


def rows(client, sizes, count, seed):
    """Every teacher's row, computed on the cluster, in `mimic sweep`'s order."""
    teachers = mimic.sweep_teachers(sizes, count, seed)
    futures = client.map(lambda t: mimic.sweep_teacher(*t), teachers, pure=False)
    return client.gather(futures)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", default="3,6,13")
    p.add_argument("--count", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=2, help="local worker processes")
    p.add_argument("--scheduler", help="address of an existing Dask scheduler")
    p.add_argument("--out", default="dask_sweep.csv")
    a = p.parse_args()
    sizes = [int(v) for v in a.n.split(",")]
    if a.scheduler:
        client = Client(a.scheduler)
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True)
        client = Client(cluster)
    with client:
        text = mimic.sweep_csv(rows(client, sizes, a.count, a.seed))
    with open(a.out, "w") as f:
        f.write(text)
    print(f"{text.count(chr(10)) - 1} rows written to {a.out}")


if __name__ == "__main__":
    main()
