"""``tetrisdrag bench``: the engines' speed, or a sweep's throughput."""

from __future__ import annotations

from .errors import UserError


def add_parser(subparsers):
    p = subparsers.add_parser("bench", help="measure the engines' speed",
                              description="Median wall times of the benchmark workloads.")
    p.add_argument("--repeats", type=int, default=None,
                   help="repeats per workload, the median reported (default 3; with --sweep, "
                        "rounds of fresh pools, default 5)")
    p.add_argument("--only", metavar="a,b,...", help="run only these workloads")
    p.add_argument("--quick", action="store_true", help="small workloads (a smoke test)")
    p.add_argument("--sweep", action="store_true",
                   help="instead: ensemble throughput of a sweep with 1 and 2 workers")
    p.set_defaults(func=cmd_bench)
    return p


def cmd_bench(args) -> int:
    from ..bench import run_benchmarks
    only = args.only.split(",") if args.only else None
    if args.repeats is not None and args.repeats < 1:
        raise UserError(f"--repeats must be >= 1, got {args.repeats}")
    if args.sweep:
        from ..bench_sweep import run_sweep_benchmark
        run_sweep_benchmark(repeats=args.repeats or 5)
    else:
        run_benchmarks(repeats=args.repeats or 3, only=only, quick=args.quick)
    return 0
