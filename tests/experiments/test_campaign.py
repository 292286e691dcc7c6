"""Tests of rbctrl.experiments.campaign: seeding, executors (threads, Dask), the progress line."""

import dataclasses
import pickle
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from rbctrl.control.baselines import PAPER_K
from rbctrl.control.baselines import pd_gain as pd_gains
from rbctrl.core.threads import blas_threads
from rbctrl.experiments.campaign import (
    PlantSpec,
    cached_robot,
    run_campaign,
    sample_mass_plants,
    start_campaign,
    worker_pool,
)
from rbctrl.experiments.scenarios import run_monte_carlo


def _square(x):
    return x * x


def _worker_state(_):
    """What a worker holds before its job builds anything: BLAS threads, cached robots."""
    return blas_threads(), cached_robot.cache_info().currsize


def test_plants_are_seeded_per_plant(rr):
    """Plant i is the same whatever the number of plants drawn after it."""
    a, _ = sample_mass_plants(rr, 3, seed=7)
    b, _ = sample_mass_plants(rr, 6, seed=7)
    assert a == b[:3] and a != sample_mass_plants(rr, 3, seed=8)[0]
    s = np.array([[v for _, v in p.mass_scale] for p in b])
    assert np.all(np.abs(s - 1) < 0.06)


def test_plant_spec_pickles_and_builds(rr):
    """A PlantSpec survives pickling and rebuilds the perturbed masses."""
    spec = pickle.loads(pickle.dumps(PlantSpec.of(rr, mass_scale={"link2": 1.5})))
    assert spec.build().link_masses["link2"] == pytest.approx(1.5 * rr.link_masses["link2"])
    assert spec.nominal().build().link_masses == rr.link_masses


def test_results_are_in_job_order():
    """Results come back in job order on a thread pool with chunks."""
    with ThreadPoolExecutor(2) as ex:
        out = run_campaign(_square, range(10), executor=ex, chunksize=3, progress=False)
    assert out == [x * x for x in range(10)]


def test_progress_can_be_silenced(capsys):
    """A silenced campaign writes nothing; an enabled one reports its label and count."""
    with ThreadPoolExecutor(1) as ex:
        run_campaign(_square, range(2), executor=ex, progress=False, label="mc")
        assert capsys.readouterr().err == ""
        run_campaign(_square, range(2), executor=ex, progress=True, label="mc")
    err = capsys.readouterr().err
    assert "mc" in err and "2/2" in err


def test_monte_carlo_on_dask_equals_serial(rr):
    """A Monte Carlo campaign on a local Dask cluster equals a one-thread run exactly."""
    distributed = pytest.importorskip("distributed")
    gains = {"hinf": PAPER_K, "pd": pd_gains(2)}
    kw = dict(n_plants=3, seed=5, duration=0.2, keep_every=5)
    with ThreadPoolExecutor(1) as ex:
        serial = run_monte_carlo(rr, gains, executor=ex, **kw)
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as cluster:
        with distributed.Client(cluster) as client:
            dask = run_monte_carlo(rr, gains, executor=client.get_executor(), **kw)
    for name in gains:
        assert np.array_equal(serial.q[name], dask.q[name])
    assert serial.masses == dask.masses


def test_worker_pool_pins_blas_and_builds_the_robots_first(rr):
    """Every worker of the pool runs BLAS on one thread and holds the nominal robot in its
    cache before any job has run."""
    with worker_pool(2, robots=(PlantSpec.of(rr),)) as pool:
        out = run_campaign(_worker_state, range(4), executor=pool, progress=False)
    assert all(threads == 1 and cached >= 1 for threads, cached in out)


def test_monte_carlo_on_worker_processes_equals_serial(rr):
    """The default pool (two worker processes) and a one-thread run give the same Monte
    Carlo responses bit for bit, whatever the order in which the plants finish."""
    gains = {"hinf": PAPER_K, "pd": pd_gains(2)}
    kw = dict(n_plants=4, seed=11, duration=0.2, keep_every=5, progress=False)
    with ThreadPoolExecutor(1) as ex:
        serial = run_monte_carlo(rr, gains, executor=ex, **kw)
    pooled = run_monte_carlo(rr, gains, max_workers=2, **kw)
    for name in gains:
        assert np.array_equal(serial.q[name], pooled.q[name])
    # np.testing.assert_equal counts NaN == NaN (no workspace error in a joint-space step)
    np.testing.assert_equal(
        {n: dataclasses.asdict(m) for n, m in serial.metrics.items()},
        {n: dataclasses.asdict(m) for n, m in pooled.metrics.items()},
    )
    assert serial.masses == pooled.masses


def test_dask_executor_by_address_equals_serial(rr):
    """A campaign sent to a LocalCluster by its scheduler address equals a one-thread run."""
    distributed = pytest.importorskip("distributed")
    from rbctrl.experiments.dask_cluster import dask_executor

    gains = {"hinf": PAPER_K, "pd": pd_gains(2)}
    kw = dict(n_plants=3, seed=2, duration=0.2, keep_every=5)
    with ThreadPoolExecutor(1) as ex:
        serial = run_monte_carlo(rr, gains, executor=ex, **kw)
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as cluster:
        with dask_executor(cluster.scheduler_address) as ex:
            dask = run_monte_carlo(rr, gains, executor=ex, **kw)
    for name in gains:
        assert np.array_equal(serial.q[name], dask.q[name])
    assert serial.masses == dask.masses


def test_dask_executor_refuses_an_unreachable_address():
    """No scheduler at the address is an InvalidInputError naming it."""
    pytest.importorskip("distributed")
    from rbctrl.errors import InvalidInputError
    from rbctrl.experiments.dask_cluster import dask_executor

    with pytest.raises(InvalidInputError, match="127.0.0.1:9"):
        with dask_executor("tcp://127.0.0.1:9", timeout=1.0):
            pass


def _joint_count(spec):
    """The number of joints of the robot a worker rebuilds from ``spec``."""
    robot = spec.build()
    return robot.nv, tuple(robot.locked_joints), dict(robot.xacro_args)


def test_plant_spec_carries_locked_joints_and_xacro_args(tmp_path):
    """A worker process rebuilds the parent's robot: the locked joints and the xacro
    arguments travel with the spec (a xacro that needs an argument builds in the worker)."""
    from rbctrl.model.robot import Robot

    corpus = Path(__file__).resolve().parents[1] / "corpus" / "flexiv_rizon_xacro"
    xacro = corpus / "flexiv_description" / "urdf" / "rizon.urdf.xacro"
    robot = Robot.from_urdf(
        xacro, package_dirs=[corpus], xacro_args=["name:=rizon"], locked_joints=["joint7"]
    )
    spec = PlantSpec.of(robot, mass_scale={robot.links[0].link: 1.1})
    assert spec.locked_joints == ("joint7",) and spec.xacro_args == (("name", "rizon"),)
    with worker_pool(1, robots=(spec,)) as pool:
        out = run_campaign(_joint_count, [spec], executor=pool, progress=False)
    assert out == [(6, ("joint7",), {"name": "rizon"})]


def test_a_worker_that_cannot_build_its_robot_raises_the_error(tmp_path):
    """A robot the workers cannot rebuild raises the loader's RbctrlError in the parent,
    not a broken process pool."""
    from rbctrl.errors import RbctrlError

    spec = PlantSpec(urdf=str(tmp_path / "gone.urdf"))
    with pytest.raises(RbctrlError, match="gone.urdf"):
        run_campaign(_joint_count, [spec], max_workers=1, progress=False, robots=(spec,))


def _after(job):
    """Wait (at most 10 s) for the event of the job, then square its number."""
    event, x = job
    return x * x if event.wait(10) else None


def test_a_started_campaign_leaves_the_caller_free_until_its_result():
    """start_campaign returns while its jobs still wait for the caller (who sets their event
    afterwards), and result() then gives run_campaign's results in job order."""
    import threading

    event = threading.Event()
    with ThreadPoolExecutor(2) as ex:
        started = start_campaign(_after, [(event, x) for x in range(6)], executor=ex)
        event.set()  # had start_campaign waited for its jobs, they would have timed out
        assert started.result(progress=False) == [x * x for x in range(6)]
    assert start_campaign(_square, []).result() == []


def test_a_started_monte_carlo_equals_the_run(rr):
    """start_monte_carlo(...).result() is run_monte_carlo's result, array for array."""
    from rbctrl.experiments.montecarlo import start_monte_carlo

    g = {"hinf": PAPER_K, "pd": pd_gains(2)}
    kw = dict(n_plants=2, duration=0.05, seed=4)
    with ThreadPoolExecutor(1) as ex:
        a = run_monte_carlo(rr, g, executor=ex, **kw)
        b = start_monte_carlo(rr, g, executor=ex, **kw).result()
    np.testing.assert_equal(a.to_dict(), b.to_dict())
    assert a.masses == b.masses
    for name in a.q:
        assert np.array_equal(a.q[name], b.q[name])
