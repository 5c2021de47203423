"""The Python package's costs, printed as a Markdown section of BENCHMARKS.md:

- one `touchdown.run` from Python against the Rust `touchdown::simulate` of the same scenario
  timed in Rust in the same process (`_touchdown.time_rust_run`), alternated call by call, so
  their difference is the binding's overhead;
- what reading a finished run costs (`summary`, `history` as a DataFrame);
- `touchdown.run_many` over 10^5 landings built in Python, against SciPy's time per landing at
  equal accuracy (`benches/scipy/baseline.py`, every metric within 0.1 %).

Usage: python benches/python/binding.py DEFAULT_TOML [--repeats N] [--landings N]
(needs the package installed, numpy and pandas, and scipy for the last figure).
"""

import argparse
import json
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import touchdown
from touchdown import _touchdown

HERE = Path(__file__).resolve().parent
# SciPy's loosest tolerance with every metric within 0.1 % in BENCHMARKS.md's "At equal
# accuracy" table (touchdown's own at rtol 1e-3 is within it too).
SCIPY_ARGS = ["--repeat", "3", "--rtol", "1e-4", "--atol", "1e-9", "--max-step", "5e-2"]


def micro(seconds: float) -> str:
    return f"{seconds * 1e6:.1f} µs"


def per_call(repeats: int, scenario):
    """Median seconds of `touchdown.run` and of the Rust call, alternated call by call."""
    python, rust = [], []
    for _ in range(10):
        touchdown.run(scenario)
    for _ in range(repeats):
        started = time.perf_counter()
        touchdown.run(scenario)
        python.append(time.perf_counter() - started)
        rust.extend(_touchdown.time_rust_run(scenario, 1))
    return statistics.median(python), statistics.median(rust)


def reading(repeats: int, scenario):
    """Median seconds of `summary` and of a first `history` on a finished run."""
    summary, history = [], []
    for _ in range(repeats):
        run = touchdown.run(scenario)
        started = time.perf_counter()
        run.summary
        summary.append(time.perf_counter() - started)
        started = time.perf_counter()
        run.history
        history.append(time.perf_counter() - started)
    return statistics.median(summary), statistics.median(history), len(run.history)


def many(landings: int):
    """Seconds to build `landings` scenarios (sink speed by yield stress) and to run them on 2
    threads and on 1."""
    speeds = 400
    stresses = max(2, landings // speeds)
    base = touchdown.Scenario()
    started = time.perf_counter()
    scenarios = [
        base.set("aircraft.sink_speed", 1.0 + 3.0 * i / (speeds - 1)).set(
            "control.yield_stress", 50e3 * j / (stresses - 1)
        )
        for i in range(speeds)
        for j in range(stresses)
    ]
    build = time.perf_counter() - started
    # Linux reports the peak resident set in KiB.
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    runs = {}
    for threads in (2, 1):
        started = time.perf_counter()
        frame = touchdown.run_many(scenarios, threads=threads)
        runs[threads] = time.perf_counter() - started
        assert (frame["status"] == "ok").all()
    return len(scenarios), build, runs, peak


def scipy_landing(default_toml: str):
    done = subprocess.run(
        [sys.executable, str(HERE.parent / "scipy" / "baseline.py"), default_toml, *SCIPY_ARGS],
        capture_output=True,
        text=True,
        check=True,
    )
    result = json.loads(done.stdout)
    return result["median_seconds"], result["scipy"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("default_toml")
    ap.add_argument("--repeats", type=int, default=400)
    ap.add_argument("--landings", type=int, default=100_000)
    args = ap.parse_args()
    scenario = touchdown.Scenario()
    python, rust = per_call(args.repeats, scenario)
    summary, history, rows = reading(args.repeats // 4, scenario)
    count, build, runs, peak = many(args.landings)
    scipy, scipy_version = scipy_landing(args.default_toml)
    md = []
    md.append("## From Python\n")
    md.append(
        "`python benches/python/binding.py default.toml` (`cargo xtask bench` runs it in the test\n"
        "virtual environment with scipy added). Python "
        f"{sys.version.split()[0]}, touchdown {touchdown.__version__}, SciPy {scipy_version}.\n"
    )
    md.append(
        f"One default landing (1 ms history), medians of {args.repeats} calls, each `touchdown.run` "
        "followed by the\nRust `touchdown::simulate` of the same scenario timed in Rust in the "
        "same process:\n"
    )
    md.append("| | median |\n|---|---:|")
    md.append(f"| `touchdown.run(scenario)` from Python | {micro(python)} |")
    md.append(f"| `touchdown::simulate(&scenario)` in Rust | {micro(rust)} |")
    md.append(
        f"| the binding's overhead | {micro(python - rust)} ({100 * (python - rust) / rust:.1f} %) |"
    )
    md.append(f"| then `run.summary` (a dict of summary.json) | {micro(summary)} |")
    md.append(f"| then `run.history` (a DataFrame of {rows} rows) | {micro(history)} |\n")
    md.append(
        f"{count} landings (sink speed 1-4 m/s by yield stress 0-50 kPa, metrics only) built "
        "with `Scenario.set`\nand run by `touchdown.run_many`, against SciPy's median landing at "
        "equal accuracy\n(`benches/scipy/baseline.py default.toml "
        + " ".join(SCIPY_ARGS)
        + "`):\n"
    )
    md.append("| | total | per landing | SciPy / this |\n|---|---:|---:|---:|")
    md.append(f"| building the scenarios (two `set` each) | {build:.2f} s | {micro(build / count)} | |")
    for threads in (2, 1):
        t = runs[threads]
        md.append(
            f"| `run_many(..., threads={threads})` | {t:.2f} s | {micro(t / count)} | "
            f"{scipy / (t / count):.0f}x |"
        )
    md.append(f"| SciPy, one landing with its metrics | | {scipy * 1e3:.2f} ms | |\n")
    md.append(
        f"The process peaked at {peak:.0f} MB with the {count} scenarios built (each keeps its "
        "parsed form and\nthe keys set on the document it shares with the others). touchdown runs these landings at its default tolerance "
        "(rtol 1e-6), tighter than\nthe rtol 1e-3 at which it already keeps every metric within "
        "0.1 %, so the ratio is a lower bound.\nA grid is cheaper as a study: `touchdown.sweep` "
        "sets each point's keys in Rust, without the\nper-scenario `set` above.\n"
    )
    print("\n".join(md))


if __name__ == "__main__":
    main()
