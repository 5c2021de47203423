"""`touchdown.dask.sweep` on a local cluster of two worker processes: the frame of
`touchdown.sweep`, also when a worker is killed in the middle of the study."""

import os
import signal

import pandas
import pytest

import touchdown
import touchdown.dask

distributed = pytest.importorskip("distributed")

SPEC = {
    "sampling": "grid",
    "axis": [
        {"key": "aircraft.sink_speed", "start": 1.0, "stop": 4.0, "count": 40},
        {"key": "control.yield_stress", "start": 0.0, "stop": 5e4, "count": 25},
    ],
}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    with distributed.Client(cluster) as client:
        yield client
    cluster.close()


def test_a_dask_study_is_the_local_study(client):
    expected = touchdown.sweep(SPEC)
    pandas.testing.assert_frame_equal(touchdown.dask.sweep(SPEC, client), expected)
    pandas.testing.assert_frame_equal(touchdown.dask.sweep(SPEC, client, shards=3), expected)
    with pytest.raises(ValueError, match="shards"):
        touchdown.dask.sweep(SPEC, client, shards=0)


def test_a_worker_killed_mid_study_changes_nothing(client):
    spec = dict(SPEC, axis=[dict(SPEC["axis"][0], count=160), SPEC["axis"][1]])
    expected = touchdown.sweep(spec)
    study = touchdown.study(spec)
    shards = 40
    keys = [f"killed-{study.hash[:16]}-{k}" for k in range(shards)]
    futures = client.map(
        touchdown.dask._shard, [study] * shards, range(shards), [shards] * shards, key=keys
    )
    done = distributed.wait(futures, return_when="FIRST_COMPLETED").done
    assert len(done) < shards
    pids = client.run(os.getpid)
    busy = [w for w, tasks in client.processing().items() if tasks]
    assert busy, "no worker was running a shard"
    os.kill(pids[busy[0]], signal.SIGKILL)
    frame = pandas.concat(client.gather(futures), ignore_index=True)
    pandas.testing.assert_frame_equal(frame, expected)
    # The nanny restarted the killed worker.
    client.wait_for_workers(2, timeout=60)
    assert pids[busy[0]] not in client.run(os.getpid).values()
