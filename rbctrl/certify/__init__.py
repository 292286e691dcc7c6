"""Certification of a designed gain, independent of the LMI that produced it: fresh-plant
checks (:mod:`.samples`), the named certificates and their ε (:mod:`.certificates`), the
worst-case search (:mod:`.worstcase`), the zero-order-hold check (:mod:`.sampled_data`),
the checks a design runs (:mod:`.checks`) and the user-facing certificate (:mod:`.certificate`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rbctrl.core.lazy import lazy_exports

if TYPE_CHECKING:
    from rbctrl.certify.certificate import Certificate as Certificate
    from rbctrl.certify.certificate import read_norm as read_norm
    from rbctrl.certify.certificates import DEFAULT_BETA as DEFAULT_BETA
    from rbctrl.certify.certificates import PolytopeCertificate as PolytopeCertificate
    from rbctrl.certify.certificates import SampledCertificate as SampledCertificate
    from rbctrl.certify.certificates import ScenarioCertificate as ScenarioCertificate
    from rbctrl.certify.certificates import coverage_interval as coverage_interval
    from rbctrl.certify.certificates import decision_variables as decision_variables
    from rbctrl.certify.certificates import polytope_certificate as polytope_certificate
    from rbctrl.certify.certificates import sampled_certificate as sampled_certificate
    from rbctrl.certify.certificates import sampled_epsilon as sampled_epsilon
    from rbctrl.certify.certificates import scenario_certificate as scenario_certificate
    from rbctrl.certify.certificates import scenario_epsilon as scenario_epsilon
    from rbctrl.certify.checks import CONTROL_PERIOD as CONTROL_PERIOD
    from rbctrl.certify.checks import COVERAGE_BATCH as COVERAGE_BATCH
    from rbctrl.certify.checks import COVERAGE_DRAWS as COVERAGE_DRAWS
    from rbctrl.certify.checks import POLYTOPE_COVERAGE as POLYTOPE_COVERAGE
    from rbctrl.certify.checks import DesignChecks as DesignChecks
    from rbctrl.certify.checks import SearchedChecks as SearchedChecks
    from rbctrl.certify.checks import coverage_draws as coverage_draws
    from rbctrl.certify.checks import design_coverage as design_coverage
    from rbctrl.certify.checks import design_worst_case as design_worst_case
    from rbctrl.certify.checks import fresh_plant_check as fresh_plant_check
    from rbctrl.certify.checks import fresh_plants as fresh_plants
    from rbctrl.certify.checks import run_checks as run_checks
    from rbctrl.certify.checks import search_checks as search_checks
    from rbctrl.certify.checks import set_coverage as set_coverage
    from rbctrl.certify.checks import share_inside as share_inside
    from rbctrl.certify.invariant_ellipsoid import ALPHA_FRACTIONS as ALPHA_FRACTIONS
    from rbctrl.certify.invariant_ellipsoid import peak_bound as peak_bound
    from rbctrl.certify.invariant_ellipsoid import solve_ellipsoid_sdp as solve_ellipsoid_sdp
    from rbctrl.certify.invariant_ellipsoid import verified_peak as verified_peak
    from rbctrl.certify.lambda_bound import DEFAULT_MARGIN as DEFAULT_MARGIN
    from rbctrl.certify.lambda_bound import MAX_CORNERS as MAX_CORNERS
    from rbctrl.certify.lambda_bound import PEAK_MAX_JOINTS as PEAK_MAX_JOINTS
    from rbctrl.certify.lambda_bound import SEARCH_MARGIN as SEARCH_MARGIN
    from rbctrl.certify.lambda_bound import LambdaBound as LambdaBound
    from rbctrl.certify.lambda_bound import covers_text as covers_text
    from rbctrl.certify.lambda_bound import error_sentence as error_sentence
    from rbctrl.certify.lambda_bound import steady_bound as steady_bound
    from rbctrl.certify.lambda_steady import DEFAULT_CHECK as DEFAULT_CHECK
    from rbctrl.certify.lambda_steady import DEFAULT_STARTS as DEFAULT_STARTS
    from rbctrl.certify.lambda_steady import DEFAULT_STATES as DEFAULT_STATES
    from rbctrl.certify.sampled_data import NYQUIST_FRACTION as NYQUIST_FRACTION
    from rbctrl.certify.sampled_data import SampledDataCheck as SampledDataCheck
    from rbctrl.certify.sampled_data import SampledDataWarning as SampledDataWarning
    from rbctrl.certify.sampled_data import check_sampled_data as check_sampled_data
    from rbctrl.certify.sampled_data import dhinf_norm as dhinf_norm
    from rbctrl.certify.sampled_data import dhinf_norm_sweep as dhinf_norm_sweep
    from rbctrl.certify.sampled_data import sampled_closed_loop as sampled_closed_loop
    from rbctrl.certify.sampled_data import zoh as zoh
    from rbctrl.certify.samples import DEFAULT_PLANTS as DEFAULT_PLANTS
    from rbctrl.certify.samples import GRID_STATES as GRID_STATES
    from rbctrl.certify.samples import SEARCH_BAND as SEARCH_BAND
    from rbctrl.certify.samples import SEARCH_CAP as SEARCH_CAP
    from rbctrl.certify.samples import SEARCH_TOP as SEARCH_TOP
    from rbctrl.certify.samples import SampleCheck as SampleCheck
    from rbctrl.certify.samples import check_plants as check_plants
    from rbctrl.certify.samples import check_samples as check_samples
    from rbctrl.certify.samples import independent_models as independent_models
    from rbctrl.certify.samples import plant_screen as plant_screen
    from rbctrl.certify.state_search import SEARCH_ITER as SEARCH_ITER
    from rbctrl.certify.state_search import norm_gradient as norm_gradient
    from rbctrl.certify.worstcase import DEFAULT_K_SIGMA as DEFAULT_K_SIGMA
    from rbctrl.certify.worstcase import POLISH_RTOL as POLISH_RTOL
    from rbctrl.certify.worstcase import POLISH_WINDOW as POLISH_WINDOW
    from rbctrl.certify.worstcase import WorstCase as WorstCase
    from rbctrl.certify.worstcase import plant_bodies as plant_bodies
    from rbctrl.certify.worstcase import plant_model as plant_model
    from rbctrl.certify.worstcase import searched_columns as searched_columns
    from rbctrl.certify.worstcase import worst_case as worst_case

__all__ = [
    "ALPHA_FRACTIONS",
    "CONTROL_PERIOD",
    "COVERAGE_BATCH",
    "COVERAGE_DRAWS",
    "Certificate",
    "DEFAULT_BETA",
    "DEFAULT_CHECK",
    "DEFAULT_K_SIGMA",
    "DEFAULT_MARGIN",
    "DEFAULT_PLANTS",
    "DEFAULT_STARTS",
    "DEFAULT_STATES",
    "DesignChecks",
    "GRID_STATES",
    "LambdaBound",
    "MAX_CORNERS",
    "NYQUIST_FRACTION",
    "PEAK_MAX_JOINTS",
    "POLISH_RTOL",
    "POLISH_WINDOW",
    "POLYTOPE_COVERAGE",
    "PolytopeCertificate",
    "SEARCH_BAND",
    "SEARCH_CAP",
    "SEARCH_ITER",
    "SEARCH_MARGIN",
    "SEARCH_TOP",
    "SampleCheck",
    "SampledCertificate",
    "SampledDataCheck",
    "SampledDataWarning",
    "ScenarioCertificate",
    "SearchedChecks",
    "WorstCase",
    "check_plants",
    "check_sampled_data",
    "check_samples",
    "coverage_draws",
    "coverage_interval",
    "covers_text",
    "decision_variables",
    "design_coverage",
    "design_worst_case",
    "dhinf_norm",
    "dhinf_norm_sweep",
    "error_sentence",
    "fresh_plant_check",
    "fresh_plants",
    "independent_models",
    "norm_gradient",
    "peak_bound",
    "plant_bodies",
    "plant_model",
    "plant_screen",
    "polytope_certificate",
    "read_norm",
    "run_checks",
    "sampled_certificate",
    "sampled_closed_loop",
    "sampled_epsilon",
    "scenario_certificate",
    "scenario_epsilon",
    "search_checks",
    "searched_columns",
    "set_coverage",
    "share_inside",
    "solve_ellipsoid_sdp",
    "steady_bound",
    "verified_peak",
    "worst_case",
    "zoh",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "ALPHA_FRACTIONS": "invariant_ellipsoid",
        "CONTROL_PERIOD": "checks",
        "COVERAGE_BATCH": "checks",
        "COVERAGE_DRAWS": "checks",
        "Certificate": "certificate",
        "DEFAULT_BETA": "certificates",
        "DEFAULT_CHECK": "lambda_steady",
        "DEFAULT_K_SIGMA": "worstcase",
        "DEFAULT_MARGIN": "lambda_bound",
        "DEFAULT_PLANTS": "samples",
        "DEFAULT_STARTS": "lambda_steady",
        "DEFAULT_STATES": "lambda_steady",
        "DesignChecks": "checks",
        "GRID_STATES": "samples",
        "LambdaBound": "lambda_bound",
        "MAX_CORNERS": "lambda_bound",
        "NYQUIST_FRACTION": "sampled_data",
        "PEAK_MAX_JOINTS": "lambda_bound",
        "POLISH_RTOL": "worstcase",
        "POLISH_WINDOW": "worstcase",
        "POLYTOPE_COVERAGE": "checks",
        "PolytopeCertificate": "certificates",
        "SEARCH_BAND": "samples",
        "SEARCH_CAP": "samples",
        "SEARCH_ITER": "state_search",
        "SEARCH_MARGIN": "lambda_bound",
        "SEARCH_TOP": "samples",
        "SampleCheck": "samples",
        "SampledCertificate": "certificates",
        "SampledDataCheck": "sampled_data",
        "SampledDataWarning": "sampled_data",
        "ScenarioCertificate": "certificates",
        "SearchedChecks": "checks",
        "WorstCase": "worstcase",
        "check_plants": "samples",
        "check_sampled_data": "sampled_data",
        "check_samples": "samples",
        "coverage_draws": "checks",
        "coverage_interval": "certificates",
        "covers_text": "lambda_bound",
        "decision_variables": "certificates",
        "design_coverage": "checks",
        "design_worst_case": "checks",
        "dhinf_norm": "sampled_data",
        "dhinf_norm_sweep": "sampled_data",
        "error_sentence": "lambda_bound",
        "fresh_plant_check": "checks",
        "fresh_plants": "checks",
        "independent_models": "samples",
        "norm_gradient": "state_search",
        "peak_bound": "invariant_ellipsoid",
        "plant_bodies": "worstcase",
        "plant_model": "worstcase",
        "plant_screen": "samples",
        "polytope_certificate": "certificates",
        "read_norm": "certificate",
        "run_checks": "checks",
        "sampled_certificate": "certificates",
        "sampled_closed_loop": "sampled_data",
        "sampled_epsilon": "certificates",
        "scenario_certificate": "certificates",
        "scenario_epsilon": "certificates",
        "search_checks": "checks",
        "searched_columns": "worstcase",
        "set_coverage": "checks",
        "share_inside": "checks",
        "solve_ellipsoid_sdp": "invariant_ellipsoid",
        "steady_bound": "lambda_bound",
        "verified_peak": "invariant_ellipsoid",
        "worst_case": "worstcase",
        "zoh": "sampled_data",
    },
    (
        "certificate",
        "certificates",
        "checks",
        "invariant_ellipsoid",
        "lambda_bound",
        "lambda_steady",
        "sampled_data",
        "samples",
        "state_search",
        "worstcase",
    ),
)
