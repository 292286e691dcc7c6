"""What a design is certified by, and how strongly: the checks run after the synthesis.

Three named certificates (:mod:`rbctrl.certify.certificates`) — the *polytope*
certificate (one common W over the vertices; its hull contains a measured share of the
fresh samples), the *sampled* certificate (k of N fresh plants stable and within γ, so
P(γ exceeded) ≤ ε at confidence 1 − β) and, for the cutting-plane design, the *scenario*
certificate (Campi & Garatti 2008) on the build samples — plus the worst-case search over
the stated uncertainty (:func:`rbctrl.certify.worstcase.worst_case`) and the
sampled-data check at the simulation's control period
(:func:`rbctrl.certify.sampled_data.check_sampled_data`).

The guarantee is called *polytope* only when the hull contains at least
:data:`POLYTOPE_COVERAGE` of the fresh samples; below that (6–7-joint arms, whose
16-vertex PCA box contains almost none) the text says plainly that the guarantee is
sampled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.certify.certificates import (
    PolytopeCertificate,
    SampledCertificate,
    ScenarioCertificate,
    decision_variables,
    polytope_certificate,
    sampled_certificate,
    scenario_certificate,
)
from rbctrl.certify.sampled_data import SampledDataCheck, check_sampled_data
from rbctrl.certify.samples import (
    DEFAULT_PLANTS,
    GRID_STATES,
    SampleCheck,
    check_plants,
)
from rbctrl.certify.state_search import state_search
from rbctrl.certify.worstcase import WorstCase, worst_case
from rbctrl.core.progress import Progress
from rbctrl.core.threads import single_blas_thread
from rbctrl.uncertainty.paired import paired_error_models
from rbctrl.uncertainty.sampling import sample_error_models

__all__ = [
    "CONTROL_PERIOD",
    "COVERAGE_BATCH",
    "COVERAGE_DRAWS",
    "POLYTOPE_COVERAGE",
    "DesignChecks",
    "SearchedChecks",
    "coverage_draws",
    "design_coverage",
    "design_worst_case",
    "fresh_plant_check",
    "fresh_plants",
    "run_checks",
    "search_checks",
    "set_coverage",
    "share_inside",
]

#: Independent (parameter draw, state) pairs on which a set's coverage is measured:
#: full and quick designs.
COVERAGE_DRAWS = {"full": 100_000, "quick": 100_000}
#: Pairs per batch of the coverage draws (each batch: that many parameter draws and states,
#: draw i at state i; computed pair by pair, so a batch costs its pairs, not their square).
COVERAGE_BATCH = 10_000
#: Seed offsets of the fresh plants and of the coverage draws (independent of the build).
_PLANT_SEED, _COVERAGE_SEED = 2_000_003, 3_000_017

#: Control period of the simulation [s] (the default ``dt`` of
#: :func:`rbctrl.simulation.simulator.simulate`; a test keeps the two equal).
CONTROL_PERIOD = 1e-3
#: Fresh-sample coverage from which the polytope certificate is the headline guarantee.
POLYTOPE_COVERAGE = 0.99
#: Worst-case search budgets (starts, generations, population factor, L-BFGS-B polish):
#: full and quick.
WORST_CASE_BUDGET = {"full": (128, 6, 5, True), "quick": (48, 3, 4, False)}


@dataclass(frozen=True)
class DesignChecks:
    """The certificates of one design, its worst case and its sampled-data check.

    Attributes:
        polytope: The polytope certificate (coverage of the polytope before any cuts,
            a lower bound for the hull of all vertices).
        sampled: The sampled certificate on the fresh plants.
        scenario: The scenario certificate, or None (not a cutting-plane design, or some
            build sample still violates the LMI: ``scenario_note`` says which).
        scenario_note: Why there is no scenario certificate ("" when there is one).
        worst: The worst plant found.
        sampled_data: Every vertex at :data:`CONTROL_PERIOD` with a zero-order hold.
    """

    polytope: PolytopeCertificate
    sampled: SampledCertificate
    scenario: ScenarioCertificate | None
    scenario_note: str
    worst: WorstCase
    sampled_data: SampledDataCheck

    @property
    def guarantee(self) -> str:
        """ "polytope" when the hull holds ≥ :data:`POLYTOPE_COVERAGE` of the fresh samples,
        else "sampled"."""
        return "polytope" if self.polytope.coverage >= POLYTOPE_COVERAGE else "sampled"

    def headline(self) -> str:
        """One line: which certificate carries the design and how strong it is."""
        s, p = self.sampled, self.polytope
        sampled = (
            f"sampled: {s.n_within}/{s.n_samples} {s.unit} within gamma -> P(gamma exceeded) <= "
            f"{100 * s.epsilon:.2f} % at {100 * (1 - s.beta):g} % confidence"
        )
        cov = f"{100 * p.coverage:.3f} % of {p.n_samples} {p.counted}"
        if p.coverage_low is not None:
            cov += f" (95 % CI {100 * p.coverage_low:.3f}-{100 * p.coverage_high:.3f} %)"
        kind = "set certificate" if p.set_name else "polytope certificate"
        if self.guarantee == "polytope":
            return f"{kind}: one W over {p.where}, containing {cov}; {sampled}"
        return f"the guarantee is SAMPLED, not a {kind} ({p.where} contains {cov}): {sampled}"

    def lines(self) -> list[str]:
        """The headline, then each certificate, the worst case and the sampled-data check."""
        out = [self.headline(), self.polytope.describe(), self.sampled.describe()]
        if self.scenario is not None:
            out.append(self.scenario.describe())
        else:
            out.append(f"no scenario certificate: {self.scenario_note}")
        out += [self.worst.describe(), self.sampled_data.describe()]
        return out

    def to_dict(self) -> dict:
        """The ``certificates``, ``worst_case``, ``worst_plant`` and ``sampled_data`` blocks."""
        return {
            "certificates": {
                "guarantee": self.guarantee,
                "text": self.headline(),
                "polytope": {
                    **self.polytope.to_dict(),
                    "coverage_of": "the polytope before cutting-plane vertices (a lower bound)",
                },
                "sampled": self.sampled.to_dict(),
                "scenario": None if self.scenario is None else self.scenario.to_dict(),
                "scenario_note": self.scenario_note,
            },
            "worst_case": self.worst.to_dict(),
            "worst_plant": dict(zip(self.worst.parameters, self.worst.values.tolist())),
            "sampled_data": self.sampled_data.to_dict(),
        }


@single_blas_thread
def fresh_plants(robot, spec, *, seed: int = 0, n_plants: int = DEFAULT_PLANTS):
    """The fresh plants of :func:`fresh_plant_check`: ``n_plants`` independent parameter
    draws × :data:`~rbctrl.certify.samples.GRID_STATES` states (they need no K, so they may
    be drawn beside the synthesis)."""
    return sample_error_models(
        robot, spec, int(n_plants), GRID_STATES, seed=int(seed) + _PLANT_SEED
    )


@single_blas_thread
def fresh_plant_check(
    robot,
    spec,
    result,
    *,
    seed: int = 0,
    n_plants: int = DEFAULT_PLANTS,
    progress=None,
    samples=None,
) -> SampleCheck:
    """The design's gain on ``n_plants`` fresh plants, each judged at its worst state.

    A plant is one independent parameter draw (Latin Hypercube, seed independent of the
    build samples); it is judged at :data:`rbctrl.certify.samples.GRID_STATES` states of
    the state box (:func:`rbctrl.certify.samples.check_plants`), so N in ε counts draws;
    the plants within 10 % of γ there (at most 20, the closest first, and at least the
    three worst) are searched further over the states
    (:func:`rbctrl.certify.state_search.state_search`).
    The default N = 299 gives ε = 0.997 % at 95 % confidence when all are within γ.
    ``samples``: those of :func:`fresh_plants` with the same arguments, when already drawn.
    """
    if samples is None:
        samples = fresh_plants(robot, spec, seed=seed, n_plants=n_plants)
    search = state_search(robot, spec, result.K, result.weights, samples)
    return check_plants(
        result.K,
        result.gamma,
        samples,
        result.weights,
        progress=progress,
        search=search,
        lyapunov=getattr(result, "W", None),  # prunes only: the norms decide
    )


@single_blas_thread
def coverage_draws(robot, spec, *, seed: int = 0, count: int = 100_000) -> np.ndarray:
    """The points p = [vec η; vec φ] of :func:`set_coverage`, shape (count, 2n²): they need
    no set, so they may be drawn before it is built."""
    eta, phi = paired_error_models(
        robot, spec, int(count), int(seed) + _COVERAGE_SEED, batch=COVERAGE_BATCH
    )
    return np.concatenate([eta.reshape(len(eta), -1), phi.reshape(len(phi), -1)], axis=1)


def share_inside(uset, points: np.ndarray) -> tuple[float, int]:
    """(share of ``points`` inside ``uset`` by its exact membership test, their count)."""
    return float(uset.frame.contains(points).mean()), len(points)


@single_blas_thread
def set_coverage(robot, spec, uset, *, seed: int = 0, count: int = 100_000) -> tuple[float, int]:
    """Share of ``count`` independent (parameter draw, state) pairs inside ``uset``.

    Uses the set's exact membership test (``uset.frame.contains``); the pairs are those of
    :func:`rbctrl.certify.samples.independent_models` with a seed independent of the build,
    computed pair by pair (:func:`rbctrl.uncertainty.paired.paired_error_models`).
    """
    return share_inside(uset, coverage_draws(robot, spec, seed=seed, count=count))


@dataclass(frozen=True)
class SearchedChecks:
    """The searches of :func:`run_checks`, which need no fresh-plant check: the set's
    coverage (measured on independent draws when the set has a frame, else as given) and
    the worst case (:func:`search_checks`)."""

    coverage: float
    n_fresh: int
    worst: WorstCase


@single_blas_thread
def design_coverage(
    robot, spec, polytope, coverage: float, n_fresh: int, *, seed: int = 0, quick: bool = False
) -> tuple[float, int]:
    """(coverage, count) of the set: measured on :data:`COVERAGE_DRAWS` independent draws
    (:func:`set_coverage`) when it has a frame, else ``coverage`` of ``n_fresh`` as given.
    Independent of the synthesis, so it may run beside it."""
    if getattr(polytope, "frame", None) is None:
        return float(coverage), int(n_fresh)
    return set_coverage(
        robot, spec, polytope, seed=seed, count=COVERAGE_DRAWS["quick" if quick else "full"]
    )


@single_blas_thread
def design_worst_case(
    robot, spec, result, polytope, *, seed: int = 0, quick: bool = False, progress=None
) -> WorstCase:
    """The worst-case search of a design with the budget of :data:`WORST_CASE_BUDGET`."""
    n_start, maxiter, popsize, polish = WORST_CASE_BUDGET["quick" if quick else "full"]
    bar = Progress("worst-case search", enabled=progress, unit="gen")
    worst = worst_case(
        robot,
        spec,
        result.K,
        result.gamma,
        weights=result.weights,
        n_start=n_start,
        maxiter=maxiter,
        popsize=popsize,
        seed=seed,
        polytope=polytope,
        progress=bar,
        polish=polish,
    )
    bar.close()
    return worst


def search_checks(
    robot,
    spec,
    result,
    polytope,
    coverage: float,
    n_fresh: int,
    *,
    seed: int = 0,
    quick: bool = False,
    progress: bool | None = None,
) -> SearchedChecks:
    """Coverage and worst case of a design (arguments of :func:`run_checks`); independent
    of the fresh-plant check, so they may run beside it."""
    cov, n = design_coverage(robot, spec, polytope, coverage, n_fresh, seed=seed, quick=quick)
    worst = design_worst_case(
        robot, spec, result, polytope, seed=seed, quick=quick, progress=progress
    )
    return SearchedChecks(float(cov), int(n), worst)


@single_blas_thread
def run_checks(
    robot,
    spec,
    result,
    polytope,
    coverage: float,
    n_fresh: int,
    check,
    n_build: int,
    *,
    seed: int = 0,
    quick: bool = False,
    k_bound: bool = False,
    progress: bool | None = None,
    searched: SearchedChecks | None = None,
) -> DesignChecks:
    """Certificates, worst case and sampled-data check of a synthesised design.

    Args:
        robot, spec: The model and its uncertainty.
        result: The :class:`~rbctrl.synthesis.result.SynthesisResult` (a cutting-plane one
            for the scenario certificate).
        polytope, coverage, n_fresh: The polytope and the share of ``n_fresh`` fresh
            samples inside it.
        check: The :class:`~rbctrl.synthesis.norms.SampleCheck` on fresh plants.
        n_build: Build parameter draws of the cutting planes (the scenarios: each draw's
            constraint is the LMI at all its sampled states).
        seed: Seed of the worst-case search. quick: Smaller search budget.
        k_bound: Whether a gain bound added a decision variable.
        progress: Bar of the worst-case search (``None``: only on a terminal).
        searched: :func:`search_checks` of the same arguments, when already run (e.g. in
            a second process beside the fresh-plant check); else it runs here.
    """
    if searched is None:
        searched = search_checks(
            robot,
            spec,
            result,
            polytope,
            coverage,
            n_fresh,
            seed=seed,
            quick=quick,
            progress=progress,
        )
    independent = getattr(polytope, "frame", None) is not None
    coverage, n_fresh = searched.coverage, searched.n_fresh
    name = polytope.description if polytope.method in ("ellipsoid", "hybrid") else ""
    poly = polytope_certificate(result, coverage, n_fresh, set_name=name, independent=independent)
    sampled = sampled_certificate(check, result.gamma)
    scenario, note = None, ""
    if not hasattr(result, "sample_fraction"):
        note = "not a cutting-plane design"
    elif result.sample_fraction < 1.0:
        note = (
            f"{100 * (1 - result.sample_fraction):.3g} % of the build samples ({n_build} "
            f"parameter draws) still violate the LMI after {result.rounds} rounds"
        )
    elif n_build < decision_variables(result.K.shape[0], k_bound):
        note = (
            f"{n_build} build parameter draws are fewer than the "
            f"{decision_variables(result.K.shape[0], k_bound)} decision variables"
        )
    else:
        scenario = scenario_certificate(result, n_build, k_bound=k_bound)
    sd = check_sampled_data(result, CONTROL_PERIOD)
    return DesignChecks(poly, sampled, scenario, note, searched.worst, sd)
