"""The offline report and its parts: the HTML page and number format (:mod:`.html`), text
tables (:mod:`.tables`), computed captions (:mod:`.captions`), figures (:mod:`.plots`),
notebook helpers (:mod:`.notebook`), and the summary card, paper sections and experiment
sections (:mod:`.summary`, :mod:`.sections`, :mod:`.experiments`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rbctrl.core.lazy import lazy_exports

if TYPE_CHECKING:
    from rbctrl.report.captions import ALL_JOINTS as ALL_JOINTS
    from rbctrl.report.captions import CLAIM_NAMES as CLAIM_NAMES
    from rbctrl.report.captions import WORST_JOINT as WORST_JOINT
    from rbctrl.report.captions import caption_circle as caption_circle
    from rbctrl.report.captions import caption_disturbance as caption_disturbance
    from rbctrl.report.captions import caption_monte_carlo as caption_monte_carlo
    from rbctrl.report.captions import caption_step as caption_step
    from rbctrl.report.captions import controller_name as controller_name
    from rbctrl.report.captions import metric as metric
    from rbctrl.report.captions import metric_label as metric_label
    from rbctrl.report.captions import parameter_unit as parameter_unit
    from rbctrl.report.captions import setting_label as setting_label
    from rbctrl.report.experiments import claims_section as claims_section
    from rbctrl.report.experiments import experiments_section as experiments_section
    from rbctrl.report.experiments import pickup_section as pickup_section
    from rbctrl.report.figure_layout import Margins as Margins
    from rbctrl.report.figure_layout import fixed_margins as fixed_margins
    from rbctrl.report.figure_layout import log_decades as log_decades
    from rbctrl.report.figure_layout import pow10_label as pow10_label
    from rbctrl.report.figure_layout import thin as thin
    from rbctrl.report.guarantee import SET_COVERAGE as SET_COVERAGE
    from rbctrl.report.guarantee import certificate_lines as certificate_lines
    from rbctrl.report.guarantee import named_certificates as named_certificates
    from rbctrl.report.html import MATRIX_COLUMNS as MATRIX_COLUMNS
    from rbctrl.report.html import Pct as Pct
    from rbctrl.report.html import Raw as Raw
    from rbctrl.report.html import Section as Section
    from rbctrl.report.html import Verdict as Verdict
    from rbctrl.report.html import fmt_num as fmt_num
    from rbctrl.report.html import fmt_pct as fmt_pct
    from rbctrl.report.html import heatmap_html as heatmap_html
    from rbctrl.report.html import matrix_html as matrix_html
    from rbctrl.report.html import render_report as render_report
    from rbctrl.report.html import summary_card as summary_card
    from rbctrl.report.html import table_html as table_html
    from rbctrl.report.html import write_report as write_report
    from rbctrl.report.notebook import html_table as html_table
    from rbctrl.report.notebook import inline_html as inline_html
    from rbctrl.report.notebook import quick_mode as quick_mode
    from rbctrl.report.plots import COLORS as COLORS
    from rbctrl.report.plots import NAMES as NAMES
    from rbctrl.report.plots import circle_figure as circle_figure
    from rbctrl.report.plots import disturbance_error_figure as disturbance_error_figure
    from rbctrl.report.plots import disturbance_torque_figure as disturbance_torque_figure
    from rbctrl.report.plots import monte_carlo_figure as monte_carlo_figure
    from rbctrl.report.plots import plot_circle as plot_circle
    from rbctrl.report.plots import plot_disturbance_error as plot_disturbance_error
    from rbctrl.report.plots import plot_disturbance_torque as plot_disturbance_torque
    from rbctrl.report.plots import plot_monte_carlo as plot_monte_carlo
    from rbctrl.report.plots import plot_step as plot_step
    from rbctrl.report.plots import step_figure as step_figure
    from rbctrl.report.sections import body_sections as body_sections
    from rbctrl.report.summary import joints_text as joints_text
    from rbctrl.report.summary import machine_text as machine_text
    from rbctrl.report.summary import region_text as region_text
    from rbctrl.report.summary import summary_items as summary_items
    from rbctrl.report.summary import verdict_of as verdict_of
    from rbctrl.report.summary import weights_text as weights_text
    from rbctrl.report.tables import bounds_table as bounds_table
    from rbctrl.report.values import ZERO_RTOL as ZERO_RTOL
    from rbctrl.report.values import block_rows as block_rows
    from rbctrl.report.values import clean as clean
    from rbctrl.report.values import human_key as human_key
    from rbctrl.report.values import human_name as human_name
    from rbctrl.report.values import value_html as value_html
    from rbctrl.report.values import value_text as value_text

__all__ = [
    "ALL_JOINTS",
    "CLAIM_NAMES",
    "COLORS",
    "MATRIX_COLUMNS",
    "Margins",
    "NAMES",
    "Pct",
    "Raw",
    "SET_COVERAGE",
    "Section",
    "Verdict",
    "WORST_JOINT",
    "ZERO_RTOL",
    "block_rows",
    "body_sections",
    "bounds_table",
    "caption_circle",
    "caption_disturbance",
    "caption_monte_carlo",
    "caption_step",
    "certificate_lines",
    "circle_figure",
    "claims_section",
    "clean",
    "controller_name",
    "disturbance_error_figure",
    "disturbance_torque_figure",
    "experiments_section",
    "fixed_margins",
    "fmt_num",
    "fmt_pct",
    "heatmap_html",
    "html_table",
    "human_key",
    "human_name",
    "inline_html",
    "joints_text",
    "log_decades",
    "machine_text",
    "matrix_html",
    "metric",
    "metric_label",
    "monte_carlo_figure",
    "named_certificates",
    "parameter_unit",
    "pickup_section",
    "plot_circle",
    "plot_disturbance_error",
    "plot_disturbance_torque",
    "plot_monte_carlo",
    "plot_step",
    "pow10_label",
    "quick_mode",
    "region_text",
    "render_report",
    "setting_label",
    "step_figure",
    "summary_card",
    "summary_items",
    "table_html",
    "thin",
    "value_html",
    "value_text",
    "verdict_of",
    "weights_text",
    "write_report",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "ALL_JOINTS": "captions",
        "CLAIM_NAMES": "captions",
        "COLORS": "plots",
        "MATRIX_COLUMNS": "html",
        "Margins": "figure_layout",
        "NAMES": "plots",
        "Pct": "html",
        "Raw": "html",
        "SET_COVERAGE": "guarantee",
        "Section": "html",
        "Verdict": "html",
        "WORST_JOINT": "captions",
        "ZERO_RTOL": "values",
        "block_rows": "values",
        "body_sections": "sections",
        "bounds_table": "tables",
        "caption_circle": "captions",
        "caption_disturbance": "captions",
        "caption_monte_carlo": "captions",
        "caption_step": "captions",
        "certificate_lines": "guarantee",
        "circle_figure": "plots",
        "claims_section": "experiments",
        "clean": "values",
        "controller_name": "captions",
        "disturbance_error_figure": "plots",
        "disturbance_torque_figure": "plots",
        "experiments_section": "experiments",
        "fixed_margins": "figure_layout",
        "fmt_num": "html",
        "fmt_pct": "html",
        "heatmap_html": "html",
        "html_table": "notebook",
        "human_key": "values",
        "human_name": "values",
        "inline_html": "notebook",
        "joints_text": "summary",
        "log_decades": "figure_layout",
        "machine_text": "summary",
        "matrix_html": "html",
        "metric": "captions",
        "metric_label": "captions",
        "monte_carlo_figure": "plots",
        "named_certificates": "guarantee",
        "parameter_unit": "captions",
        "pickup_section": "experiments",
        "plot_circle": "plots",
        "plot_disturbance_error": "plots",
        "plot_disturbance_torque": "plots",
        "plot_monte_carlo": "plots",
        "plot_step": "plots",
        "pow10_label": "figure_layout",
        "quick_mode": "notebook",
        "region_text": "summary",
        "render_report": "html",
        "setting_label": "captions",
        "step_figure": "plots",
        "summary_card": "html",
        "summary_items": "summary",
        "table_html": "html",
        "thin": "figure_layout",
        "value_html": "values",
        "value_text": "values",
        "verdict_of": "summary",
        "weights_text": "summary",
        "write_report": "html",
    },
    (
        "captions",
        "experiments",
        "figure_layout",
        "guarantee",
        "html",
        "notebook",
        "plots",
        "sections",
        "summary",
        "tables",
        "values",
    ),
)
