"""Sweeps beyond one process: the batches of a sweep as dask.distributed tasks.

``address="local"`` starts a cluster of ``workers`` single-threaded processes on
this machine; any other value is the address of a running scheduler
(``tcp://host:8786``), whose workers must have this package installed. Each
batch is one task (:func:`sim.sweeps.runner.simulate_chunk`); rows are computed as in
the in-process run, so the results are identical.
"""
from __future__ import annotations

import numpy as np

from sim.run.options import RunOptions
from sim.sweeps.runner import assemble, chunks, simulate_chunk, work


def _client(address: str, workers: int):
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise ValueError("--dask needs dask.distributed: pip install 'heli3dof[distributed]'") from None
    if address == "local":
        if workers < 1:
            raise ValueError("--workers must be >= 1")
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        return Client(cluster), cluster
    return Client(address, timeout=30), None


def run_sweep_dask(opts: RunOptions, table: dict[str, np.ndarray], batch: int, address: str,
                   workers: int = 2, progress=None) -> dict[str, np.ndarray]:
    """Like :func:`sim.sweeps.runner.run_sweep`, with the batches run on a dask cluster."""
    from dask.distributed import as_completed

    plan = list(chunks(opts, table, batch))
    client, cluster = _client(address, workers)
    try:
        futures = {client.submit(simulate_chunk, o, over, rows, pure=False): (o, rows)
                   for o, over, rows in plan}
        parts = []
        for future in as_completed(futures):
            o, rows = futures[future]
            parts.append((rows, future.result()))
            if progress:
                progress.advance(work(o, rows))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return assemble(table, parts)
