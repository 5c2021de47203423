"""Design studies on a Dask cluster: a study's shards as Dask tasks, merged into the frame
`touchdown.sweep` returns.

    from dask.distributed import Client
    import touchdown.dask
    frame = touchdown.dask.sweep("study.toml", Client("scheduler:8786"))

Each task is a pure function of the study and its shard's index: the study travels as its spec
and its base scenario's text (no file is read on a worker), and a task rerun after its worker
died gives the same rows. A task runs its landings on one thread, as Dask runs one task per
worker thread.
"""

from __future__ import annotations

from typing import Any, Optional

import touchdown


def sweep(spec: "touchdown.StudyLike", client: Any, shards: Optional[int] = None):
    """Run a study's landings as `shards` Dask tasks on `client` (default: four per worker
    thread, at most one per landing) and merge them: the same DataFrame as
    `touchdown.sweep`."""
    import pandas

    study = touchdown.study(spec)
    if shards is None:
        threads = sum(client.nthreads().values()) or 1
        shards = max(1, min(len(study), 4 * threads))
    if not isinstance(shards, int) or isinstance(shards, bool) or shards < 1:
        raise ValueError(f"shards: give a whole number 1 or more, got {shards!r}")
    keys = [f"touchdown-shard-{study.hash[:16]}-{k}-of-{shards}" for k in range(shards)]
    futures = client.map(_shard, [study] * shards, range(shards), [shards] * shards, key=keys)
    parts = client.gather(futures)
    return pandas.concat(parts, ignore_index=True)


def _shard(study: "touchdown.Study", k: int, n: int):
    """Shard `k` of `n` as a frame: its landings on one thread."""
    return touchdown._frame(study.run_shard(k, n, threads=1))
