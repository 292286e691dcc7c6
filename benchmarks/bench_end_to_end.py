"""End-to-end benchmarks for ``benchmarks/run.py``: fresh ``rbctrl`` processes, as a user runs them.

Every row starts a new process (so imports, the robot's files and every figure are paid as a
user pays them) and reads its resources from ``os.wait4``: wall time, CPU time (user + system,
all threads) and peak resident memory. Rows that compare two commands (``rbctrl --help`` against
``python -c "import pinocchio"``) run them interleaved and keep the best of each. The machine's
load average is recorded before and after each row: on a shared machine the wall time of a
single-threaded command is its CPU time stretched by the load.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = [
    "compile_bytecode",
    "demo_stages",
    "import_rows",
    "pytest_row",
    "rbctrl_command",
    "run_child",
    "show_command",
    "slowest_tests",
    "user_rows",
]


def compile_bytecode() -> int:
    """Write the bytecode of rbctrl's modules once (what ``pip install .`` does at install),
    so that fresh processes do not compile ~150 modules at every start when the environment
    sets ``PYTHONDONTWRITEBYTECODE`` or the package is an editable checkout; the number of
    modules compiled (0 when all were current)."""
    import compileall
    import py_compile

    import rbctrl

    root = Path(rbctrl.__file__).resolve().parent
    before = sum(1 for _ in root.rglob("__pycache__/*.pyc"))
    compileall.compile_dir(
        root, quiet=1, invalidation_mode=py_compile.PycInvalidationMode.TIMESTAMP
    )
    return sum(1 for _ in root.rglob("__pycache__/*.pyc")) - before


def rbctrl_command() -> list[str]:
    """The ``rbctrl`` console script of this interpreter's environment (or ``python -c``)."""
    script = Path(sys.executable).with_name("rbctrl")
    if script.exists():
        return [str(script)]
    found = shutil.which("rbctrl")
    if found:
        return [found]
    return [sys.executable, "-c", "import sys; from rbctrl.cli.main import main; sys.exit(main())"]


def _load() -> float | None:
    return os.getloadavg()[0] if hasattr(os, "getloadavg") else None


def run_child(cmd: list[str], cwd: Path | None = None, expect: int = 0) -> dict:
    """Run ``cmd`` in a fresh process; its wall [s], CPU [s], peak RSS [MB] and stderr's
    last line. An exit status other than ``expect`` raises."""
    with tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        err.seek(0)
        tail = err.read()[-2000:].decode(errors="replace")
    if proc.returncode != expect:
        raise RuntimeError(f"{' '.join(cmd)} exited with {proc.returncode}: {tail}")
    return {
        "last_line": (tail.strip().splitlines() or [""])[-1],
        "wall_s": wall,
        "cpu_s": usage.ru_utime + usage.ru_stime,
        "max_rss_mb": usage.ru_maxrss / 1024.0,  # kB on Linux
    }


def show_command(cmd: list[str]) -> str:
    """The command as a user types it: file names instead of this machine's paths."""
    return " ".join(Path(a).name if os.path.isabs(a) else a for a in cmd)


def demo_stages(folder: Path) -> dict | None:
    """The stage times an ``rbctrl demo`` run wrote into ``<out>/demo.json`` under ``folder``
    (wall and main-process CPU [s] of uncertainty, design, simulation, animation, report;
    the simulation's wall split into experiments, Monte Carlo wait, figures and files), or
    None when no demo ran there."""
    import json

    for path in sorted(folder.glob("*/demo.json")):
        stages = json.loads(path.read_text()).get("stages")
        if isinstance(stages, dict):
            return stages
    return None


def _row(
    name: str, cmd: list[str], repeats: int = 1, cwd: Path | None = None, expect: int = 0
) -> dict:
    """One command, best of ``repeats`` fresh runs, in ``cwd`` or else an empty folder; a
    demo's row carries the stage times of its best run (:func:`demo_stages`); a command
    expected to fail (exit status ``expect``) carries its one-line error."""
    load0 = _load()
    best: dict | None = None
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as tmp:
            res = run_child(cmd, cwd=cwd or Path(tmp), expect=expect)
            res["stages"] = demo_stages(cwd or Path(tmp))
        if best is None or res["wall_s"] < best["wall_s"]:
            best = res
    assert best is not None
    extra = {"stages": best["stages"]} if best["stages"] else {}
    unit = "s wall, fresh process (baseline: its CPU s)"
    if expect:
        extra["error"] = best["last_line"]
        unit += f"; exit {expect}: {best['last_line'][:48]}…"
    return {
        "name": name,
        "value": best["wall_s"],
        "unit": unit,
        "baseline": best["cpu_s"],
        "ratio": best["wall_s"] / best["cpu_s"],
        "max_rss_mb": best["max_rss_mb"],
        "command": show_command(cmd),
        "load_before_after": [load0, _load()],
        **extra,
    }


def user_rows(quick: bool) -> list[dict]:
    """The commands of issue 24's table, each in a fresh process (``--out`` in a temporary
    folder): ``rbctrl demo`` (RR full and quick, UR5 and Panda quick), ``rbctrl design xarm7``
    and the UR5 design over the 0–3 kg payload. ``quick`` runs the RR quick demo only."""
    rb = rbctrl_command()
    jobs = [("e2e_demo_rr_quick", [*rb, "demo", "--quick", "--out", "out"])]
    if not quick:
        from rbctrl.uncertainty.payload import payload_spec_path

        payload = str(payload_spec_path("ur5"))
        jobs = [
            ("e2e_demo_rr", [*rb, "demo", "--out", "out"]),
            *jobs,
            ("e2e_demo_ur5_quick", [*rb, "demo", "--robot", "ur5", "--quick", "--out", "out"]),
            ("e2e_demo_panda_quick", [*rb, "demo", "--robot", "panda", "--quick", "--out", "o"]),
            ("e2e_design_xarm7", [*rb, "design", "xarm7", "--out", "design.json"]),
            (
                "e2e_design_ur5_payload",
                [*rb, "design", "ur5", "--uncertainty", payload, "--out", "design.json"],
            ),
        ]
    rows = [_row(name, cmd) for name, cmd in jobs]
    if not quick:  # issue 19: a borderline-infeasible request ends in <= 10 s, saying so
        for arm in ("ur5", "xarm7"):
            cmd = [*rb, "design", arm, "--alpha", "50", "--radius", "51", "--out", "d.json"]
            rows.append(_row(f"e2e_design_{arm}_infeasible_region", cmd, expect=2))
    return rows


def _pair(name: str, cmd: list[str], base: list[str], repeats: int, what: str) -> dict:
    """Two commands interleaved ``repeats`` times; best wall of each and their ratio."""
    load0 = _load()
    a = b = None
    for _ in range(repeats):
        ra, rb = run_child(cmd), run_child(base)
        a = ra if a is None or ra["wall_s"] < a["wall_s"] else a
        b = rb if b is None or rb["wall_s"] < b["wall_s"] else b
    assert a is not None and b is not None
    return {
        "name": name,
        "value": a["wall_s"],
        "unit": f"s wall, fresh process (baseline: {what})",
        "baseline": b["wall_s"],
        "ratio": a["wall_s"] / b["wall_s"],
        "cpu_s": a["cpu_s"],
        "baseline_cpu_s": b["cpu_s"],
        "max_rss_mb": a["max_rss_mb"],
        "command": show_command(cmd),
        "baseline_command": show_command(base),
        "load_before_after": [load0, _load()],
    }


def import_rows(quick: bool) -> list[dict]:
    """``rbctrl --help`` against ``python -c "import pinocchio"``, and ``import rbctrl`` against
    ``import pinocchio, numpy, scipy.linalg`` (what rbctrl cannot do without)."""
    py, n = sys.executable, 2 if quick else 5
    return [
        _pair(
            "cli_help_vs_import_pinocchio",
            [*rbctrl_command(), "--help"],
            [py, "-c", "import pinocchio"],
            n,
            'python -c "import pinocchio"',
        ),
        _pair(
            "import_rbctrl_vs_pinocchio_numpy_scipy",
            [py, "-c", "import rbctrl"],
            [py, "-c", "import pinocchio, numpy, scipy.linalg"],
            n,
            "import pinocchio, numpy, scipy.linalg",
        ),
    ]


def pytest_row(root: Path) -> list[dict]:
    """The README's test command, ``pytest`` in the repository root, in a fresh process, and
    its slowest test (setup + call + teardown, from a JUnit XML report the same run writes;
    issue 24 asks for no test outside the ``slow`` marker over 5 s)."""
    with tempfile.TemporaryDirectory() as tmp:
        xml = Path(tmp) / "junit.xml"
        row = _row("readme_pytest", [sys.executable, "-m", "pytest", "-q", f"--junit-xml={xml}"],
                   cwd=root)  # fmt: skip
        row["command"] = "pytest -q (with a JUnit XML report)"
        times = slowest_tests(xml)
    name, slowest = times[0]
    slow_row = {
        "name": "readme_pytest_slowest_test",
        "value": slowest,
        "unit": f"s, {name} (baseline: the mean test of {len(times)})",
        "baseline": sum(t for _, t in times) / len(times),
        "ratio": slowest / (sum(t for _, t in times) / len(times)),
        "over_5_s": [n for n, t in times if t > 5.0],
    }
    return [row, slow_row]


def slowest_tests(xml: Path) -> list[tuple[str, float]]:
    """(test id, seconds) of every test case of a JUnit XML report, slowest first."""
    import xml.etree.ElementTree as ET

    cases = [
        (f"{c.get('classname', '')}::{c.get('name', '')}", float(c.get("time", 0.0)))
        for c in ET.parse(xml).getroot().iter("testcase")
    ]
    return sorted(cases, key=lambda c: -c[1])
