"""Tests of rbctrl.report.plots: every figure is written as a PNG file."""

from rbctrl.control.baselines import PAPER_K
from rbctrl.control.baselines import pd_gain as pd_gains
from rbctrl.experiments.scenarios import run_circle, run_disturbance, run_monte_carlo, run_step
from rbctrl.report import plots

PNG = b"\x89PNG\r\n\x1a\n"


def test_all_figures_are_png(rr, tmp_path):
    """Step, circle, disturbance and Monte Carlo figures are written as PNG files."""
    from concurrent.futures import ThreadPoolExecutor

    g = {"hinf": PAPER_K, "pd": pd_gains(2)}
    dist = run_disturbance(rr, g, duration=0.2)
    with ThreadPoolExecutor(1) as ex:
        mc = run_monte_carlo(rr, g, n_plants=2, duration=0.1, executor=ex)
    paths = [
        plots.plot_step(run_step(rr, g, duration=0.2), tmp_path / "step.png"),
        plots.plot_circle(run_circle(rr, g, turns=0.1), rr, tmp_path / "circle.png"),
        plots.plot_disturbance_error(dist, tmp_path / "fig5.png"),
        plots.plot_disturbance_torque(dist, tmp_path / "fig6.png"),
        plots.plot_monte_carlo(mc, tmp_path / "sub" / "mc.png"),
    ]
    for p in paths:
        assert p.read_bytes()[:8] == PNG
    assert sorted(x.name for x in tmp_path.iterdir()) == sorted(
        ["step.png", "circle.png", "fig5.png", "fig6.png", "sub"]
    )


def test_figures_are_drawn_once_at_their_full_size(rr, tmp_path):
    """Every figure has fixed margins (no layout engine) and its PNG is figsize × DPI
    pixels: saved in one pass, not re-cropped by a second tight-bounding-box draw."""
    import struct

    from rbctrl.control.baselines import PAPER_K
    from rbctrl.control.baselines import pd_gain as pd_gains

    g = {"hinf": PAPER_K, "pd": pd_gains(2)}
    dist = run_disturbance(rr, g, duration=0.1)
    for fig in (
        plots.circle_figure(run_circle(rr, g, turns=0.05), rr),
        plots.disturbance_torque_figure(dist),
        plots.step_figure(run_step(rr, g, duration=0.1)),
    ):
        assert fig.get_layout_engine() is None
        path = plots._save(fig, tmp_path / "f.png")
        w, h = struct.unpack(">II", path.read_bytes()[16:24])
        fw, fh = fig.get_size_inches() * plots.DPI
        assert (w, h) == (round(fw), round(fh))


def test_fixed_margins_keep_every_label_inside_the_figure(rr):
    """With margins fixed in inches, every title, axis label and tick label of every figure
    lies inside the figure, and no two axes overlap."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    g = {"hinf": PAPER_K, "pd": pd_gains(2)}
    dist = run_disturbance(rr, g, duration=0.1)
    for fig in (
        plots.circle_figure(run_circle(rr, g, turns=0.05), rr),
        plots.disturbance_torque_figure(dist),
        plots.disturbance_error_figure(dist),
        plots.step_figure(run_step(rr, g, duration=0.1)),
    ):
        renderer = FigureCanvasAgg(fig).get_renderer()
        fig.draw(renderer)
        page = fig.bbox
        for ax in fig.axes:  # the drawn ticks, labels, title and legend of the axes
            bb = ax.get_tightbbox(renderer)
            assert page.x0 - 0.5 <= bb.x0 and bb.x1 <= page.x1 + 0.5, ax.get_ylabel()
            assert page.y0 - 0.5 <= bb.y0 and bb.y1 <= page.y1 + 0.5, ax.get_ylabel()
        boxes = [ax.get_position() for ax in fig.axes]
        for i, a in enumerate(boxes):
            for b in boxes[i + 1 :]:
                assert not a.overlaps(b)
