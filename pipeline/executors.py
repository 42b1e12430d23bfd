"""Map a function over chunks of work: a local process pool, or Dask distributed.

No home-made scheduler: ``concurrent.futures`` locally, ``distributed.Client`` beyond one
machine (``executor=dask executor.address=tcp://host:8786``).  Results come back in input
order whatever order the workers finish in, so a sweep is reproducible.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import os
from typing import Any, Callable, Iterator, Mapping, Sequence

from tqdm.auto import tqdm


@contextlib.contextmanager
def _dask_client(address: str | None, n_workers: int) -> Iterator[Any]:
    from distributed import Client, LocalCluster

    if address:
        with Client(address) as client:
            yield client
    else:
        with LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            yield client


def map_chunks(fn: Callable[..., Any], chunks: Sequence[Any], executor: Mapping[str, Any] | None = None, *,
               args: tuple = (), desc: str = "chunks", progress: bool = True) -> list[Any]:
    """``[fn(chunk, *args) for chunk in chunks]``, run by the configured executor.

    Parameters
    ----------
    fn : callable
        Module-level function (it is pickled to the workers).
    chunks : sequence
        Work items.
    executor : mapping
        ``{"kind": "local", "n_workers": N}`` (N = 1 runs in this process) or
        ``{"kind": "dask", "address": "tcp://...", "n_workers": N}``; ``address: null``
        starts a LocalCluster for the call.
    args : tuple
        Extra arguments passed to every call.
    """
    ex = dict(executor or {"kind": "local", "n_workers": 1})
    kind = ex.get("kind", "local")
    n = max(1, int(ex.get("n_workers") or os.cpu_count() or 1))
    bar = tqdm(total=len(chunks), desc=desc, disable=not progress, leave=False)
    results: list[Any] = [None] * len(chunks)
    try:
        if kind == "local" and (n == 1 or len(chunks) <= 1):
            for i, c in enumerate(chunks):
                results[i] = fn(c, *args)
                bar.update()
        elif kind == "local":
            with cf.ProcessPoolExecutor(max_workers=n) as pool:
                futs = {pool.submit(fn, c, *args): i for i, c in enumerate(chunks)}
                for f in cf.as_completed(futs):
                    results[futs[f]] = f.result()
                    bar.update()
        elif kind == "dask":
            from distributed import as_completed

            with _dask_client(ex.get("address"), n) as client:
                shared = [client.scatter(a, broadcast=True) for a in args]
                futs = client.map(fn, list(chunks), *[[s] * len(chunks) for s in shared], pure=False)
                index = {f.key: i for i, f in enumerate(futs)}
                for f in as_completed(futs):
                    results[index[f.key]] = f.result()
                    bar.update()
        else:
            raise ValueError(f"executor.kind must be 'local' or 'dask', got {kind!r}")
    finally:
        bar.close()
    return results
