"""Campaigns over many plants on any ``concurrent.futures.Executor`` (processes or Dask).

A campaign is a module-level (picklable) task function applied to a list of jobs. Robots
travel as :class:`PlantSpec` values (URDF path, package dirs, tip and a perturbation), are
rebuilt in the worker and cached per process. Every job carries its own child of
``np.random.SeedSequence(seed).spawn(n)``, so results do not depend on the executor, the
number of workers or the completion order; they are returned in job order.

The local default is :func:`worker_pool`: one process per core, each started (forked)
once with an initializer that pins BLAS to one thread (one busy worker per core already uses
every core; a threaded BLAS on top would oversubscribe them) and builds the campaign's robots
into the per-process cache, so no job pays the URDF parse and only the small job and result
values are pickled per job. A user who outgrows one machine passes a Dask
``distributed.Client(...).get_executor()`` unchanged.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, replace

import numpy as np

from rbctrl.core.checks import finite_scalar
from rbctrl.core.progress import Progress
from rbctrl.core.threads import pin_blas_to_one_thread
from rbctrl.errors import InvalidInputError

__all__ = [
    "Campaign",
    "PlantSpec",
    "cached_robot",
    "run_campaign",
    "sample_mass_plants",
    "start_campaign",
    "worker_pool",
]


@dataclass(frozen=True)
class PlantSpec:
    """A picklable description of a (perturbed) robot.

    Attributes:
        urdf: URDF, xacro or MJCF path. package_dirs: Package folders. tip: End-effector
        frame. name: Robot name. mass_scale, damping, friction: ``(name, value)`` pairs
        passed to :meth:`Robot.perturbed` (link mass factor, viscous [N·m·s/rad],
        Coulomb [N·m]). locked_joints: The joints locked by the reduction to the chain
        (``None``: the loader's default). xacro_args: ``(name, value)`` arguments of a
        xacro source.

    A worker rebuilds the robot from these fields alone, so every option that shaped the
    parent's model (the locked joints, the xacro arguments) travels with the spec.
    """

    urdf: str
    package_dirs: tuple[str, ...] = ()
    tip: str | None = None
    name: str | None = None
    mass_scale: tuple[tuple[str, float], ...] = ()
    damping: tuple[tuple[str, float], ...] = ()
    friction: tuple[tuple[str, float], ...] = ()
    locked_joints: tuple[str, ...] | None = None
    xacro_args: tuple[tuple[str, str], ...] = ()

    @classmethod
    def of(cls, robot, **perturbation: Mapping[str, float]) -> PlantSpec:
        """The spec of ``robot`` with an optional perturbation (``mass_scale=…`` etc.)."""
        pert = {
            k: tuple(sorted((str(a), float(b)) for a, b in v.items()))
            for k, v in perturbation.items()
        }
        return cls(
            urdf=str(robot.urdf_path),
            package_dirs=tuple(str(p) for p in robot.package_dirs),
            tip=robot.tip,
            name=robot.name,
            locked_joints=tuple(robot.locked_joints),
            xacro_args=tuple(sorted(robot.xacro_args.items())),
            **pert,
        )

    def nominal(self) -> PlantSpec:
        """The same robot without perturbation."""
        return replace(self, mass_scale=(), damping=(), friction=())

    def build(self):
        """The :class:`~rbctrl.model.robot.Robot` (nominal cached per process, then perturbed)."""
        robot = cached_robot(
            self.urdf,
            self.package_dirs,
            self.tip,
            self.name,
            self.locked_joints,
            self.xacro_args,
        )
        if not (self.mass_scale or self.damping or self.friction):
            return robot
        return robot.perturbed(
            mass_scale=dict(self.mass_scale),
            damping=dict(self.damping),
            friction=dict(self.friction),
        )


@functools.lru_cache(maxsize=8)
def cached_robot(
    urdf: str,
    package_dirs: tuple[str, ...],
    tip,
    name,
    locked_joints: tuple[str, ...] | None = None,
    xacro_args: tuple[tuple[str, str], ...] = (),
):
    """Load a robot once per process."""
    from rbctrl.model.robot import Robot

    return Robot.from_urdf(
        urdf,
        package_dirs=list(package_dirs) or None,
        tip=tip,
        name=name,
        locked_joints=None if locked_joints is None else list(locked_joints),
        xacro_args=dict(xacro_args) or None,
    )


def sample_mass_plants(
    robot, n: int, *, spread: float = 0.01, distribution: str = "normal", seed=0
) -> tuple[list[PlantSpec], list[np.random.SeedSequence]]:
    """``n`` plants with every massive link's mass scaled by an independent factor.

    ``distribution="normal"``: s ~ N(1, spread²); ``"uniform"``: s ~ U(1 − spread,
    1 + spread). Plant i draws from child i of ``SeedSequence(seed).spawn(n)``; the
    children are returned too (to seed each plant's simulation noise).
    """
    if int(n) != n or n < 1:
        raise InvalidInputError(f"n must be a positive integer, got {n!r}", value=n)
    spread = finite_scalar(spread, "spread", low=0.0, high=0.5)
    if distribution not in ("normal", "uniform"):
        raise InvalidInputError(f"unknown distribution {distribution!r}", value=distribution)
    root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    children = root.spawn(int(n))
    links = [lp.link for lp in robot.links]
    specs = []
    for child in children:
        rng = np.random.default_rng(child.spawn(1)[0])
        if distribution == "normal":
            s = 1.0 + spread * rng.standard_normal(len(links))
        else:
            s = rng.uniform(1.0 - spread, 1.0 + spread, len(links))
        specs.append(PlantSpec.of(robot, mass_scale=dict(zip(links, s.tolist()))))
    return specs, children


#: The error a worker's initializer met (raised by its first task, so that the parent sees
#: the error itself instead of a broken pool).
_INIT_ERROR: list[BaseException] = []


def _run_chunk(task: Callable, jobs: Sequence) -> list:
    if _INIT_ERROR:
        raise _INIT_ERROR[0]
    return [task(job) for job in jobs]


def _init_worker(robots: tuple[PlantSpec, ...]) -> None:
    """Worker initializer: BLAS on one thread, the nominal robots built into the cache."""
    pin_blas_to_one_thread()
    try:
        for spec in robots:
            spec.nominal().build()
    except Exception as exc:  # an initializer that raises breaks the whole pool
        _INIT_ERROR.append(exc)


def worker_pool(max_workers: int | None = None, *, robots: Sequence[PlantSpec] = ()):
    """A process pool for campaigns: ``max_workers`` processes (default: one per core), each
    with BLAS pinned to one thread and the nominal robots of ``robots`` already built.

    Use it as a context manager and pass it as ``executor=`` to several campaigns to pay the
    start of the workers once.
    """
    workers = int(max_workers or os.cpu_count() or 1)
    if workers < 1:
        raise InvalidInputError(f"max_workers must be >= 1, got {max_workers!r}")
    return ProcessPoolExecutor(
        max_workers=workers, initializer=_init_worker, initargs=(tuple(robots),)
    )


class Campaign:
    """A campaign whose jobs are submitted and running: :meth:`result` waits for them.

    Made by :func:`start_campaign`. Between the two calls the caller's thread is free (the
    default pool's workers run the jobs), so other work of the same run overlaps them.
    """

    def __init__(self, executor: Executor | None, own: bool, futures: dict, sizes: list) -> None:
        self._executor, self._own, self._futures, self._sizes = executor, own, futures, sizes

    def cancel(self) -> None:
        """Cancel the jobs not yet started (and shut the default pool down)."""
        for fut in self._futures:
            fut.cancel()
        if self._own and self._executor is not None:
            self._executor.shutdown(wait=False, cancel_futures=True)

    def result(self, *, progress: bool | None = None, label: str = "campaign") -> list:
        """The results in job order (the first job's error is raised here)."""
        if not self._sizes:
            return []
        jobs = sum(self._sizes)
        bar, done = Progress(label, enabled=progress, unit="job"), 0
        out: list = [None] * len(self._sizes)
        try:
            for fut in as_completed(self._futures):
                i = self._futures[fut]
                out[i] = fut.result()
                done += self._sizes[i]
                bar(done, jobs)
        finally:
            if self._own and self._executor is not None:
                self._executor.shutdown(wait=True, cancel_futures=True)
        return [r for chunk in out for r in chunk]


def start_campaign(
    task: Callable,
    jobs: Sequence,
    *,
    executor: Executor | None = None,
    max_workers: int | None = None,
    chunksize: int = 1,
    robots: Sequence[PlantSpec] = (),
) -> Campaign:
    """Submit every job of :func:`run_campaign` (same arguments) and return at once.

    The default pool's workers are forked here, in the calling thread, at the first
    submission (before the pool starts its own threads).
    """
    jobs = list(jobs)
    if int(chunksize) != chunksize or chunksize < 1:
        raise InvalidInputError(f"chunksize must be a positive integer, got {chunksize!r}")
    chunks = [jobs[i : i + chunksize] for i in range(0, len(jobs), int(chunksize))]
    if not chunks:
        return Campaign(None, False, {}, [])
    own = executor is None
    if executor is None:
        executor = worker_pool(min(max_workers or os.cpu_count() or 1, len(chunks)), robots=robots)
    try:
        submit = executor.submit
        futures = {submit(_run_chunk, task, c): i for i, c in enumerate(chunks)}
    except BaseException:
        if own:
            executor.shutdown(wait=True, cancel_futures=True)
        raise
    return Campaign(executor, own, futures, [len(c) for c in chunks])


def run_campaign(
    task: Callable,
    jobs: Sequence,
    *,
    executor: Executor | None = None,
    max_workers: int | None = None,
    chunksize: int = 1,
    progress: bool | None = None,
    label: str = "campaign",
    robots: Sequence[PlantSpec] = (),
) -> list:
    """Apply the module-level function ``task`` to every job; results in job order.

    Args:
        task: Picklable function job → result.
        jobs: Picklable job descriptions (each carrying its own seed).
        executor: Any ``concurrent.futures.Executor`` (e.g. Dask's
            ``client.get_executor()``). Default: a :func:`worker_pool` of ``max_workers``
            processes (all local cores), created and shut down here.
        chunksize: Jobs per submitted task (amortises scheduling of short jobs).
        progress: Show a progress bar on stderr (``None``: only on a terminal; see
            :func:`rbctrl.core.progress.progress_enabled`).
        robots: Robots the jobs build (their nominal models are built once per worker of
            the default pool).
    """
    started = start_campaign(
        task, jobs, executor=executor, max_workers=max_workers, chunksize=chunksize, robots=robots
    )
    return started.result(progress=progress, label=label)
