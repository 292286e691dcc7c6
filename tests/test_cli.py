"""Tests of rbctrl.cli.main: commands, JSON outputs and one-line errors with exit status 2."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from rbctrl.cli.main import main


def test_info_text_and_json(capsys):
    """`rbctrl info` prints the joints; with --json the masses and friction as JSON."""
    assert main(["info", "rr_planar"]) == 0
    out = capsys.readouterr().out
    assert "joint1" in out and "2 DoF" in out
    assert main(["info", "ur5", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["nv"] == 6 and len(info["joints"]) == 6
    assert info["joints"][0]["name"] == "shoulder_pan_joint"


def test_uncertainty_json(tmp_path, capsys):
    """`rbctrl uncertainty --json` writes the bounds and the coverage of each method."""
    out = tmp_path / "u.json"
    code = main(
        ["uncertainty", "rr_planar", "--samples", "50", "--states", "20", "--json", str(out)]
    )
    assert code == 0
    data = json.loads(out.read_text())
    for key in ("eta", "lambda", "phi"):
        assert set(data[key]) == {"min", "max"}
    assert len(data["phi"]["min"]) == 2 and len(data["phi"]["min"][0]) == 2
    assert set(data["coverage"]) == {"paper", "box"}
    assert data["coverage"]["box"] > data["coverage"]["paper"]
    assert "Table 4" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["info", "no_such_robot"], "unknown robot"),
        (["info", "/nonexistent/arm.urdf"], "arm.urdf"),
        (["uncertainty", "rr_planar", "--samples", "1"], "≥ 2"),
    ],
)
def test_errors_are_one_line_exit_2(argv, needle, capsys):
    """Bad input prints one line on stderr and returns exit status 2."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err and err.startswith("rbctrl: error:")


def test_hostile_urdf_from_the_shell(tmp_path):
    """The installed command refuses a hostile URDF with one line, exit 2, no traceback."""
    bad = tmp_path / "bad.urdf"
    inertia = '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>'
    bad.write_text(
        f'<robot name="x"><link name="a"><inertial><mass value="-1"/>{inertia}'
        "</inertial></link></robot>"
    )
    proc = subprocess.run(
        [sys.executable, "-m", "rbctrl.cli.main", "info", str(bad)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and proc.stderr.count("\n") == 1
    assert "mass" in proc.stderr


@pytest.mark.slow
def test_simulate_on_a_dask_scheduler_equals_serial(quick_demo, tmp_path):
    """`simulate --scheduler ADDRESS` runs the campaign on Dask with the serial results."""
    distributed = pytest.importorskip("distributed")
    out, status = quick_demo
    assert status == 0
    argv = ["simulate", str(out / "design.json"), "--experiment", "montecarlo"]
    argv += ["--plants", "3", "--quick", "--seed", "4"]
    assert main(argv + ["--out", str(tmp_path / "serial")]) == 0
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as cluster:
        addr = cluster.scheduler_address
        assert main(argv + ["--scheduler", addr, "--out", str(tmp_path / "dask")]) == 0
    serial = json.loads((tmp_path / "serial" / "results.json").read_text())
    dask = json.loads((tmp_path / "dask" / "results.json").read_text())
    assert serial["experiments"] == dask["experiments"]


@pytest.mark.slow
def test_simulate_refuses_an_unreachable_scheduler(quick_demo, tmp_path, capsys):
    """An address where no scheduler answers is one line on stderr and exit 2."""
    pytest.importorskip("distributed")
    out, _ = quick_demo
    argv = ["simulate", str(out / "design.json"), "--experiment", "montecarlo", "--quick"]
    argv += ["--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "r")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "127.0.0.1:9" in err[0]


def test_plants_command_writes_urdfs_and_a_manifest(quick_demo, tmp_path, capsys):
    """`rbctrl plants` writes N plant URDFs that load again, and a manifest naming the seed."""
    from rbctrl.model.robot import Robot

    out, _ = quick_demo
    assert main(["plants", str(out / "design.json"), "--n", "3", "--seed", "7"]
                + ["--out", str(tmp_path / "p")]) == 0  # fmt: skip
    assert "worst.urdf" in capsys.readouterr().out
    manifest = json.loads((tmp_path / "p" / "manifest.json").read_text())
    assert manifest["seed"] == 7
    urdfs = sorted((tmp_path / "p").glob("*.urdf"))
    assert len(urdfs) >= 3
    masses = {tuple(Robot.from_urdf(u).link_masses.values()) for u in urdfs[:3]}
    assert len(masses) == 3  # three different draws


@pytest.mark.parametrize("case", ["nonempty_out", "fifo_out", "symlink_out", "fifo_toml",
                                  "dev_zero_toml", "string_parameters", "bool_sigma"])  # fmt: skip
def test_hostile_paths_and_specs_are_one_line(tmp_path, capsys, case):
    """Unusable --out paths and hostile uncertainty files exit 2 with one line, before work."""
    out, toml = tmp_path / "out", tmp_path / "u.toml"
    argv = ["uncertainty", "rr_planar", "--samples", "20", "--states", "5", "--uncertainty",
            str(toml)]  # fmt: skip
    if case == "nonempty_out":
        out.mkdir()
        (out / "old.json").write_text("{}")
        argv = ["simulate", str(tmp_path / "design.json"), "--out", str(out)]
    elif case == "fifo_out":
        os.mkfifo(out)
        argv = ["animate", str(tmp_path), "--out", str(out)]
    elif case == "symlink_out":
        out.symlink_to(tmp_path)
        argv = ["demo", "--quick", "--out", str(out)]
    elif case == "fifo_toml":
        os.mkfifo(toml)
    elif case == "dev_zero_toml":
        argv[-1] = "/dev/zero"
    else:
        body = 'parameters = "m"' if case == "string_parameters" else (
            '[parameters]\n"link1.mass" = { sigma_percent = true }')  # fmt: skip
        toml.write_text(body + "\n")
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("rbctrl: error:"), err
    assert "internal error" not in err
    words = {"nonempty_out": "--force", "fifo_out": "not a regular file", "symlink_out":
             "symlink", "fifo_toml": "FIFO", "dev_zero_toml": "FIFO", "string_parameters":
             "must be a table", "bool_sigma": "sigma_percent must be a number"}  # fmt: skip
    assert words[case] in err, err


# ------------------------------------------------------------------ the parser itself
def _subparsers():
    from rbctrl.cli.main import _parser  # noqa: PLC2701 - the module's own parser

    parser = _parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices


def test_every_option_has_help_and_its_default():
    """Every option of every command has a help line, and --help shows every default that
    is a value (not None or False)."""
    for name, p in _subparsers().items():
        text = p.format_help()
        for action in p._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            assert action.help, f"{name} {action.option_strings or action.dest}: no help"
            if action.option_strings and action.default not in (None, False):
                assert f"default: {action.default}" in " ".join(text.split()), (
                    f"{name} {action.option_strings[0]}: default {action.default!r} not shown"
                )


@pytest.mark.parametrize(
    "argv",
    [
        ["design", "rr_planar"],
        ["bogus"],
        ["simulate", "d.json", "--experiment", "fig8", "--out", "x"],
        ["design", "rr_planar", "--alpha", "fast", "--out", "d.json"],
        [],
    ],
)
def test_usage_errors_are_one_line_exit_2(argv, capsys):
    """A usage error prints one line on stderr (no usage block) and returns 2."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("rbctrl: error:"), err


def test_help_and_version_exit_0(capsys):
    """--help and --version print to stdout and return 0."""
    assert main(["--help"]) == 0 and "COMMAND" in capsys.readouterr().out
    assert main(["--version"]) == 0 and "rbctrl" in capsys.readouterr().out


def test_simulate_names_the_kind_of_file_it_was_given(tmp_path, capsys):
    """simulate and plants given an uncertainty summary or results.json say what it is."""
    unc = tmp_path / "u.json"
    assert main(["uncertainty", "rr_planar", "--samples", "20", "--states", "5",
                 "--json", str(unc)]) == 0  # fmt: skip
    res = tmp_path / "results.json"
    res.write_text(json.dumps({"experiments": {}, "claims": {}}))
    capsys.readouterr()
    for path, kind in ((unc, "uncertainty file written by rbctrl uncertainty"),
                       (res, "results file written by rbctrl simulate")):  # fmt: skip
        for cmd in (["simulate", str(path)], ["plants", str(path)]):
            assert main([*cmd, "--out", str(tmp_path / "o")]) == 2
            err = capsys.readouterr().err
            assert err.count("\n") == 1 and kind in err and "not a design file" in err, err
            assert not (tmp_path / "o").exists()


# --------------------------------------------------- a corpus arm that needs --package-dir
CORPUS = Path(__file__).resolve().parent / "corpus"


@pytest.fixture(scope="module")
def qarm_design(tmp_path_factory):
    """A quick design of the Quanser QArm loaded with its package folder given by hand,
    which design.json records (so every later command needs it again)."""
    out = tmp_path_factory.mktemp("qarm") / "design.json"
    pkg = CORPUS / "quanser_qarm"
    urdf = next(pkg.rglob("*.urdf"))
    argv = ["design", str(urdf), "--package-dir", str(pkg), "--samples", "30", "--states", "5",
            "--quick", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    return out, pkg


@pytest.mark.slow  # a QArm design (the fixture, ~5 s)
def test_plants_of_an_arm_that_needs_package_dirs(qarm_design, tmp_path, capsys):
    """plants refuses the design without --package-dir in one line saying how to fix it,
    writes N URDFs and worst.urdf with it, names worst.urdf, and refuses a non-empty --out
    without --force."""
    design, pkg = qarm_design
    capsys.readouterr()
    out = tmp_path / "plants"
    assert main(["plants", str(design), "--n", "3", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--package-dir" in err and "package_dirs=" in err
    argv = ["plants", str(design), "--n", "3", "--package-dir", str(pkg), "--out", str(out)]
    assert main(argv) == 0
    said = capsys.readouterr().out
    written = sorted(p.name for p in out.glob("*.urdf"))
    assert written == ["plant_000.urdf", "plant_001.urdf", "plant_002.urdf", "worst.urdf"]
    assert "3 plant URDFs" in said and "worst.urdf" in said
    before = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--force" in err
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir()} == before
    assert main([*argv, "--force"]) == 0


@pytest.mark.slow  # a QArm design (the fixture, ~5 s)
def test_api_loads_and_exports_an_arm_that_needs_package_dirs(qarm_design, tmp_path):
    """Design.load and export_design_plants take package_dirs; without them the error
    names package_dirs= (the API's fix) and --package-dir (the CLI's)."""
    import rbctrl
    from rbctrl.files.plants import export_design_plants

    design, pkg = qarm_design
    with pytest.raises(rbctrl.DesignFileError, match=r"package_dirs=\[\.\.\.\] to Design\.load"):
        rbctrl.Design.load(design)
    back = rbctrl.Design.load(design, package_dirs=[pkg])
    assert back.robot.nv == 4 and back.certified
    again = back.save(tmp_path / "again.json")
    assert rbctrl.Design.load(again, package_dirs=[pkg]).gamma == back.gamma
    written = export_design_plants(again, 2, tmp_path / "p", package_dirs=[pkg])
    assert len(written.urdfs) == 3 and written.manifest.is_file()


def test_command_line_defaults_are_the_apis():
    """`rbctrl design` with no option builds exactly the API's default SamplingOptions and
    SynthesisOptions; --quick the quick sampling; every flag lands in its option."""
    from rbctrl.cli.main import _parser, _sampling, _synthesis  # noqa: PLC2701
    from rbctrl.synthesis.options import DEFAULT_SYNTHESIS, SynthesisOptions
    from rbctrl.synthesis.regions import PoleRegion
    from rbctrl.synthesis.weights import Weights
    from rbctrl.uncertainty.options import DEFAULT_SAMPLING, QUICK_SAMPLING, SamplingOptions

    args = _parser().parse_args(["design", "rr_planar", "--out", "d.json"])
    assert _sampling(args) == DEFAULT_SAMPLING and _synthesis(args) == DEFAULT_SYNTHESIS
    quick = _parser().parse_args(["design", "rr_planar", "--quick", "--out", "d.json"])
    assert _sampling(quick, quick=True) == QUICK_SAMPLING
    argv = ["design", "rr_planar", "--samples", "30", "--states", "4", "--seed", "7",
            "--polytope", "pca", "--alpha", "2", "--radius", "50", "--damping", "0.5",
            "--rho", "0.1", "--k-bound", "300", "--out", "d.json"]  # fmt: skip
    full = _parser().parse_args(argv)
    assert _sampling(full) == SamplingOptions(n_parameters=30, n_states=4, seed=7)
    assert _synthesis(full) == SynthesisOptions(
        polytope="pca",
        region=PoleRegion(alpha=2.0, radius=50.0, damping=0.5),
        weights=Weights(rho=0.1),
        k_bound=300.0,
    )
