"""Tests of benchmarks/stages.py: exclusive stage clocks, live hooks, the page's table."""

import importlib
import time

import pytest
import run
import stages


def test_a_nested_stage_leaves_its_parent():
    """A stage called inside another counts once: the parent's time excludes the child's."""
    clock = stages._Clock()
    child = clock.wrap(lambda: time.sleep(0.12), "child")
    parent = clock.wrap(lambda: (time.sleep(0.05), child()), "parent")
    parent()
    wall_child, wall_parent = clock.totals["child"][0], clock.totals["parent"][0]
    assert wall_child >= 0.12 and 0.05 <= wall_parent < 0.1
    assert clock.totals["child"][2] == clock.totals["parent"][2] == 1


def test_every_hook_names_a_function_of_the_pipeline():
    """Each hook's target exists where the pipeline looks it up, so no stage is lost."""
    for module, attr, _ in stages.HOOKS:
        owner = importlib.import_module(module)
        for part in attr.split("."):
            owner = getattr(owner, part)
        assert callable(owner), (module, attr)


def test_stage_table_has_a_column_per_job_and_a_dash_for_a_missing_stage():
    """The page's stage table lists every stage of any job, with a dash where a job has
    none, and the jobs' total wall times."""
    jobs = [
        {"command": "rbctrl a", "wall_s": 3.0, "load": 0.5,
         "stages": {"LMI": {"wall_s": 2.0}, "other": {"wall_s": 1.0}}},
        {"command": "rbctrl b", "wall_s": 1.5, "load": 0.7,
         "stages": {"plots": {"wall_s": 1.5}}},
    ]  # fmt: skip
    text = "\n".join(run.stage_table(jobs))
    assert "| LMI | 2.00 | — |" in text and "| plots | — | 1.50 |" in text
    assert "| total | **3.00** | **1.50** |" in text


@pytest.mark.slow
def test_a_quick_design_is_split_into_its_stages():
    """A quick RR design in a fresh process reports its sampling, LMI, fresh-plant and
    forked-checks stages, and no stage takes more wall time than the whole command."""
    data = stages.run_job("design_rr", ["design", "rr_planar", "--quick", "--out", "OUT/d.json"])
    names = set(data["stages"])
    assert {"sampling", "LMI", "fresh plants", "forked checks (wait)", "other"} <= names
    assert all(
        0 <= v["wall_s"] <= data["wall_s"] for k, v in data["stages"].items() if k != "other"
    )
    assert data["status"] == 0
