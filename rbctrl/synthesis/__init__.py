"""Robust H∞ state feedback by LMIs, Eqs. (35)–(36), with pole regions: the synthesis
(:mod:`.lmi`), regions (:mod:`.regions`), weights (:mod:`.weights`), the result
(:mod:`.result`), closed-loop H∞ norms (:mod:`.norms`) and cutting planes
(:mod:`.cutting_plane`); the SDP back-ends ``_program``, ``_sdp``, ``_ipm`` are private.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rbctrl.core.lazy import lazy_exports

if TYPE_CHECKING:
    from rbctrl.synthesis.cutting_plane import CutSynthesisResult as CutSynthesisResult
    from rbctrl.synthesis.cutting_plane import lmi_violations as lmi_violations
    from rbctrl.synthesis.cutting_plane import synthesize_with_cuts as synthesize_with_cuts
    from rbctrl.synthesis.cvxpy_model import DEFAULT_CVXPY_SOLVER as DEFAULT_CVXPY_SOLVER
    from rbctrl.synthesis.cvxpy_model import LmiModel as LmiModel
    from rbctrl.synthesis.cvxpy_model import build_lmi_model as build_lmi_model
    from rbctrl.synthesis.cvxpy_model import model_result as model_result
    from rbctrl.synthesis.lmi import BLOWUP_GAIN as BLOWUP_GAIN
    from rbctrl.synthesis.lmi import DEFAULT_REGION as DEFAULT_REGION
    from rbctrl.synthesis.lmi import DEFAULT_WEIGHTS as DEFAULT_WEIGHTS
    from rbctrl.synthesis.lmi import FALLBACK as FALLBACK
    from rbctrl.synthesis.lmi import LMI_TOL as LMI_TOL
    from rbctrl.synthesis.lmi import MU_REPAIR_RTOL as MU_REPAIR_RTOL
    from rbctrl.synthesis.lmi import REGION_MARGIN as REGION_MARGIN
    from rbctrl.synthesis.lmi import REGION_RTOL as REGION_RTOL
    from rbctrl.synthesis.lmi import TIME_LIMIT as TIME_LIMIT
    from rbctrl.synthesis.lmi import GainBlowupWarning as GainBlowupWarning
    from rbctrl.synthesis.lmi import SynthesisResult as SynthesisResult
    from rbctrl.synthesis.lmi import Weights as Weights
    from rbctrl.synthesis.lmi import synthesize as synthesize
    from rbctrl.synthesis.norm_bounded import NormBoundedResult as NormBoundedResult
    from rbctrl.synthesis.norm_bounded import build_norm_bounded as build_norm_bounded
    from rbctrl.synthesis.norm_bounded import synthesize_norm_bounded as synthesize_norm_bounded
    from rbctrl.synthesis.norms import closed_loop as closed_loop
    from rbctrl.synthesis.norms import frequency_gains as frequency_gains
    from rbctrl.synthesis.norms import hinf_norm as hinf_norm
    from rbctrl.synthesis.norms import hinf_peak as hinf_peak
    from rbctrl.synthesis.options import DEFAULT_SYNTHESIS as DEFAULT_SYNTHESIS
    from rbctrl.synthesis.options import SynthesisOptions as SynthesisOptions
    from rbctrl.synthesis.polish import fixed_gain_program as fixed_gain_program
    from rbctrl.synthesis.problem import BOUNDARY_MARGIN as BOUNDARY_MARGIN
    from rbctrl.synthesis.problem import Problem as Problem
    from rbctrl.synthesis.problem import check_vertices as check_vertices
    from rbctrl.synthesis.regions import PoleRegion as PoleRegion
    from rbctrl.synthesis.regions import in_region as in_region
    from rbctrl.synthesis.regions import region_blocks as region_blocks
    from rbctrl.synthesis.regions import region_terms as region_terms
    from rbctrl.synthesis.regions import region_violation as region_violation
    from rbctrl.synthesis.result import HINF_RTOL as HINF_RTOL
    from rbctrl.synthesis.result import certify_solution as certify_solution

__all__ = [
    "BLOWUP_GAIN",
    "BOUNDARY_MARGIN",
    "CutSynthesisResult",
    "DEFAULT_CVXPY_SOLVER",
    "DEFAULT_REGION",
    "DEFAULT_SYNTHESIS",
    "DEFAULT_WEIGHTS",
    "FALLBACK",
    "GainBlowupWarning",
    "HINF_RTOL",
    "LMI_TOL",
    "LmiModel",
    "MU_REPAIR_RTOL",
    "NormBoundedResult",
    "PoleRegion",
    "Problem",
    "REGION_MARGIN",
    "REGION_RTOL",
    "SynthesisOptions",
    "SynthesisResult",
    "TIME_LIMIT",
    "Weights",
    "build_lmi_model",
    "build_norm_bounded",
    "certify_solution",
    "check_vertices",
    "closed_loop",
    "fixed_gain_program",
    "frequency_gains",
    "hinf_norm",
    "hinf_peak",
    "in_region",
    "lmi_violations",
    "model_result",
    "region_blocks",
    "region_terms",
    "region_violation",
    "synthesize",
    "synthesize_norm_bounded",
    "synthesize_with_cuts",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "BLOWUP_GAIN": "lmi",
        "BOUNDARY_MARGIN": "problem",
        "CutSynthesisResult": "cutting_plane",
        "DEFAULT_CVXPY_SOLVER": "cvxpy_model",
        "DEFAULT_REGION": "lmi",
        "DEFAULT_SYNTHESIS": "options",
        "DEFAULT_WEIGHTS": "lmi",
        "FALLBACK": "lmi",
        "GainBlowupWarning": "lmi",
        "HINF_RTOL": "result",
        "LMI_TOL": "lmi",
        "LmiModel": "cvxpy_model",
        "MU_REPAIR_RTOL": "lmi",
        "NormBoundedResult": "norm_bounded",
        "PoleRegion": "regions",
        "Problem": "problem",
        "REGION_MARGIN": "lmi",
        "REGION_RTOL": "lmi",
        "SynthesisOptions": "options",
        "SynthesisResult": "lmi",
        "TIME_LIMIT": "lmi",
        "Weights": "lmi",
        "build_lmi_model": "cvxpy_model",
        "build_norm_bounded": "norm_bounded",
        "certify_solution": "result",
        "check_vertices": "problem",
        "closed_loop": "norms",
        "fixed_gain_program": "polish",
        "frequency_gains": "norms",
        "hinf_norm": "norms",
        "hinf_peak": "norms",
        "in_region": "regions",
        "lmi_violations": "cutting_plane",
        "model_result": "cvxpy_model",
        "region_blocks": "regions",
        "region_terms": "regions",
        "region_violation": "regions",
        "synthesize": "lmi",
        "synthesize_norm_bounded": "norm_bounded",
        "synthesize_with_cuts": "cutting_plane",
    },
    (
        "cutting_plane",
        "cvxpy_model",
        "lmi",
        "norm_bounded",
        "norms",
        "options",
        "polish",
        "problem",
        "regions",
        "result",
        "weights",
    ),
)
