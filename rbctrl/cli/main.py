"""The ``rbctrl`` command: a thin layer over the same functions the notebooks call.

Every error prints one line on stderr and exits with status 2 (no traceback; set
``RBCTRL_DEBUG=1`` to see one). ``simulate`` exits with 3 when it ran and wrote its
results but rbctrl's K diverged or failed a claim. Output files are written atomically.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from rbctrl._version import __version__
from rbctrl.errors import DesignFileError, RbctrlError
from rbctrl.synthesis.regions import PoleRegion
from rbctrl.synthesis.weights import DEFAULT_WEIGHTS

if TYPE_CHECKING:
    from rbctrl.model.robot import Robot
    from rbctrl.synthesis.options import SynthesisOptions
    from rbctrl.uncertainty.options import SamplingOptions

# Light modules only at the top (numpy at most; no scipy.stats, matplotlib, cvxpy): --help
# must stay fast. The heavy steps are imported by the commands that run them.
EXPERIMENTS = ("step", "circle", "disturbance", "montecarlo")
POLYTOPE_METHODS = ("auto", "box", "pca", "paper", "ellipsoid", "hybrid")
DEFAULT_REGION = PoleRegion()

__all__ = ["main"]

EXAMPLES = {
    "info": "rbctrl info rr_planar\n  rbctrl info ur5 --json\n  rbctrl info ./my_arm.urdf",
    "uncertainty": "rbctrl uncertainty rr_planar --samples 1000 --states 100 --json unc.json\n"
    "  rbctrl uncertainty panda --uncertainty panda.toml --seed 3",
    "design": "rbctrl design rr_planar --out design.json\n"
    "  rbctrl design ur5 --alpha 2 --radius 200 --damping 0.5 --out ur5.json\n"
    "  rbctrl design rr_planar --paper --out paper.json",
    "simulate": "rbctrl simulate design.json --experiment all --out results/\n"
    "  rbctrl simulate design.json --experiment montecarlo --plants 200 --out mc/\n"
    "  rbctrl simulate design.json --experiment montecarlo --plants 2000 \\\n"
    "      --scheduler tcp://scheduler:8786 --out mc/",
    "plants": "rbctrl plants design.json --n 20 --out plants/\n"
    "  rbctrl plants design.json --n 5 --seed 3 --out plants/",
    "animate": "rbctrl animate results/ --out motion.html\n"
    "  rbctrl animate results/ --experiment montecarlo --out ghosts.html",
    "demo": "rbctrl demo\n  rbctrl demo --robot ur5 --quick --out ur5-out\n"
    "  rbctrl demo --robot ur5 --uncertainty urdf/ur5.payload.toml --out ur5-payload",
}


class _Parser(argparse.ArgumentParser):
    """argparse with one-line usage errors: ``rbctrl: error: ...`` on stderr, exit 2."""

    def error(self, message: str) -> NoReturn:
        hint = f" (see '{self.prog} --help')"
        self.exit(2, f"rbctrl: error: {message}{hint}\n".replace("\n\n", "\n"))


class _Formatter(argparse.RawDescriptionHelpFormatter):
    """Every default shown in --help (unless the help states it, or there is none: None,
    False), and the examples kept as written."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if (
            "default" in text
            or default is None
            or default is False
            or default == argparse.SUPPRESS
            or not action.option_strings
        ):
            return text
        return f"{text} (default: %(default)s)"


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="rbctrl",
        description="Certified robust H-infinity computed-torque control from a URDF.",
        epilog="Sign convention: e = q_ref - q, x = [e; de], u = -K x.",
    )
    parser.add_argument("--version", action="version", version=f"rbctrl {__version__}")
    sub = parser.add_subparsers(
        dest="command", metavar="COMMAND", required=True, parser_class=_Parser
    )

    def add(name: str, help_: str) -> argparse.ArgumentParser:
        return sub.add_parser(
            name,
            help=help_,
            description=help_,
            epilog="examples:\n  " + EXAMPLES[name],
            formatter_class=_Formatter,
        )

    p = add("info", "Degrees of freedom, joints, masses, friction and limits of an arm.")
    p.add_argument("robot", help="URDF path or robot name (rr_planar, ur5, panda, ...)")
    _robot_options(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")

    p = add("uncertainty", "Monte Carlo bounds of eta, lambda, phi (Tables 2-4) and coverage.")
    _robot_args(p)
    p.add_argument("--json", type=Path, metavar="FILE", help="write the bounds as JSON")

    p = add("design", "Robust H-infinity state-feedback design over the polytope (Eq. 35).")
    _robot_args(p)
    p.add_argument(
        "--polytope",
        default="auto",
        choices=POLYTOPE_METHODS,
        help="set of error models (auto: the box for 2 joints, else hybrid; hybrid: a box on"
        " the leading principal directions plus a full-block norm-bounded residual, calibrated"
        " on independent draws; pca: a 2^k-vertex PCA box; ellipsoid: norm-bounded)",
    )
    p.add_argument(
        "--alpha", type=float, default=DEFAULT_REGION.alpha, help="pole region: Re s < -alpha [1/s]"
    )
    p.add_argument(
        "--radius",
        type=float,
        default=DEFAULT_REGION.radius,
        help="pole region: |s| < radius [rad/s]",
    )
    p.add_argument(
        "--damping",
        type=float,
        default=DEFAULT_REGION.damping,
        help="pole region: damping ratio >= zeta (default: no sector)",
    )
    p.add_argument(
        "--rho",
        type=float,
        default=DEFAULT_WEIGHTS.rho,
        help="control penalty rho in z = [x; rho u] [rad/(rad/s^2)]",
    )
    p.add_argument("--k-bound", type=float, help="bound on the spectral norm of K (default: none)")
    p.add_argument(
        "--paper", action="store_true", help="solve Eq. (35) literally (C = I, D = 0, no region)"
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="200 x 50 samples (unless given), fewer cuts, shorter worst-case search",
    )
    p.add_argument("--out", type=Path, required=True, metavar="design.json",
                   help="the design file to write")  # fmt: skip

    p = add("simulate", "Simulate H-infinity vs PD: the paper's experiments (Figs. 3-7).")
    p.add_argument("design", type=Path, help="design.json written by 'rbctrl design'")
    p.add_argument(
        "--experiment",
        default="all",
        choices=[*EXPERIMENTS, "all"],
        help="which experiment of Section 6.2 to run",
    )
    p.add_argument("--plants", type=int, default=20, help="Monte Carlo plants (>= 2)")
    p.add_argument(
        "--noise", type=float, help="sensor noise std on q [rad] for the circle (default: 5e-4)"
    )
    p.add_argument(
        "--seed",
        type=int,
        default=0,
        help="seed of the sensor noise, the Monte Carlo plants and the start pose",
    )
    p.add_argument("--quick", action="store_true", help="short horizons (tests)")
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the Monte Carlo campaign on the Dask scheduler at ADDRESS (tcp://host:8786)",
    )
    _out_folder(p, "folder for results.json, figures/ and trajectories.npz")
    _design_package_dirs(p)

    p = add("plants", "Write Monte Carlo plants of a design as URDF files, with a manifest.")
    p.add_argument("design", type=Path, help="design.json written by 'rbctrl design'")
    p.add_argument(
        "--n",
        type=int,
        default=20,
        help="number of plants (worst.urdf, the worst case found, is written too)",
    )
    p.add_argument("--seed", type=int, help="seed of the draws (default: the design's)")
    _out_folder(p, "folder for the URDFs and manifest.json")
    _design_package_dirs(p)

    p = add("animate", "Replay simulation results as one offline HTML animation.")
    p.add_argument("results", type=Path, help="folder written by 'rbctrl simulate'")
    p.add_argument(
        "--experiment",
        choices=["circle", "step", "disturbance", "montecarlo"],
        help="what to replay (default: the circle; montecarlo: every plant as a ghost)",
    )
    p.add_argument(
        "--out", type=Path, required=True, metavar="FILE.html", help="the HTML file to write"
    )
    _design_package_dirs(p)

    p = add("demo", "The paper's whole case study: tables, design, experiments, report.")
    p.add_argument("--robot", default="rr_planar", help="URDF path or robot name")
    _robot_options(p)
    p.add_argument(
        "--uncertainty",
        type=Path,
        metavar="FILE",
        help="uncertainty TOML (e.g. urdf/ur5.payload.toml: a 0-3 kg payload; "
        "default: the file beside the URDF, else 1 %% on every mass)",
    )
    p.add_argument("--quick", action="store_true", help="fewer samples, shorter runs")
    p.add_argument(
        "--out",
        type=Path,
        default=Path("rbctrl-out"),
        metavar="DIR",
        help="folder for the report, the design and the results",
    )
    p.add_argument("--force", action="store_true", help="replace a non-empty --out folder")
    p.add_argument("--seed", type=int, default=0, help="seed of every random draw")
    return parser  # fmt: skip


def _out_folder(p: argparse.ArgumentParser, what: str) -> None:
    """--out DIR (required) and --force: a non-empty folder is replaced only with --force."""
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help=what)
    p.add_argument("--force", action="store_true", help="replace a non-empty --out folder")


def _design_package_dirs(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--package-dir",
        action="append",
        type=Path,
        metavar="DIR",
        help="package folder the design was made with (repeatable; a design.json may not "
        "widen what its URDF reaches, so folders given by hand must be given again)",
    )


def _robot_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("robot", help="URDF path or robot name (rr_planar, ur5, panda, ...)")
    _robot_options(p)
    p.add_argument("--uncertainty", type=Path, metavar="FILE",
                   help="uncertainty TOML (default: <urdf stem>.uncertainty.toml beside the "
                   "URDF, else 1 %% on every mass)")  # fmt: skip
    p.add_argument("--samples", type=int, help="parameter samples N (default: 1000, quick 200)")
    p.add_argument(
        "--states", type=int, help="state samples S per parameter sample (default: 100, quick 50)"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of every random draw")  # fmt: skip


def _robot_options(p: argparse.ArgumentParser) -> None:
    """How to load a URDF (also read from ``<stem>.robot.toml`` beside it, see README)."""
    p.add_argument("--package-dir", action="append", type=Path, metavar="DIR",
                   help="folder holding the packages of package:// URIs (repeatable; "
                   "default: inferred from the URDF's location)")  # fmt: skip
    p.add_argument("--tip", metavar="FRAME",
                   help="end-effector frame (branching trees; default: the only leaf)")  # fmt: skip
    p.add_argument("--lock", action="append", metavar="JOINT",
                   help="joint to lock at its neutral value (repeatable)")  # fmt: skip
    p.add_argument("--xacro-arg", action="append", metavar="NAME:=VALUE",
                   help="argument of a .xacro robot description (repeatable)")  # fmt: skip


def _robot(args: argparse.Namespace, name: str | None = None) -> Robot | str:
    """The robot of ``args`` (a Robot when a robot option is given, else the name)."""
    name = args.robot if name is None else name
    opts = {"package_dirs": args.package_dir, "tip": args.tip, "locked_joints": args.lock,
            "xacro_args": getattr(args, "xacro_arg", None)}  # fmt: skip
    opts = {k: v for k, v in opts.items() if v is not None}
    if not opts:
        return name
    from rbctrl.model.robot import Robot

    return Robot.from_name(name, **opts)


def _info(args: argparse.Namespace) -> int:
    from rbctrl.model.info import robot_info, robot_info_text
    from rbctrl.model.robot import Robot

    robot = _robot(args)
    robot = robot if isinstance(robot, Robot) else Robot.from_name(robot)
    if args.json:
        print(json.dumps(robot_info(robot), indent=2))
    else:
        print(robot_info_text(robot))
    return 0


def _sampling(args: argparse.Namespace, *, quick: bool = False) -> SamplingOptions:
    """The :class:`~rbctrl.uncertainty.options.SamplingOptions` of the command line."""
    from rbctrl.uncertainty.options import QUICK_SAMPLING, SamplingOptions

    base = QUICK_SAMPLING if quick else SamplingOptions()
    return SamplingOptions(
        n_parameters=base.n_parameters if args.samples is None else args.samples,
        n_states=base.n_states if args.states is None else args.states,
        seed=args.seed,
    )


def _synthesis(args: argparse.Namespace) -> SynthesisOptions:
    """The :class:`~rbctrl.synthesis.options.SynthesisOptions` of the command line."""
    from rbctrl.synthesis.options import SynthesisOptions
    from rbctrl.synthesis.weights import Weights

    return SynthesisOptions(
        polytope=args.polytope,
        region=PoleRegion(alpha=args.alpha, radius=args.radius, damping=args.damping),
        weights=Weights(rho=args.rho),
        k_bound=args.k_bound,
        paper=args.paper,
        quick=args.quick,
    )


def _uncertainty(args: argparse.Namespace) -> int:
    from rbctrl.core.io import check_output_path, write_json
    from rbctrl.pipeline.uncertainty import run_uncertainty

    if args.json:
        check_output_path(args.json, folder=False)
    result = run_uncertainty(
        _robot(args), uncertainty=args.uncertainty, sampling=_sampling(args), verbose=True
    )
    print(result.text())
    if args.json:
        write_json(args.json, result.to_dict())
        print(f"wrote {args.json}")
    return 0


def _design(args: argparse.Namespace) -> int:
    from rbctrl.core.io import check_output_path
    from rbctrl.pipeline.design import run_design

    check_output_path(args.out, folder=False)  # before any work
    design = run_design(
        _robot(args),
        uncertainty=args.uncertainty,
        sampling=_sampling(args, quick=args.quick),
        synthesis=_synthesis(args),
        out=args.out,
        verbose=True,
    )
    print(design.summary())
    print(f"wrote {args.out}")
    return 0


def _check_design_file(path: Path) -> None:
    """Refuse a JSON file that is not a design, naming what it is (before any work)."""
    from rbctrl.cli.kinds import json_kind

    kind = json_kind(path)
    if kind not in ("design", "unknown"):
        raise DesignFileError(
            f"{path} is {kind}, not a design file; give the design.json written by "
            "'rbctrl design' (or 'rbctrl demo')",
            value=str(path),
        )


def _simulate(args: argparse.Namespace) -> int:
    import contextlib

    from rbctrl.core.io import output_folder
    from rbctrl.experiments.options import ExperimentOptions
    from rbctrl.experiments.summary import summary_table
    from rbctrl.pipeline.simulate import EXIT_CLAIM_FAILED, run_simulate

    _check_design_file(args.design)
    options = ExperimentOptions(
        plants=args.plants, noise=args.noise, seed=args.seed, quick=args.quick
    )
    with contextlib.ExitStack() as stack:
        executor = None
        if args.scheduler:
            from rbctrl.experiments.dask_cluster import dask_executor

            executor = stack.enter_context(dask_executor(args.scheduler))
        inputs = [args.design, *(args.package_dir or [])]
        with output_folder(args.out, force=args.force, inputs=inputs) as work:
            from rbctrl.files.design_file import load_design

            sim = run_simulate(
                load_design(args.design, package_dirs=args.package_dir),
                experiment=args.experiment,
                options=options,
                out=work,
                verbose=True,
                executor=executor,
            )
    print(summary_table(sim.results))
    print(f"wrote {args.out / 'results.json'} and {args.out / 'figures'}")
    return 0 if sim.results["outcome"]["ok"] else EXIT_CLAIM_FAILED


def _plants(args: argparse.Namespace) -> int:
    from rbctrl.core.io import check_output_path
    from rbctrl.files.plants import export_design_plants

    _check_design_file(args.design)
    check_output_path(args.out, folder=True, force=args.force)  # before any work
    written = export_design_plants(
        args.design,
        args.n,
        args.out,
        seed=args.seed,
        progress=None,
        force=args.force,
        package_dirs=args.package_dir,
    )
    drawn = [u for u in written.urdfs if u.name != "worst.urdf"]
    worst = (
        " and worst.urdf (the worst case the design found)"
        if len(drawn) < len(written.urdfs)
        else ""
    )
    print(f"wrote {len(drawn)} plant URDFs{worst} to {args.out}, and {written.manifest.name}")
    return 0


def _animate(args: argparse.Namespace) -> int:
    from rbctrl.core.io import check_output_path
    from rbctrl.pipeline.animate import run_animate

    check_output_path(args.out, folder=False)  # before any work
    info = run_animate(
        args.results, args.out, experiment=args.experiment, package_dirs=args.package_dir
    )
    print(f"wrote {args.out} ({info.size_bytes / 1e6:.2f} MB, {info.n_frames} frames)")
    return 0


def _demo(args: argparse.Namespace) -> int:
    from rbctrl.cli.demo import run_demo
    from rbctrl.core.io import output_folder, read_json
    from rbctrl.experiments.summary import summary_table

    inputs = [args.uncertainty, *(args.package_dir or [])]
    if os.path.exists(args.robot):  # a URDF path: it and its folder (meshes, robot file)
        inputs += [args.robot, os.path.dirname(os.path.abspath(args.robot))]
    with output_folder(args.out, force=args.force, inputs=inputs) as work:  # renamed at the end
        run_demo(
            robot=_robot(args),
            quick=args.quick,
            out=work,
            seed=args.seed,
            uncertainty=args.uncertainty,
        )
    print(summary_table(read_json(args.out / "results.json", what="results file")))
    print(f"report: {args.out / 'report.html'}")
    return 0


COMMANDS = {
    "info": _info,
    "uncertainty": _uncertainty,
    "design": _design,
    "simulate": _simulate,
    "plants": _plants,
    "animate": _animate,
    "demo": _demo,
}


def _one_line_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    line: str | None = None,
) -> str:
    return f"rbctrl: warning: {message}\n"


#: (category, text) of the warnings shown in this run (each is shown once, issue 20).
_SHOWN: set = set()


#: The ``warnings.showwarning`` that :func:`_show_once` wraps (set by :func:`main`).
_INNER: list[Callable[..., None]] = []


def _show_once(message: Warning | str, category: type[Warning], *args: Any, **kwargs: Any) -> None:
    """The first occurrence of each warning text in this run only (the robot is loaded by
    several stages; each would repeat its loading warnings)."""
    key = (category, str(message))
    if key not in _SHOWN and _INNER:
        _SHOWN.add(key)
        _INNER[0](message, category, *args, **kwargs)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``rbctrl`` command; returns the exit status."""
    try:
        args = _parser().parse_args(argv)
    except SystemExit as exc:  # --help, --version (0) or a one-line usage error (2)
        return exc.code if isinstance(exc.code, int) else 2
    warnings.formatwarning = _one_line_warning
    _SHOWN.clear()
    if warnings.showwarning is not _show_once:
        _INNER[:] = [warnings.showwarning]
        warnings.showwarning = _show_once
    try:
        return COMMANDS[args.command](args)
    except KeyboardInterrupt:
        print("rbctrl: interrupted", file=sys.stderr)
        return 130
    except RbctrlError as exc:
        print(f"rbctrl: error: {exc}".splitlines()[0], file=sys.stderr)
        return 2
    except Exception as exc:  # noqa: BLE001 - one line, never a traceback
        if os.environ.get("RBCTRL_DEBUG"):
            raise
        msg = f"rbctrl: internal error: {type(exc).__name__}: {exc}".splitlines()[0]
        print(msg, file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
