"""``rbctrl demo``: the paper's whole case study, end to end, into one folder.

Table 1 → Monte Carlo → Tables 2–4 → polytope and coverage → K and γ with the
certificate → PD and the paper's K → the four experiments → figures → ``report.html``,
``animation.html``, ``results.json``, ``design.json``, ``figures/*.png``.

One pool of worker processes serves the run: while the design runs here, the workers run
the baselines' experiments (their gains do not depend on the design,
:mod:`rbctrl.pipeline.early_runs`); then they run rbctrl's Monte Carlo plants and read the
written design.json back with every claim re-verified (:func:`verify_design_file`) while
this process runs rbctrl's step, circle and disturbance and writes the animation, the
figures being drawn beside it (forked children, :class:`~rbctrl.pipeline.results_files.
PendingFigures`).
``demo.json`` records the wall and CPU time of each stage (:class:`StageClock`).
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from concurrent.futures import Executor
from contextlib import ExitStack
from functools import partial
from pathlib import Path

import numpy as np

from rbctrl.control.baselines import baseline_ks, is_paper_arm
from rbctrl.control.paper import TABLE2, TABLE3
from rbctrl.core.io import read_json, write_json
from rbctrl.errors import DesignFileError, RbctrlError
from rbctrl.experiments.campaign import PlantSpec, worker_pool
from rbctrl.experiments.options import ExperimentOptions
from rbctrl.files.design_file import LoadedDesign, load_design, read_design_json
from rbctrl.files.schema import check_schema
from rbctrl.model.robot import Robot
from rbctrl.pipeline.animate import run_animate
from rbctrl.pipeline.design import DesignRun, run_design
from rbctrl.pipeline.early_runs import start_early
from rbctrl.pipeline.simulate import SimulationRun, run_simulate
from rbctrl.pipeline.uncertainty import UncertaintyLike, UncertaintyResult, run_uncertainty
from rbctrl.report.experiments import claims_section, experiments_section, pickup_section
from rbctrl.report.html import Section, write_report
from rbctrl.report.sections import body_sections
from rbctrl.report.summary import summary_items
from rbctrl.synthesis.options import SynthesisOptions
from rbctrl.uncertainty.options import QUICK_SAMPLING, SamplingOptions

__all__ = ["run_demo"]

DEPARTURES = [
    "Polytope: the paper's two vertices (Eqs. 37–38, element-wise max and min) contain "
    "none of the sampled models; rbctrl's default is a box over the entries of (η, φ) "
    "that vary, which contains them (coverage above).",
    "LMI: Eq. (35) with C = I, D = 0 has no finite optimum (γ → 0 only as ‖K‖ → ∞); "
    "rbctrl adds a control penalty z = [x; ρu] and Chilali–Gahinet pole regions.",
]


def _spread(bounds: dict) -> np.ndarray:
    return np.asarray(bounds["max"], dtype=float) - np.asarray(bounds["min"], dtype=float)


def tables_departure(bounds: dict) -> str:
    """The sentence on Tables 2-3, with the ratios measured in this run (RR arm only).

    η: the median over entries of (our spread of η − I) / (Table 2's spread); λ: our
    largest |λ| [rad/s²] over Table 3's largest |entry|, as an order of magnitude.
    """
    eta = _spread(bounds["eta"]) / np.maximum(_spread(TABLE2), 1e-300)
    lam = np.max(np.abs([bounds["lambda"]["min"], bounds["lambda"]["max"]]))
    lam_paper = np.max(np.abs([TABLE3["min"], TABLE3["max"]]))
    orders = np.log10(lam / lam_paper)
    return (
        f"Tables 2–3: with Eq. (15) read literally (ξ standard normal) η spreads "
        f"{np.median(eta[_spread(TABLE2) > 0]):.2g}x as wide as Table 2 (median over entries) "
        f"and max|λ| = max|M⁻¹ (h − ĥ)| is {orders:.2g} orders of magnitude above "
        f"Table 3's; the 'paper reading' columns (σ as a bound; gravity-only torque "
        f"without M⁻¹) reproduce them."
    )


def _say(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


class StageClock:
    """Wall time and this process's CPU time [s] of each stage of a run, in order (the CPU
    of worker processes, e.g. the Monte Carlo plants, is not counted)."""

    def __init__(self) -> None:
        self.stages: dict[str, dict[str, float]] = {}
        self._wall, self._cpu = time.perf_counter(), time.process_time()

    def lap(self, name: str) -> None:
        """Close the stage ``name`` (it began at the previous lap, or at the start)."""
        wall, cpu = time.perf_counter(), time.process_time()
        self.stages[name] = {"wall_s": wall - self._wall, "cpu_s": cpu - self._cpu}
        self._wall, self._cpu = wall, cpu


def run_demo(
    *,
    robot: Robot | str = "rr_planar",
    quick: bool = False,
    out: str | os.PathLike[str] = "rbctrl-out",
    seed: int = 0,
    executor: Executor | None = None,
    uncertainty: UncertaintyLike = None,
) -> Path:
    """Run the case study and write the report folder; returns the folder.

    ``uncertainty`` is an uncertainty TOML (e.g. ``urdf/ur5.payload.toml``, a 0–3 kg
    payload) or a spec; by default the file beside the URDF, else 1 % on every mass."""
    quick = quick or bool(os.environ.get("RBCTRL_QUICK"))
    out = Path(out)
    t0 = time.perf_counter()
    clock = StageClock()
    sampling = (QUICK_SAMPLING if quick else SamplingOptions()).with_seed(seed)
    _say(
        f"[1/5] Monte Carlo of the error models: {sampling.n_parameters} parameter samples x "
        f"{sampling.n_states} states"
    )
    unc = run_uncertainty(robot, uncertainty=uncertainty, sampling=sampling, verbose=True)
    clock.lap("uncertainty")
    is_rr = is_paper_arm(unc.robot)
    options = ExperimentOptions(plants=6 if quick else 20, seed=seed, quick=quick)
    # the package folders this run was given (on the command line) may be read back
    dirs = [str(d) for d in unc.robot.package_dirs]
    with ExitStack() as stack:
        if executor is None:  # one pool: baselines, Monte Carlo plants, the file's check
            executor = stack.enter_context(worker_pool(robots=(PlantSpec.of(unc.robot),)))
        # the baselines do not depend on the design: their experiments run in the workers
        # while the design runs here (run_simulate merges them with rbctrl's K)
        early = start_early(unc.robot, baseline_ks(unc.robot), options, executor)
        stack.callback(early.cancel)  # a failing run does not wait for them (no-op when done)
        _say("[2/5] polytope and robust H-infinity synthesis (LMI)")
        design = run_design(
            unc.robot, unc=unc, synthesis=SynthesisOptions(quick=quick), out=out / "design.json"
        )
        clock.lap("design")
        _say(design.summary())
        _say("[3/5] experiments: step, circle, disturbance, Monte Carlo")
        # design.json is read back and re-verified (load_design) in a worker while the
        # experiments run here on the gains it holds; a file it refuses stops the demo below
        verdict = executor.submit(verify_design_file, str(out / "design.json"), dirs)
        sim = run_simulate(
            _written_design(out / "design.json", unc.robot),
            options=options,
            out=out,
            verbose=True,
            executor=executor,
            early=early,
            wait_figures=False,  # drawn beside this process until the report needs them
        )
        if sim.figures is not None:
            stack.callback(sim.figures.cancel)  # no-op once waited for
        if unc.spec.payload is not None:  # γ against the payload mass, rbctrl's K and PD
            from rbctrl.experiments.payload_sweep import payload_sweep, plot_payload_sweep

            res = design.result
            gains = {k: v for k, v in sim.design.gains.items() if k in ("hinf", "pd")}
            sweep = payload_sweep(
                unc.robot, unc.spec, gains, gamma=res.gamma, weights=res.weights, seed=seed
            )  # the same seed as every other draw of this run
            png = out / "figures" / "payload_sweep.png"
            if sim.figures is not None:  # drawn beside this process, like the others
                sim.figures.start(partial(_drawn, plot_payload_sweep, sweep, png))
            else:
                plot_payload_sweep(sweep, png)
        clock.lap("simulation")
        _say("[4/5] animation")
        anim = run_animate(out, out / "animation.html", design=sim.design)
        clock.lap("animation")
        sim.wait_figures()
        clock.lap("figures (wait)")
        refused = verdict.result()
        clock.lap("design file check (wait)")
    if refused is not None:
        raise DesignFileError(refused)
    _say("[5/5] report")
    sections = _sections(unc, design, sim, is_rr, out)
    summary = summary_items(
        design,
        sim,
        read_json(out / "design.json", what="design file"),
        time.perf_counter() - t0,
        quick,
    )
    write_report(
        out / "report.html",
        f"rbctrl report — robust H∞ computed torque, {unc.robot.name}",
        sections,
        summary=summary,
        animation="animation.html",
    )
    clock.lap("report")
    stages = {**clock.stages, "simulation_parts_wall_s": sim.seconds}
    write_json(
        out / "demo.json",
        {"summary": summary, "animation_bytes": anim.size_bytes, "stages": stages},
    )
    _say(f"done in {time.perf_counter() - t0:.1f} s")
    return out


def verify_design_file(path: str, package_dirs: list[str]) -> str | None:
    """Read a design file back as ``rbctrl simulate`` would (:func:`load_design`: schema,
    robot, every claim recomputed): None if it holds, else the line that refuses it
    (module-level and returning a string, so that a worker process can run it)."""
    try:
        load_design(path, package_dirs=package_dirs)
    except RbctrlError as exc:
        return exc.message
    return None


def _drawn(plot: Callable[..., object], *args: object) -> None:
    """``plot(*args)`` for its file only (what it returns stays in the drawing process)."""
    plot(*args)


def _written_design(path: Path, robot: Robot) -> LoadedDesign:
    """The design this run has just written, with the gains as the file holds them (its
    schema checked) and the robot it was designed for; the claims are re-verified by
    :func:`verify_design_file`."""
    data = read_design_json(path)
    gains, _, _ = check_schema(path, data, data["robot"]["nv"])
    return LoadedDesign(robot, gains, data, path.absolute())


def _sections(
    unc: UncertaintyResult, design: DesignRun, sim: SimulationRun, is_rr: bool, out: Path
) -> list[Section]:
    design_json = read_json(out / "design.json", what="design file")
    secs = body_sections(unc, design, design_json, is_rr)
    secs += [experiments_section(unc.robot, sim, out), claims_section(sim)]
    if (pick := pickup_section(sim, out)) is not None:
        secs.append(pick)
    s = Section("Where rbctrl departs from the paper")
    for d in DEPARTURES + ([tables_departure(unc.samples.bounds())] if is_rr else []):
        s.text(d)
    secs.append(s)
    return secs
