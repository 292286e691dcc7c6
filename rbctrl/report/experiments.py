"""The experiment and claim sections of the demo report (Figs. 3–7, the paper's claims).

Each experiment shows its settings (read from results.json), a metric table with units
(a per-joint metric as its worst joint, labelled ", worst joint" — the API's
``Metrics.rms_error`` is the RMS over all joints, labelled ", all joints" when results.json
carries it — every joint in a ``<details>`` table; rows whose value is the same for every
controller, such as a step's max error, are folded in a ``<details>`` table, not repeated),
its figures with a sentence computed from the run, and any divergence record. Rows of
metrics no controller defines (the settling time of a circle) are left out.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from rbctrl.report.captions import (
    CLAIM_NAMES,
    WORST_JOINT,
    caption_circle,
    caption_disturbance,
    caption_monte_carlo,
    caption_step,
    controller_name,
    metric_label,
    setting_label,
)
from rbctrl.report.html import Section, Verdict, table_html
from rbctrl.report.summary import joints_text, verdict_of
from rbctrl.report.values import fmt_num, value_text

__all__ = ["claims_section", "experiments_section", "pickup_section"]

_TITLES = {
    "step": "Step response (Fig. 3)",
    "circle": "Circular path (Fig. 4)",
    "disturbance": "Disturbance rejection (Figs. 5–6)",
    "monte_carlo": "Monte Carlo under mass variation (Fig. 7)",
}
_FIGURES = {
    "step": [("step.png", "Fig. 3 — step response", "step")],
    "circle": [("circle.png", "Fig. 4 — circular path and tracking error", "circle")],
    "disturbance": [
        ("disturbance_error.png", "Fig. 5 — joint error under τ_d", "dist_e"),
        ("disturbance_torque.png", "Fig. 6 — joint torque under τ_d", "dist_tau"),
    ],
    "monte_carlo": [("monte_carlo.png", "Fig. 7 — dispersion under 1 % mass variation", "mc")],
}


#: What a metric written as null (not finite) means.
_MISSING = {"settling_time": "not within 2 %", "settling_time_max_s": "not within 2 %"}


def _diverged(m) -> bool:
    return isinstance(m, dict) and bool(m.get("diverged"))


def _setting_value(v) -> str:
    """A setting as text: numbers by :func:`fmt_num` (round-off as 0), vectors without
    brackets, booleans on/off, the sizing rule in the report's notation."""
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(v, bool):
        return "on" if v else "off"
    if isinstance(v, str):
        if " " not in v:
            return v.replace("_", "-")  # a name such as stick_slip
        for a, b in (
            ("^-1", "⁻¹"),
            ("^2", "²"),
            ("tau_d", "τ_d"),
            ("q0", "θ₀"),
            (" x ", " × "),
            ("<=", "≤"),
            ("2 pi", "2π"),
        ):
            v = v.replace(a, b)
        return v
    return value_text(v, missing="none")


def _flat(entry: dict) -> dict:
    """A results.json entry with a nested block (``dispersion``) as ``dispersion_<key>``."""
    out = {}
    for k, v in entry.items():
        if isinstance(v, dict):
            out.update({f"{k}_{kk}": vv for kk, vv in v.items()})
        else:
            out[k] = v
    return out


def _metric_rows(body: dict, ctrls: list[str]) -> tuple[list, list, list[str]]:
    body = {c: _flat(body[c]) for c in ctrls}
    live = [c for c in ctrls if not _diverged(body[c])]
    keys = list(
        dict.fromkeys(
            k
            for c in live
            for k, v in body[c].items()
            if not isinstance(v, dict) and k not in ("diverged", "time")
        )
    )
    if "dispersion" in keys and "dispersion_std_max_rad" in keys:
        keys.remove("dispersion")  # an alias of the same number
    rows, joint_rows, same = [], [], []
    for k in keys:
        name, unit, scale = metric_label(k)
        vals = [body[c].get(k) if not _diverged(body[c]) else None for c in ctrls]
        present = [v for v in vals if v is not None]
        if not present:
            continue  # not defined for this experiment (e.g. settling time of a circle)
        if (
            len(live) > 1
            and len(present) == len(live)
            and all(
                np.allclose(np.asarray(v, float), np.asarray(present[0], float), rtol=1e-9, atol=0)
                for v in present
            )
        ):
            same.append([f"{name} [{unit}]", np.asarray(present[0], float) * scale])
            continue
        cells = []
        for c, v in zip(ctrls, vals):
            if _diverged(body[c]):
                cells.append(f"diverged at t = {fmt_num(body[c].get('time'), 3)} s")
            elif isinstance(v, list):
                arr = np.asarray([np.nan if x is None else x for x in v], float) * scale
                j = int(np.nanargmax(np.abs(arr))) if np.isfinite(arr).any() else 0
                cells.append(
                    f"{fmt_num(arr[j], 4)} (joint {j + 1})" if arr.size > 1 else float(arr[0])
                )
                for i, x in enumerate(arr):
                    joint_rows.append((k, c, i, x))
            else:
                cells.append(_MISSING.get(k, "n/a") if v is None else float(v) * scale)
        per_joint = any(isinstance(v, list) and len(v) > 1 for v in vals)
        label = f"{name}{WORST_JOINT if per_joint else ''} [{unit}]"
        rows.append([label, *cells])
    return rows, joint_rows, same


def _joint_table(joint_rows, ctrls) -> str:
    table: dict = {}
    for k, c, i, x in joint_rows:
        table.setdefault((k, i), {})[c] = x
    rows = []
    for (k, i), vals in table.items():
        name, unit, _ = metric_label(k)
        rows.append([f"{name}, joint {i + 1} [{unit}]"] + [vals.get(c) for c in ctrls])
    return table_html(["quantity"] + [controller_name(c) for c in ctrls], rows)


def _notes(robot, sim) -> dict:
    exps = sim.experiments
    data = robot.model.createData()

    def gravity(q):
        return pin.computeGeneralizedGravity(robot.model, data, np.asarray(q, float))

    notes = {}
    for key, fn in (
        ("step", lambda: caption_step(exps["step"])),
        ("circle", lambda: caption_circle(exps["circle"])),
        ("dist_e", lambda: caption_disturbance(exps["disturbance"])),
        ("dist_tau", lambda: caption_disturbance(exps["disturbance"], torque=True)),
        (
            "mc",
            lambda: caption_monte_carlo(
                exps["monte_carlo"], exps.get("step"), robot.coulomb, gravity
            ),
        ),
    ):
        try:
            notes[key] = fn()
        except (KeyError, AttributeError, ValueError, IndexError, TypeError):
            notes[key] = ""  # the experiment was not run or lacks the arrays
    return notes


def experiments_section(robot, sim, out: Path) -> Section:
    """Settings, metric table and figures of every experiment in results.json."""
    s = Section("Experiments (Section 6.2)")
    notes = _notes(robot, sim)
    for name, body in sim.results["experiments"].items():
        s.raw(f"<h3>{_TITLES.get(name, name)}</h3>")
        if isinstance(body.get("not_run"), str):
            s.text(body["not_run"])
        settings = body.get("settings") or {}
        if settings:
            s.table(
                ["setting", "value"],
                [[setting_label(k), _setting_value(v)] for k, v in settings.items()],
            )
        ctrls = [c for c in body if c != "settings" and isinstance(body[c], dict)]
        if ctrls:
            rows, joint_rows, same = _metric_rows(body, ctrls)
            s.table(["quantity"] + [controller_name(c) for c in ctrls], rows)
            if same:
                s.details(
                    f"equal for every controller ({len(same)} "
                    f"{'quantity' if len(same) == 1 else 'quantities'}, not a comparison)",
                    table_html(["quantity", "value"], same),
                )
            if joint_rows:
                s.details("every joint", _joint_table(joint_rows, ctrls))
        for fname, cap, key in _FIGURES.get(name, []):
            if (out / "figures" / fname).is_file():
                s.figure(out / "figures" / fname, cap, notes.get(key, ""))
    return s


def claims_section(sim) -> Section:
    """The paper's claims as measured ratios PD / H∞, with per-joint verdicts if present."""
    s = Section("The paper's claims, measured")
    rows = []
    for k, c in sim.results.get("claims", {}).items():
        name, unit, scale = metric_label(c.get("metric", ""))
        if len(c.get("pd_per_joint") or ()) > 1 and "joint" not in name:
            name += WORST_JOINT
        verdict = verdict_of(c)
        if c.get("pd_left_range") or c.get("verdict") == "not judged":  # left its range
            hinf = float(c["hinf"]) * scale if c.get("hinf") is not None else "diverged"
            left = "the baseline left its range"
            rows.append([CLAIM_NAMES.get(k, k), f"{name} [{unit}]", "left its range", hinf,
                         "not compared", Verdict(verdict), left])  # fmt: skip
            continue
        rows.append(
            [
                CLAIM_NAMES.get(k, k),
                f"{name} [{unit}]",
                float(c["pd"]) * scale,
                float(c["hinf"]) * scale,
                f"×{fmt_num(c['ratio'], 3)}",
                Verdict(verdict),
                joints_text(c) or "–",
            ]
        )
    s.table(["claim", "metric", "PD", "H∞", "PD / H∞", "verdict", "per joint"], rows)
    s.text("A claim holds when PD / H∞ > 1 (H∞ better).")
    return s


def pickup_section(sim, out: Path) -> Section | None:
    """The pick-up experiment (a design over a payload): per controller and joint, the
    largest error before and after the payload is grasped; ``None`` without one."""
    body = sim.results.get("pickup")
    if not body:
        return None
    s = Section("Pick-up: the arm grasps the payload mid-path, the model does not know")
    st = body.get("settings") or {}
    if st:
        s.table(
            ["setting", "value"], [[setting_label(k), _setting_value(v)] for k, v in st.items()]
        )
    per = body["per_joint"]
    ctrls = list(per)
    n = len(next(iter(per.values()))["max_error_after_rad"])
    rows = []
    for i in range(n):
        rows.append(
            [f"joint {i + 1}"]
            + [fmt_num(per[c]["max_error_before_rad"][i], 3) for c in ctrls]
            + [fmt_num(per[c]["max_error_after_rad"][i], 3) for c in ctrls]
        )
    head = ["joint"] + [f"{controller_name(c)} before [rad]" for c in ctrls]
    head += [f"{controller_name(c)} after [rad]" for c in ctrls]
    s.table(head, rows)
    worst = {c: max(per[c]["max_error_after_rad"]) for c in ctrls}
    if "hinf" in worst and "pd" in worst and worst["hinf"] > 0:
        s.text(
            f"After the pick-up the largest joint error is {fmt_num(worst['hinf'], 3)} rad with "
            f"rbctrl's K and {fmt_num(worst['pd'], 3)} rad with PD "
            f"({fmt_num(worst['pd'] / worst['hinf'], 3)}× larger)."
        )
    for c, chk in (body.get("lambda_bound_check") or {}).items():  # issue 19 item 3
        err = max(x for x in chk["steady_error_rad"] if x is not None)
        verdict = "within" if chk["holds"] else "NOT within"
        s.text(
            f"Model mismatch (λ): holding θ₀ still with the payload, {controller_name(c)}'s "
            f"largest steady joint error is {fmt_num(err, 3)} rad against the certified "
            f"{fmt_num(max(chk['steady_bound_rad']), 3)} rad (bound / error = "
            f"{fmt_num(chk['steady_ratio_of_largest'], 3)}; {verdict} the bound on every "
            f"joint). The bound covers {chk.get('covers') or 'the design set'}."
        )
    fig = out / "figures" / "pickup.png"
    if fig.is_file():
        s.figure(fig, "Joint errors through the pick-up (dashed line: the grasp)", "")
    sweep = out / "figures" / "payload_sweep.png"
    if sweep.is_file():
        s.figure(
            sweep,
            "Worst fresh-plant H∞ norm against the payload mass (shaded: the design's range)",
            "The frozen-state norm sees the payload through η and φ only; its gravity acts "
            "through λ, which the pick-up above shows.",
        )
    return s
