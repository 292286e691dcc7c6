"""Tests of benchmarks/bench_simulation.py: the RR closed-loop speed benchmark."""

from bench_simulation import benchmark_simulation


def test_benchmark_reports_ratios():
    """benchmark_simulation reports a positive realtime factor and floor ratio ≥ 1."""
    out = benchmark_simulation(duration=0.2, repeats=1)
    assert out["sim_rr_realtime_factor"] > 0 and out["pinocchio_floor_ratio"] >= 1.0
