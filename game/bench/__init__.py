"""Measurement code, kept out of the product: the benchmarks (`swingball bench SUITE`, and the
`python -m game.bench.NAME` scripts), the original design's renderer they measure against
(baseline/), the fill-rate probe, the ray-cast shadow truth, the ball-on-swing physics
reference and the soaks (soak/).

Nothing in the product imports this package (tests/platform/test_bench_isolation.py checks
it); the CLI loads a suite only when `swingball bench` runs one.
"""
