#!/usr/bin/env python3
"""Throughput of the Python module against the CLI (docs/python.md, "Performance").

  PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_python.py

1. pdrnav.run on a 1-hour 200 Hz log against `pdrnav run` on the same log, neither writing a
   track (the CLI's in-process wall_s, and its process time; best of --repeat).
2. Core.push in batches of 1,000 samples against the C++ core alone (`pdrnav bench`, samples
   preloaded in memory in both).
The log is made once with `pdrnav simulate --scenario config/scenarios/trail.yaml --seed 1`.
Not a test (ctest does not run it): the figures depend on the machine.
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import pdrnav

REPO = pathlib.Path(__file__).resolve().parents[2]


def timed(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=str(REPO / "build" / "bin" / "pdrnav"))
    ap.add_argument("--config", default=str(REPO / "config" / "pdr-only.yaml"))
    ap.add_argument("--log-dir", default="/tmp/sim", help="simulated once into this folder if imu.csv is missing")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--batch", type=int, default=1000)
    a = ap.parse_args()

    log = pathlib.Path(a.log_dir) / "imu.csv"
    if not log.exists():
        subprocess.run([a.cli, "simulate", "--scenario", str(REPO / "config" / "scenarios" / "trail.yaml"), "--output",
                        a.log_dir, "--seed", "1", "--no-progress"], check=True)

    # 1. The whole replay, neither side writing a track file (--output '': none), so both do
    # the same work. The CLI's own wall_s (in-process, like pdrnav.run's) is the strict figure;
    # its process wall time (start-up included) is what a user waits for.
    cli_internal = []

    def cli_run():
        out = subprocess.run([a.cli, "run", "--config", a.config, "--input", str(log), "--output", "", "--json",
                              "--no-progress"], check=True, capture_output=True, text=True).stdout
        cli_internal.append(json.loads(out)["wall_s"])

    result = None

    def py_run():
        nonlocal result
        result = pdrnav.run(a.config, log)

    # Interleaved, best of each: a busy machine slows both sides alike.
    cli_s, py_s = float("inf"), float("inf")
    for _ in range(a.repeat):
        cli_s = min(cli_s, timed(cli_run))
        py_s = min(py_s, timed(py_run))
    cli_wall = min(cli_internal)
    n = result.summary["samples"]
    print(f"log            {log}: {n} samples, {result.summary['duration_s'] / 60:.1f} min, "
          f"{result.summary['footfalls']} footfalls; best of {a.repeat}")
    print(f"pdrnav run     {cli_wall:.3f} s in the run ({n / cli_wall:,.0f} samples/s), {cli_s:.3f} s with process start")
    print(f"pdrnav.run     {py_s:.3f} s for the call ({n / py_s:,.0f} samples/s): "
          f"{100 * (py_s / cli_wall - 1):+.1f} % over the CLI's run, {100 * (py_s / cli_s - 1):+.1f} % over its process")

    # 2. The core fed from memory.
    samples = pdrnav.read_imu(log)
    b = a.batch

    def push_all():
        core = pdrnav.Core(a.config)
        for i in range(0, len(samples), b):
            core.push(samples[i:i + b])
        core.finish()

    cpp_rate, py_rate = 0.0, 0.0
    for _ in range(a.repeat):
        bench = json.loads(subprocess.run([a.cli, "bench", "--config", a.config, "--input", str(log), "--json",
                                           "--min-time", "1"], check=True, capture_output=True, text=True).stdout)
        cpp_rate = max(cpp_rate, bench["core_samples_per_s"])
        py_rate = max(py_rate, len(samples) / timed(push_all))
    print(f"C++ core       {cpp_rate:,.0f} samples/s (pdrnav bench, core alone)")
    print(f"Core.push      {py_rate:,.0f} samples/s (batches of {b})  = {100 * py_rate / cpp_rate:.1f} % of the C++ core")
    ok = py_s <= 1.10 * cli_wall and py_rate >= 0.80 * cpp_rate
    print("targets        run overhead <= 10 %, Core.push >= 80 %:", "met" if ok else "NOT met")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
