"""What a design asks of the synthesis: :class:`SynthesisOptions`.

Built once (by :func:`rbctrl.design` or ``rbctrl design``) and handed whole to
:func:`rbctrl.pipeline.design.run_design`: the polytope method, the pole region
(Chilali & Gahinet 1996), the performance weights z = [x; ρu], the gain bound, the paper's
literal Eq. (35), and the shorter quick mode.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.errors import InvalidInputError
from rbctrl.polytope.build import POLYTOPE_METHODS
from rbctrl.synthesis.problem import DEFAULT_REGION
from rbctrl.synthesis.regions import PoleRegion
from rbctrl.synthesis.weights import DEFAULT_WEIGHTS, Weights

__all__ = ["DEFAULT_SYNTHESIS", "SynthesisOptions"]


@dataclass(frozen=True)
class SynthesisOptions:
    """The LMI problem of a design, Eq. (35) with rbctrl's additions.

    Attributes
    ----------
    polytope : str
        ``"auto"`` (box over the varying entries up to two joints, else the calibrated
        ``"hybrid"`` set: a PCA box plus a norm-bounded residual, with the PCA box and
        cutting planes as its fallback), ``"box"``, ``"pca"``, ``"ellipsoid"``,
        ``"hybrid"`` or ``"paper"`` (Eqs. (37)–(38)); with ``paper`` and ``"auto"`` the
        paper's polytope.
    region : PoleRegion
        Re s < −α [1/s], |s| < r [rad/s], damping ≥ ζ. A disk is required unless
        ``paper`` (without it the gains are unbounded, notebook 03).
    weights : Weights
        Performance output z = [diag(q) x; ρu]; ρ [rad/(rad/s²)].
    k_bound : float or None
        Bound on the spectral norm ‖K‖₂ (imposed conservatively; ignored with ``paper``).
    paper : bool
        Solve Eq. (35) literally (C = I, D = 0, no region).
    quick : bool
        Fewer cutting-plane rounds and a shorter worst-case search; the certificates say
        what the shorter design reached.

    Raises
    ------
    InvalidInputError
        An unknown polytope method, a region that is not a :class:`PoleRegion` or lacks
        a disk, weights that are not :class:`Weights`, or a non-positive ``k_bound``.
    """

    polytope: str = "auto"
    region: PoleRegion = DEFAULT_REGION
    weights: Weights = DEFAULT_WEIGHTS
    k_bound: float | None = None
    paper: bool = False
    quick: bool = False

    def __post_init__(self) -> None:
        if self.polytope not in POLYTOPE_METHODS:
            raise InvalidInputError(
                f"polytope must be one of {', '.join(POLYTOPE_METHODS)}, got {self.polytope!r}",
                value=self.polytope,
            )
        if not isinstance(self.region, PoleRegion) or (
            self.region.radius is None and not self.paper
        ):
            raise InvalidInputError(
                "region must be a PoleRegion with a disk (radius): without one the gains are "
                "unbounded (see notebook 03); call rbctrl.synthesis.synthesize for other regions",
                value=repr(self.region),
            )
        if not isinstance(self.weights, Weights):
            raise InvalidInputError(
                f"weights must be rbctrl.synthesis.Weights, got {type(self.weights).__name__}",
                value=repr(self.weights),
            )
        if self.k_bound is not None and not (np.isfinite(self.k_bound) and self.k_bound > 0):
            raise InvalidInputError(
                f"k_bound must be finite and > 0, got {self.k_bound}", value=self.k_bound
            )

    @property
    def method(self) -> str:
        """The polytope method run: ``"paper"`` for ``paper`` with ``"auto"``."""
        return "paper" if self.paper and self.polytope == "auto" else self.polytope

    @property
    def bounds_gain(self) -> bool:
        """True when ‖K‖₂ is bounded (a ``k_bound`` outside ``paper`` mode)."""
        return self.k_bound is not None and not self.paper


#: The defaults, as one value (the default argument of the steps that take SynthesisOptions).
DEFAULT_SYNTHESIS = SynthesisOptions()
