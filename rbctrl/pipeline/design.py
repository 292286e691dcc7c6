"""A complete design: samples → polytope → K, γ → certificate, and its ``design.json``.

The file's schema and its loader are in :mod:`rbctrl.files.design_file`.
"""

from __future__ import annotations

import dataclasses
import os
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from rbctrl._version import __version__
from rbctrl.certify.checks import (
    COVERAGE_DRAWS,
    DesignChecks,
    SearchedChecks,
    coverage_draws,
    design_coverage,
    design_worst_case,
    fresh_plant_check,
    fresh_plants,
    run_checks,
    share_inside,
)
from rbctrl.certify.lambda_bound import LambdaBound, error_sentence, lambda_bound
from rbctrl.certify.samples import SampleCheck
from rbctrl.control.baselines import baseline_gains
from rbctrl.core.io import write_json
from rbctrl.core.progress import Progress
from rbctrl.core.threads import single_blas_thread
from rbctrl.errors import InfeasibleError, InvalidInputError, SolverError
from rbctrl.files.binding import portable_document, urdf_binding
from rbctrl.files.design_file import CONVENTION, FORMAT_VERSION, design_status
from rbctrl.model.robot import Robot
from rbctrl.pipeline._beside import Beside, beside, beside_fed
from rbctrl.pipeline.uncertainty import (
    UncertaintyLike,
    UncertaintyResult,
    load_robot_and_spec,
    run_uncertainty,
)
from rbctrl.polytope.build import AUTO_BOX_JOINTS, AUTO_PCA_VERTICES, Polytope, build_polytope
from rbctrl.polytope.calibrated import (
    CALIBRATION_DRAWS,
    CALIBRATION_SHARE,
    SHAPE_DRAWS,
    calibrated_hybrid,
    calibration_points,
)
from rbctrl.polytope.coverage import coverage
from rbctrl.synthesis.cutting_plane import synthesize_with_cuts
from rbctrl.synthesis.lmi import SynthesisResult, synthesize
from rbctrl.synthesis.norm_bounded import synthesize_norm_bounded
from rbctrl.synthesis.options import DEFAULT_SYNTHESIS, SynthesisOptions
from rbctrl.uncertainty.options import DEFAULT_SAMPLING, SamplingOptions
from rbctrl.uncertainty.spec import UncertaintySpec

__all__ = [
    "CALIBRATION_DRAWS",
    "CALIBRATION_SHARE",
    "HYBRID_TIME_LIMIT",
    "N_CERTIFY",
    "QUICK_CUTS",
    "SHAPE_DRAWS",
    "DesignRun",
    "calibration_points",
    "run_design",
]

#: Fresh plants used to certify a design (the H∞ norm of each is computed independently).
N_CERTIFY = 1000
#: Cutting planes in quick mode: fewer re-solves, more cuts each (the certificates then say
#: whether every build sample was reached).
QUICK_CUTS = {"max_rounds": 3, "cuts_per_round": 6}
#: Wall-time cap of a ``"hybrid"`` synthesis [s] (2^r corner blocks, each with its scaling).
HYBRID_TIME_LIMIT = 180.0


@dataclass(frozen=True)
class DesignRun:
    """Everything that went into a design and what certifies it (the record that
    :class:`rbctrl.Design` wraps; ``Design.run``)."""

    uncertainty: UncertaintyResult
    polytope: Polytope
    coverage: float
    result: SynthesisResult
    check: SampleCheck
    baselines: dict
    checks: DesignChecks
    #: Joint-error bounds from λ (issue 19 item 3); None for designs made without them.
    lambda_bound: LambdaBound | None = None

    @property
    def robot(self) -> Robot:
        """The identified model."""
        return self.uncertainty.robot

    def to_dict(self) -> dict:
        """The ``design.json`` document."""
        robot, res = self.robot, self.result
        C, D = res.weights.matrices(robot.nv)
        D1 = np.zeros((C.shape[0], robot.nv))
        unc = self.uncertainty.to_dict()
        region = None if res.region is None else res.region.to_dict()
        out = {
            "format_version": FORMAT_VERSION,
            "rbctrl_version": __version__,
            "robot": {
                "name": robot.name,
                "urdf": str(robot.urdf_path),
                "package_dirs": [str(p) for p in robot.package_dirs],
                "tip": robot.tip,
                "nv": robot.nv,
                "joints": list(robot.joint_names),
                **urdf_binding(robot),
                **(
                    {"xacro_args": dict(robot.xacro_args)}
                    if getattr(robot, "xacro_args", None)
                    else {}
                ),
            },
            "convention": CONVENTION,
            "uncertainty": {
                key: unc[key]
                for key in (
                    "parameters",
                    "state_ranges",
                    "n_parameter_samples",
                    "n_state_samples",
                    "seed",
                    "eta",
                    "lambda",
                    "phi",
                    "lambda_ratio",
                )
            }
            | ({"payload": unc["payload"]} if "payload" in unc else {}),
            "polytope": {
                "method": self.polytope.method,
                "description": self.polytope.description,
                # The vertices the LMI certifies: the polytope's plus any cutting-plane cuts.
                "vertices": [
                    {"A": v.A, "B": v.B, "B1": v.B1, "C": C, "D": D, "D1": D1} for v in res.vertices
                ],
                "n_polytope_vertices": len(self.polytope.vertices),
                "cut_rounds": getattr(res, "rounds", 0),
                "build_samples_satisfying_lmi": getattr(res, "sample_fraction", None),
                "coverage": self.coverage,
            },
            "controller": {
                "K": res.K,
                "gamma": res.gamma,
                "pole_region": region,
                "weights": res.weights.to_dict(),
                "mode": res.mode,
                "status": res.status,
                "solver": res.solver,
                "compile_time": res.compile_time,
                "solve_time": res.solve_time,
                "lmi_margin": res.lmi_margin,
            },
            "verification": {
                "vertex_hinf_norms": res.hinf_norms,
                "vertex_max_real_pole": [float(p.real.max()) for p in res.poles],
                "fresh_samples": self.check.n,
                "fresh_stable_fraction": self.check.stable_fraction,
                "fresh_within_gamma_fraction": self.check.within_gamma_fraction,
                "fresh_worst_norm": self.check.worst_norm,
                "status": self.status(),
            },
            "baselines": self.baselines,
            **self.checks.to_dict(),
        }
        if self.lambda_bound is not None:  # issue 19 item 3
            out["lambda_bound"] = self.lambda_bound.to_dict() | {"text": self.error_text()}
        return out

    def error_text(self) -> str:
        """ "joint error ≤ X rad from the model mismatch (λ), ≤ Y from the disturbance (w)"."""
        if self.lambda_bound is None:
            return "no lambda bound computed"
        return error_sentence(self.lambda_bound, self.result.gamma)

    def status(self) -> str:
        """ "verified" when :meth:`certified` holds, else "not verified" (what design.json
        records and :func:`rbctrl.files.design_file.load_design` recomputes)."""
        return design_status(self.certified())

    def certified(self) -> bool:
        """Every vertex norm ≤ γ(1 + 1e-4), all fresh plants stable, ≥ 99 % within γ."""
        return bool(
            np.max(self.result.hinf_norms) <= self.result.gamma * (1 + 1e-4)
            and self.check.stable_fraction == 1.0
            and self.check.within_gamma_fraction >= 0.99
        )

    def summary(self) -> str:
        """A short text: γ, K, poles, coverage, certificate, baselines."""
        res = self.result
        poles = np.concatenate(res.poles)
        with np.printoptions(precision=4, suppress=True, linewidth=100):
            k_text = str(np.round(res.K, 4))
        lines = [
            f"robot {self.robot.name} ({self.robot.nv} joints), polytope {self.polytope.method}"
            f" with {len(self.polytope.vertices)} vertices, coverage {100 * self.coverage:.1f} %"
            + (
                f"; {getattr(res, 'rounds', 0)} cutting-plane rounds -> {len(res.vertices)} "
                "vertices"
                if getattr(res, "rounds", 0)
                else ""
            ),
            f"gamma = {res.gamma:.4g}  ({res.solver}, {res.status}, solve {res.solve_time:.2f} s)",
            f"K (u = -K x) =\n{k_text}",
            f"closed-loop poles over the vertices: Re in [{poles.real.min():.4g}, "
            f"{poles.real.max():.4g}], |s| <= {np.abs(poles).max():.4g}",
            f"checks: vertex norms <= {np.max(res.hinf_norms):.4g}; "
            f"{self.check.n} fresh plants: {100 * self.check.stable_fraction:.1f} % stable, "
            f"{100 * self.check.within_gamma_fraction:.1f} % within gamma ({self.status()})",
        ]
        lines += [f"certificate -> {self.checks.headline()}"]
        lines += self.checks.lines()[1:]
        if self.lambda_bound is not None:
            lines.append(self.error_text())
        for name, b in self.baselines.items():
            lines.append(f"baseline {name}: gamma = {b['gamma']:.4g} on the same polytope")
        return "\n".join(lines)


def _inside_fed(
    robot: Robot, spec: UncertaintySpec, seed: int, count: int, get: Callable[[], Any]
) -> tuple[float, int]:
    """:func:`rbctrl.certify.checks.set_coverage` of the set ``get()`` returns, its draws
    made before that set is known (they need none)."""
    points = coverage_draws(robot, spec, seed=seed, count=count)
    return share_inside(get(), points)


@dataclass
class _Early:
    """The coverage draws of a hybrid set, started beside the sampling and the build
    (private; fed the calibrated set; its shape and calibration draws run beside the
    sampling in :func:`~rbctrl.pipeline.uncertainty.run_uncertainty`)."""

    coverage: Beside
    seed: int

    def cancel(self) -> None:
        self.coverage.cancel()


def _early_draws(
    robot: Robot, spec: UncertaintySpec, seed: int, synthesis: SynthesisOptions
) -> _Early | None:
    """Start the coverage draws of the set when it will be a hybrid one (``"hybrid"``, or
    ``"auto"`` beyond :data:`AUTO_BOX_JOINTS` joints), else None. The draws are those the
    design would make after the build (same seeds and counts)."""
    method = synthesis.method
    if not (method == "hybrid" or (method == "auto" and robot.nv > AUTO_BOX_JOINTS)):
        return None
    mode = "quick" if synthesis.quick else "full"
    cover = beside_fed(partial(_inside_fed, robot, spec, int(seed), COVERAGE_DRAWS[mode]))
    return _Early(cover, int(seed))


@single_blas_thread
def run_design(
    robot: Robot | str,
    *,
    uncertainty: UncertaintyLike = None,
    sampling: SamplingOptions = DEFAULT_SAMPLING,
    synthesis: SynthesisOptions = DEFAULT_SYNTHESIS,
    unc: UncertaintyResult | None = None,
    out: str | os.PathLike[str] | None = None,
    verbose: bool = False,
) -> DesignRun:
    """Sample, build the polytope, synthesise K, certify on fresh plants, write design.json.

    ``sampling`` draws the samples (unless ``unc``, the result of
    :func:`~rbctrl.pipeline.uncertainty.run_uncertainty`, is given: its samples and their
    seed are used); the worst-case search is seeded with the same seed, so that one seed
    decides every random number of ``design.json``. ``synthesis`` states the LMI problem
    (:class:`~rbctrl.synthesis.options.SynthesisOptions`): with ``paper`` Eq. (35) is solved
    literally (C = I, D = 0, no region) on the paper's two-vertex polytope unless another
    polytope is named; ``quick`` shortens the cutting planes (:data:`QUICK_CUTS`) and the
    worst-case search (:data:`rbctrl.certify.checks.WORST_CASE_BUDGET`). ``verbose`` shows
    progress bars and warnings.
    """
    if not isinstance(synthesis, SynthesisOptions):
        raise InvalidInputError(
            f"synthesis must be SynthesisOptions, got {type(synthesis).__name__}",
            value=repr(synthesis),
        )
    early = None
    if unc is None:
        if isinstance(sampling, SamplingOptions):  # the draws that need no samples first
            robot, uncertainty = load_robot_and_spec(robot, uncertainty)
            early = _early_draws(robot, uncertainty, sampling.seed, synthesis)
        try:
            unc = run_uncertainty(
                robot, uncertainty=uncertainty, sampling=sampling, verbose=verbose
            )
        except BaseException:
            if early is not None:
                early.cancel()
            raise
    else:
        # the set is built: its coverage draws beside the rest
        early = _early_draws(unc.robot, unc.spec, unc.samples.seed, synthesis)
    seed = unc.samples.seed
    if early is not None and early.seed != seed:  # drawn for another seed: not these
        early.cancel()
        early = None
    covered: Beside | None = None
    fresh: Beside | None = None
    searches: list[Beside] = []
    try:
        method = synthesis.method
        poly: Any  # a Polytope, or the HybridSet that build_polytope gives for "hybrid"/"auto"
        poly = unc.polytopes[method] if method in unc.polytopes else None
        cov = None if poly is None else unc.coverage[poly.method]
        if poly is None and method == "hybrid":  # its own draws, not the build samples
            poly = calibrated_hybrid(unc.robot, unc.spec, seed=seed, quick=synthesis.quick)
        elif poly is None:
            poly = build_polytope(unc.samples, method)
        if early is not None and poly.method != "hybrid":
            early.cancel()
            early = None
        if poly.method == "hybrid" and not poly.calibrated:  # shaped, scaled on own draws
            poly = calibrated_hybrid(unc.robot, unc.spec, seed=seed, quick=synthesis.quick)
            cov = None
        if cov is None:
            cov = coverage(poly, unc.fresh)
        # The set's coverage (independent draws) needs no K: measured beside the synthesis
        # (its draws already under way for a hybrid set).
        n_fresh = len(unc.fresh.eta)
        if early is not None:
            coverage_job = covered = early.coverage
            covered.feed(poly)
        else:
            coverage_job = covered = beside(
                partial(
                    design_coverage, unc.robot, unc.spec, poly, float(cov), n_fresh,
                    seed=seed, quick=synthesis.quick,
                )
            )  # fmt: skip
        # The fresh plants need no K either: drawn beside the synthesis.
        fresh = beside(partial(fresh_plants, unc.robot, unc.spec, seed=seed))
        kwargs: dict = {"region": synthesis.region, "weights": synthesis.weights}
        if synthesis.bounds_gain:
            kwargs["k_bound"] = synthesis.k_bound
        bars = True if verbose else None
        with warnings.catch_warnings():
            if not verbose:
                warnings.simplefilter("ignore")
            result = None
            if synthesis.paper:
                result = synthesize(poly.vertices, mode="paper", **kwargs)
            elif poly.method == "ellipsoid":  # norm-bounded set (issue 19.1)
                result = synthesize_norm_bounded(poly, **kwargs)
            elif poly.method == "hybrid":  # box corners, each with the residual (D-scaled)
                try:
                    result = synthesize_norm_bounded(
                        poly,
                        multipliers="full",
                        time_limit=HYBRID_TIME_LIMIT,
                        stop_at_infeasible=synthesis.polytope == "auto",  # the PCA box next
                        **kwargs,
                    )
                except (InfeasibleError, SolverError, InvalidInputError) as exc:
                    if synthesis.polytope != "auto":
                        raise
                    # auto: the PCA box with cutting planes (its guarantee is then sampled).
                    poly = build_polytope(unc.samples, "pca", max_vertices=AUTO_PCA_VERTICES)
                    why = f"; the hybrid set was tried first: {type(exc).__name__}"
                    poly = dataclasses.replace(poly, description=poly.description + why)
                    cov = coverage(poly, unc.fresh)
                    coverage_job.cancel()
                    coverage_job = covered = beside(
                        partial(
                            design_coverage, unc.robot, unc.spec, poly, float(cov), n_fresh,
                            seed=seed, quick=synthesis.quick,
                        )
                    )  # fmt: skip
            if result is None:
                # Cutting planes: build samples outside the polytope that violate the LMI
                # become vertices (none for a box, which contains every sample).
                # A round adds at most one sample per state (the samples are state-major).
                groups = np.repeat(
                    np.arange(unc.samples.n_state_samples), unc.samples.n_parameter_samples
                )
                result = synthesize_with_cuts(
                    poly.vertices,
                    unc.samples.eta,
                    unc.samples.phi,
                    progress=bars,
                    groups=groups,
                    **(QUICK_CUTS if synthesis.quick else {}),
                    **kwargs,
                )
            # The worst case and λ's bounds (issue 19 item 3: steady and, up to 3 joints, peak)
            # beside the fresh-plant check and the baselines, each in its own child (2 cores:
            # the three share them).
            searches = [
                beside(
                    lambda: design_worst_case(
                        unc.robot,
                        unc.spec,
                        result,
                        poly,
                        seed=seed,
                        quick=synthesis.quick,
                        progress=False,
                    )
                ),
                beside(
                    lambda: lambda_bound(
                        unc.robot,
                        unc.spec,
                        result.K,
                        unc.samples,
                        vertices=result.vertices,
                        seed=seed,
                    )
                ),
            ]
            # Fresh plants = independent parameter draws, each at its worst state (issue 19.2).
            check = fresh_plant_check(
                unc.robot,
                unc.spec,
                result,
                seed=seed,
                progress=Progress("fresh-plant check", enabled=bars, unit="state"),
                samples=fresh.result(),
            )
            baselines = baseline_gains(unc.robot, result.vertices, result.weights)
            worst = searches[0].result()
            measured, n_measured = coverage_job.result()
            lam = searches[1].result()
            checks = run_checks(
                unc.robot,
                unc.spec,
                result,
                poly,
                cov,
                len(unc.fresh.eta),
                check,
                unc.samples.n_parameter_samples,  # scenario N counts draws (issue 19.2)
                seed=seed,
                quick=synthesis.quick,
                k_bound=synthesis.bounds_gain,
                searched=SearchedChecks(measured, n_measured, worst),
            )
    except BaseException:
        for job in [early, covered, fresh, *searches]:
            if job is not None:
                job.cancel()
        raise
    design = DesignRun(unc, poly, cov, result, check, baselines, checks, lam)
    if out is not None:
        write_json(out, portable_document(design.to_dict(), design.robot, out))
    return design
