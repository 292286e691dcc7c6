"""Parametric uncertainty, Eq. (15) of the paper (:mod:`.spec`), and the batched
Latin-Hypercube Monte Carlo of η, λ, φ, Eqs. (12)–(13) (:mod:`.sampling`); the readings
that reproduce Tables 2–3 (:mod:`.reproduction`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rbctrl.core.lazy import lazy_exports

if TYPE_CHECKING:
    from rbctrl.uncertainty.batch_inverse import spd_inverse as spd_inverse
    from rbctrl.uncertainty.body_sampling import body_regressors as body_regressors
    from rbctrl.uncertainty.body_sampling import fill_error_models as fill_error_models
    from rbctrl.uncertainty.inertia_sampling import compose_parameters as compose_parameters
    from rbctrl.uncertainty.inertia_sampling import (
        is_physically_consistent as is_physically_consistent,
    )
    from rbctrl.uncertainty.inertia_sampling import principal_moments as principal_moments
    from rbctrl.uncertainty.inertia_sampling import pseudo_inertia as pseudo_inertia
    from rbctrl.uncertainty.inertia_sampling import (
        pseudo_inertia_eigenvalues as pseudo_inertia_eigenvalues,
    )
    from rbctrl.uncertainty.inertia_sampling import (
        robot_with_body_parameters as robot_with_body_parameters,
    )
    from rbctrl.uncertainty.inertia_sampling import sample_body_parameters as sample_body_parameters
    from rbctrl.uncertainty.inertia_sampling import split_parameters as split_parameters
    from rbctrl.uncertainty.lhs import latin_hypercube as latin_hypercube
    from rbctrl.uncertainty.lhs import stream_generator as stream_generator
    from rbctrl.uncertainty.options import DEFAULT_SAMPLING as DEFAULT_SAMPLING
    from rbctrl.uncertainty.options import QUICK_SAMPLING as QUICK_SAMPLING
    from rbctrl.uncertainty.options import SamplingOptions as SamplingOptions
    from rbctrl.uncertainty.options import fresh_seed as fresh_seed
    from rbctrl.uncertainty.paired import body_jacobians as body_jacobians
    from rbctrl.uncertainty.paired import paired_error_models as paired_error_models
    from rbctrl.uncertainty.paired import spatial_inertias as spatial_inertias
    from rbctrl.uncertainty.parameter import UncertainParameter as UncertainParameter
    from rbctrl.uncertainty.payload import MAX_PAYLOAD_FACTOR as MAX_PAYLOAD_FACTOR
    from rbctrl.uncertainty.payload import PAYLOAD_SHAPES as PAYLOAD_SHAPES
    from rbctrl.uncertainty.payload import PayloadSpec as PayloadSpec
    from rbctrl.uncertainty.payload import attach_payload as attach_payload
    from rbctrl.uncertainty.payload import fix_payload_mass as fix_payload_mass
    from rbctrl.uncertainty.payload import make_payload as make_payload
    from rbctrl.uncertainty.payload import parse_payload as parse_payload
    from rbctrl.uncertainty.payload import payload_mass_range as payload_mass_range
    from rbctrl.uncertainty.payload import payload_spec_path as payload_spec_path
    from rbctrl.uncertainty.reproduction import paper_reading_tables as paper_reading_tables
    from rbctrl.uncertainty.sampling import MAX_SAMPLE_BYTES as MAX_SAMPLE_BYTES
    from rbctrl.uncertainty.sampling import ErrorModelSamples as ErrorModelSamples
    from rbctrl.uncertainty.sampling import draw_parameters as draw_parameters
    from rbctrl.uncertainty.sampling import draw_states as draw_states
    from rbctrl.uncertainty.sampling import link_dynamics as link_dynamics
    from rbctrl.uncertainty.sampling import needs_body_parameters as needs_body_parameters
    from rbctrl.uncertainty.sampling import parameter_factors as parameter_factors
    from rbctrl.uncertainty.sampling import sample_error_models as sample_error_models
    from rbctrl.uncertainty.spec import DEFAULT_SIGMA_PERCENT as DEFAULT_SIGMA_PERCENT
    from rbctrl.uncertainty.spec import UncertaintySpec as UncertaintySpec
    from rbctrl.uncertainty.spec import default_spec as default_spec
    from rbctrl.uncertainty.spec import load_spec as load_spec
    from rbctrl.uncertainty.spec_entries import (
        MAX_POSITIVE_SIGMA_PERCENT as MAX_POSITIVE_SIGMA_PERCENT,
    )
    from rbctrl.uncertainty.spec_entries import parse_parameter as parse_parameter
    from rbctrl.uncertainty.spec_entries import plausible_reach as plausible_reach
    from rbctrl.uncertainty.spec_types import MAX_SPEC_MAGNITUDE as MAX_SPEC_MAGNITUDE
    from rbctrl.uncertainty.spec_types import check_spec_types as check_spec_types
    from rbctrl.uncertainty.spec_types import is_number as is_number

__all__ = [
    "DEFAULT_SAMPLING",
    "DEFAULT_SIGMA_PERCENT",
    "ErrorModelSamples",
    "MAX_PAYLOAD_FACTOR",
    "MAX_POSITIVE_SIGMA_PERCENT",
    "MAX_SAMPLE_BYTES",
    "MAX_SPEC_MAGNITUDE",
    "PAYLOAD_SHAPES",
    "PayloadSpec",
    "QUICK_SAMPLING",
    "SamplingOptions",
    "UncertainParameter",
    "UncertaintySpec",
    "attach_payload",
    "body_jacobians",
    "body_regressors",
    "check_spec_types",
    "compose_parameters",
    "default_spec",
    "draw_parameters",
    "draw_states",
    "fill_error_models",
    "fix_payload_mass",
    "fresh_seed",
    "is_number",
    "is_physically_consistent",
    "latin_hypercube",
    "link_dynamics",
    "load_spec",
    "make_payload",
    "needs_body_parameters",
    "paired_error_models",
    "paper_reading_tables",
    "parameter_factors",
    "parse_parameter",
    "parse_payload",
    "payload_mass_range",
    "payload_spec_path",
    "plausible_reach",
    "principal_moments",
    "pseudo_inertia",
    "pseudo_inertia_eigenvalues",
    "robot_with_body_parameters",
    "sample_body_parameters",
    "sample_error_models",
    "spatial_inertias",
    "spd_inverse",
    "split_parameters",
    "stream_generator",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "DEFAULT_SAMPLING": "options",
        "DEFAULT_SIGMA_PERCENT": "spec",
        "ErrorModelSamples": "sampling",
        "MAX_PAYLOAD_FACTOR": "payload",
        "MAX_POSITIVE_SIGMA_PERCENT": "spec_entries",
        "MAX_SAMPLE_BYTES": "sampling",
        "MAX_SPEC_MAGNITUDE": "spec_types",
        "PAYLOAD_SHAPES": "payload",
        "PayloadSpec": "payload",
        "QUICK_SAMPLING": "options",
        "SamplingOptions": "options",
        "UncertainParameter": "parameter",
        "UncertaintySpec": "spec",
        "attach_payload": "payload",
        "body_jacobians": "paired",
        "body_regressors": "body_sampling",
        "check_spec_types": "spec_types",
        "compose_parameters": "inertia_sampling",
        "default_spec": "spec",
        "draw_parameters": "sampling",
        "draw_states": "sampling",
        "fill_error_models": "body_sampling",
        "fix_payload_mass": "payload",
        "fresh_seed": "options",
        "is_number": "spec_types",
        "is_physically_consistent": "inertia_sampling",
        "latin_hypercube": "lhs",
        "link_dynamics": "sampling",
        "load_spec": "spec",
        "make_payload": "payload",
        "needs_body_parameters": "sampling",
        "paired_error_models": "paired",
        "paper_reading_tables": "reproduction",
        "parameter_factors": "sampling",
        "parse_parameter": "spec_entries",
        "parse_payload": "payload",
        "payload_mass_range": "payload",
        "payload_spec_path": "payload",
        "plausible_reach": "spec_entries",
        "principal_moments": "inertia_sampling",
        "pseudo_inertia": "inertia_sampling",
        "pseudo_inertia_eigenvalues": "inertia_sampling",
        "robot_with_body_parameters": "inertia_sampling",
        "sample_body_parameters": "inertia_sampling",
        "sample_error_models": "sampling",
        "spatial_inertias": "paired",
        "spd_inverse": "batch_inverse",
        "split_parameters": "inertia_sampling",
        "stream_generator": "lhs",
    },
    (
        "batch_inverse",
        "body_sampling",
        "inertia_sampling",
        "lhs",
        "options",
        "paired",
        "parameter",
        "payload",
        "reproduction",
        "sampling",
        "spec",
        "spec_entries",
        "spec_types",
    ),
)
