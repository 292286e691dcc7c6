"""Tests of benchmarks/bench_end_to_end.py: fresh processes and their resources."""

import sys

import pytest
from bench_end_to_end import compile_bytecode, rbctrl_command, run_child, show_command


def test_child_resources_are_its_own():
    """A child that holds 200 MB and spins 0.3 s of CPU reports a peak RSS of at least 200 MB
    and at least 0.3 s of CPU, within a wall time no shorter than that."""
    code = (
        "import time; b = bytearray(200 * 2**20); b[::4096] = b'x' * len(b[::4096]);"
        "t = time.process_time()\nwhile time.process_time() - t < 0.3: pass"
    )
    res = run_child([sys.executable, "-c", code])
    assert res["max_rss_mb"] >= 200 and res["cpu_s"] >= 0.3 and res["wall_s"] >= 0.3


def test_failing_child_raises_with_its_status():
    """A command that exits with status 3 raises, naming the status and its stderr."""
    with pytest.raises(RuntimeError, match="exited with 3: boom"):
        run_child([sys.executable, "-c", "import sys; sys.stderr.write('boom'); sys.exit(3)"])


def test_commands_are_shown_without_machine_paths():
    """The rbctrl script and absolute arguments appear by file name only."""
    shown = show_command([*rbctrl_command()[:1], "demo", "--uncertainty", sys.executable])
    assert "/" not in shown and shown.endswith(
        f"demo --uncertainty {sys.executable.split('/')[-1]}"
    )


def test_slowest_tests_reads_every_case_slowest_first(tmp_path):
    """Every test case of a JUnit report is read with its time, slowest first."""
    from bench_end_to_end import slowest_tests

    xml = tmp_path / "j.xml"
    xml.write_text(
        '<testsuites><testsuite><testcase classname="a" name="x" time="0.5"/>'
        '<testcase classname="b" name="y" time="6.25"/></testsuite></testsuites>'
    )
    assert slowest_tests(xml) == [("b::y", 6.25), ("a::x", 0.5)]


def test_a_demo_row_carries_the_stages_its_demo_json_holds(tmp_path):
    """The stage times are read from the demo.json of the command's output folder, and a
    folder without one gives none."""
    import json

    from bench_end_to_end import demo_stages

    assert demo_stages(tmp_path) is None
    stages = {"design": {"wall_s": 1.5, "cpu_s": 1.25}, "report": {"wall_s": 0.5, "cpu_s": 0.25}}
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "demo.json").write_text(json.dumps({"summary": {}, "stages": stages}))
    assert demo_stages(tmp_path) == stages


def test_bytecode_is_written_once():
    """After compile_bytecode every rbctrl module has a bytecode file of this interpreter,
    and a second call compiles none."""
    import importlib.util
    from pathlib import Path

    import rbctrl

    compile_bytecode()
    root = Path(rbctrl.__file__).resolve().parent
    missing = [
        p for p in root.rglob("*.py") if not Path(importlib.util.cache_from_source(str(p))).exists()
    ]
    assert missing == [] and compile_bytecode() == 0
