"""The steps of the workflow as functions: uncertainty → design → simulate → animate.

The CLI and the notebooks call these; each takes plain arguments, returns a value and
writes files only where told to (atomically).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import partial
from typing import Any

from rbctrl.core.progress import Progress
from rbctrl.core.threads import single_blas_thread
from rbctrl.errors import InvalidInputError
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.robot import Robot
from rbctrl.pipeline._beside import beside
from rbctrl.polytope.build import AUTO_BOX_JOINTS, Polytope, build_polytope
from rbctrl.polytope.calibrated import (
    CALIBRATION_DRAWS,
    calibrated_from,
    calibrated_hybrid,
    calibration_points,
    shaped_hybrid,
)
from rbctrl.polytope.coverage import coverage
from rbctrl.report.tables import bounds_table
from rbctrl.uncertainty.options import DEFAULT_SAMPLING, SamplingOptions, fresh_seed
from rbctrl.uncertainty.sampling import ErrorModelSamples, sample_error_models
from rbctrl.uncertainty.spec import UncertaintySpec, load_spec

__all__ = ["UncertaintyResult", "fresh_seed", "load_robot_and_spec", "run_uncertainty"]

#: What an uncertainty may be given as: a spec, a TOML file, or None (the default file).
UncertaintyLike = UncertaintySpec | str | os.PathLike[str] | None


def load_robot_and_spec(
    robot_name: Robot | str, uncertainty: UncertaintyLike = None
) -> tuple[Robot, UncertaintySpec]:
    """The robot and its uncertainty spec.

    The spec is the given file, else ``<urdf stem>.uncertainty.toml`` beside the URDF (the
    bundled RR arm ships Table 1 there), else :func:`rbctrl.uncertainty.spec.default_spec`;
    an :class:`~rbctrl.uncertainty.spec.UncertaintySpec` is used as given.
    """
    robot = robot_name if isinstance(robot_name, Robot) else Robot.from_name(robot_name)
    if isinstance(uncertainty, UncertaintySpec):
        return robot, uncertainty
    if uncertainty is None:
        if isinstance(robot_name, Robot):
            beside = robot.urdf_path.with_suffix(".uncertainty.toml")
            uncertainty = beside if beside.is_file() else None
        else:
            uncertainty = locate_robot(robot_name).uncertainty
    return robot, load_spec(robot, uncertainty)


@dataclass(frozen=True)
class UncertaintyResult:
    """Monte Carlo bounds of η, λ, φ and the coverage of each polytope method.

    Attributes:
        robot: The identified model.
        spec: Uncertain parameters and state box.
        samples: Samples that build the polytopes.
        fresh: Independent samples for coverage and certification.
        coverage: Method → fraction of ``fresh`` inside its polytope.
        n_vertices: Method → vertex count.
        polytopes: Requested method ("paper", "auto") → the polytope built from ``samples``
            (:func:`rbctrl.pipeline.design.run_design` reuses it instead of rebuilding).
    """

    robot: Robot
    spec: UncertaintySpec
    samples: ErrorModelSamples
    fresh: ErrorModelSamples
    coverage: dict[str, float]
    n_vertices: dict[str, int]
    polytopes: dict[str, Polytope] = field(default_factory=dict, repr=False)

    def to_dict(self) -> dict:
        """The JSON of ``rbctrl uncertainty --json`` (matrices as nested lists)."""
        bounds = self.samples.bounds()
        return {
            "robot": self.robot.name,
            **self.spec.to_dict(),
            "n_parameter_samples": self.samples.n_parameter_samples,
            "n_state_samples": self.samples.n_state_samples,
            "seed": self.samples.seed,
            **{k: {"min": v["min"], "max": v["max"]} for k, v in bounds.items()},
            "coverage": self.coverage,
            "n_vertices": self.n_vertices,
            "fresh_samples": len(self.fresh.eta),
            "lambda_ratio": self.samples.lambda_ratio(),
        }

    def text(self) -> str:
        """Tables 2–4 (with the paper's values for the RR arm) and the coverage."""
        paper = self.robot.name == "rr_planar"
        bounds = self.samples.bounds()
        parts = [bounds_table(k, bounds[k], with_paper=paper) for k in ("eta", "lambda", "phi")]
        cov = ", ".join(
            f"{m}: {100 * c:.1f} % ({self.n_vertices[m]} vertices)"
            for m, c in self.coverage.items()
        )
        parts.append(f"coverage of {len(self.fresh.eta)} fresh samples: {cov}")
        parts.append(
            f"max|lambda| / max row-sum|phi| (Eq. 14 assumes << 1): "
            f"{self.samples.lambda_ratio():.3g}"
        )
        return "\n\n".join(parts)


@single_blas_thread
def run_uncertainty(
    robot: Robot | str,
    *,
    uncertainty: UncertaintyLike = None,
    sampling: SamplingOptions = DEFAULT_SAMPLING,
    verbose: bool = False,
) -> UncertaintyResult:
    """Sample the error models, build the paper's and the default polytope, measure coverage.

    The build samples are N × S draws of ``sampling`` (seed ``sampling.seed``), the fresh
    ones ``sampling.n_fresh`` draws with :func:`fresh_seed` of it (Eqs. (12)–(15)).
    """
    if not isinstance(sampling, SamplingOptions):
        raise InvalidInputError(
            f"sampling must be SamplingOptions, got {type(sampling).__name__}",
            value=repr(sampling),
        )
    robot, spec = load_robot_and_spec(robot, uncertainty)
    shaping = None
    if robot.nv > AUTO_BOX_JOINTS:  # issue 19: the hybrid set's own draws, beside the samples
        shaping = (
            beside(partial(shaped_hybrid, robot, spec, seed=sampling.seed)),
            beside(
                partial(
                    calibration_points, robot, spec, seed=sampling.seed,
                    count=CALIBRATION_DRAWS["full"],
                )
            ),
        )  # fmt: skip
    try:
        samples = sample_error_models(
            robot,
            spec,
            sampling.n_parameters,
            sampling.n_states,
            seed=sampling.seed,
            progress=Progress("Monte Carlo", enabled=verbose),
        )
        fresh = sample_error_models(
            robot,
            spec,
            *sampling.n_fresh,
            seed=sampling.fresh_seed,
            progress=Progress("fresh samples", enabled=verbose),
        )
    except BaseException:
        for job in shaping or ():
            job.cancel()
        raise
    cov, nv, polys = {}, {}, {}
    poly: Any  # a Polytope, or a HybridSet (what build_polytope gives for "hybrid" too)
    for method in ("paper", "auto"):
        if method == "auto" and shaping is not None:
            poly = calibrated_from(shaping[0].result(), shaping[1].result())
        else:
            poly = build_polytope(samples, method)
            if poly.method == "hybrid":
                poly = calibrated_hybrid(robot, spec, seed=sampling.seed)
        name = poly.method
        cov[name] = coverage(poly, fresh)
        nv[name] = len(poly.vertices)
        polys[method] = poly
    return UncertaintyResult(robot, spec, samples, fresh, cov, nv, polys)
