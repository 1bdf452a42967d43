#!/usr/bin/env python3
"""The cost of splitting a frame across MPI ranks on one machine.

Renders each scene at 1920x1080 in three ways, interleaved round by round after a warm-up:
  process   plain `phongcl render`, no mpirun (PoCL on every core)
  1x2       `mpirun -n 1`: one rank, PoCL on both cores (POCL_MAX_PTHREAD_COUNT=2)
  2x1       `mpirun -n 2`: two ranks, one PoCL thread each, each rank rasterizing and
            shading its band, rank 0 gathering the bands and writing the file
and reports medians of the whole command's wall time, the ranks' own band times (what
phongcl prints: the slowest rank's and the mean), the load imbalance (slowest / mean), the
ranks' mean time per stage and rank 0's gather and write (phongcl's stderr line), and the
ratios against 1x2 measured in the same rounds. The machine is shared: quote ratios, with
the load average printed at the start and the end.

    bench/mpi_split.py [--rounds 5] [--build build] [--csv bench/results/mpi_split.csv]
                       [--without-mpi build-nompi]

--without-mpi names a build configured with -DPHONGCL_MPI=OFF: then a small render (the
default scene at 64x48, no mpirun) is also timed in both builds, interleaved, to show what
linking MPI costs a plain `phongcl render` (MPI itself is initialized only under mpirun).
"""
import argparse
import csv
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = ["bunny.json", "many_lights.json"]
BAND_TIMES = re.compile(r"bands rendered in ([0-9.]+) s at the slowest rank, ([0-9.]+) s on average")
STAGES = re.compile(r"meshes and eye space ([0-9.]+) s, band choice ([0-9.]+) s, raster ([0-9.]+) s, "
                    r"shade ([0-9.]+) s; on rank 0: gather ([0-9.]+) s, write ([0-9.]+) s")
STAGE_NAMES = ["geometry_s", "band_choice_s", "raster_s", "shade_s", "gather_s", "write_s"]


def load_average():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def run(config, phongcl, scene, out):
    render = [phongcl, "render", os.path.join(ROOT, "scenes", scene), "-o", out, "--width", "1920", "--height", "1080"]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    env.pop("POCL_MAX_PTHREAD_COUNT", None)  # phongcl gives each rank its share of the cores
    if config == "process":
        command = ["nice"] + render
    else:
        ranks = {"1x2": "1", "2x1": "2"}[config]
        command = ["nice", "mpirun", "-n", ranks, "--oversubscribe"] + render
    start = time.perf_counter()
    done = subprocess.run(command, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"mpi_split: {' '.join(command)} failed ({done.returncode}):\n{done.stdout}{done.stderr}")
    match = BAND_TIMES.search(done.stdout)
    slowest, mean = (float(match.group(1)), float(match.group(2))) if match else (float("nan"), float("nan"))
    stages = STAGES.search(done.stderr)
    return (wall, slowest, mean) + (tuple(float(g) for g in stages.groups()) if stages else (float("nan"),) * 6)


def startup_ratio(with_mpi, without_mpi, rounds):
    """Medians of a small plain render in the build with MPI and the one without, and their ratio."""
    scene = os.path.join(ROOT, "scenes", "default.json")
    times = {with_mpi: [], without_mpi: []}
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "small.png")
        for r in range(rounds + 2):
            for program in ([with_mpi, without_mpi] if r % 2 == 0 else [without_mpi, with_mpi]):
                start = time.perf_counter()
                subprocess.run(["nice", program, "render", scene, "-o", out, "--width", "64", "--height", "48"],
                               check=True, capture_output=True)
                if r >= 2:  # two warm-up rounds
                    times[program].append(time.perf_counter() - start)
    a, b = statistics.median(times[with_mpi]), statistics.median(times[without_mpi])
    return a, b, a / b


def launch_costs(phongcl, rounds):
    """Medians of `mpirun -n 1 true` (the launch alone), `mpirun -n 1 phongcl --help` (launch,
    MPI_Init, MPI_Finalize) and a plain `phongcl --help`: what a job's start costs."""
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    commands = {"mpirun true": ["mpirun", "-n", "1", "true"],
                "mpirun phongcl --help": ["mpirun", "-n", "1", phongcl, "--help"],
                "phongcl --help": [phongcl, "--help"]}
    times = {name: [] for name in commands}
    for r in range(rounds + 2):
        for name, command in commands.items():
            start = time.perf_counter()
            subprocess.run(["nice"] + command, env=env, check=True, capture_output=True)
            if r >= 2:
                times[name].append(time.perf_counter() - start)
    return {name: statistics.median(t) for name, t in times.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--csv", default=os.path.join(ROOT, "bench", "results", "mpi_split.csv"))
    parser.add_argument("--without-mpi", help="a build folder configured with -DPHONGCL_MPI=OFF")
    args = parser.parse_args()
    phongcl = os.path.join(args.build, "phongcl")
    configs = ["process", "1x2", "2x1"]
    print(f"load average at the start: {load_average()}")
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "out.png")
        for scene in SCENES:
            for config in configs:  # warm-up: PoCL's kernel cache, the page cache
                run(config, phongcl, scene, out)
            samples = {c: [] for c in configs}
            for r in range(args.rounds):
                order = configs[r % 3:] + configs[:r % 3]  # each config leads a round in turn
                for config in order:
                    samples[config].append(run(config, phongcl, scene, out))
            base_wall = statistics.median(s[0] for s in samples["1x2"])
            base_band = statistics.median(s[1] for s in samples["1x2"])
            for config in configs:
                wall = statistics.median(s[0] for s in samples[config])
                slowest = statistics.median(s[1] for s in samples[config])
                mean = statistics.median(s[2] for s in samples[config])
                imbalance = statistics.median(s[1] / s[2] for s in samples[config]) if config != "process" else float("nan")
                rows.append({"scene": scene, "config": config, "rounds": args.rounds,
                             "wall_s": f"{wall:.3f}", "wall_vs_1x2": f"{wall / base_wall:.3f}",
                             "band_slowest_s": f"{slowest:.3f}", "band_mean_s": f"{mean:.3f}",
                             "band_vs_1x2": f"{slowest / base_band:.3f}", "imbalance": f"{imbalance:.3f}",
                             "gathered_bytes": 1920 * 1080 * 4 if config == "2x1" else 0,
                             **{name: f"{statistics.median(s[3 + k] for s in samples[config]):.3f}"
                                for k, name in enumerate(STAGE_NAMES)}})
    print(f"load average at the end: {load_average()}")
    header = list(rows[0].keys())
    print("  ".join(f"{h:>14}" for h in header))
    for row in rows:
        print("  ".join(f"{str(row[h]):>14}" for h in header))
    launch = launch_costs(phongcl, 4 * args.rounds)
    print("medians of %d: %s" % (4 * args.rounds, ", ".join(f"{n} {t * 1e3:.0f} ms" for n, t in launch.items())))
    print(f"  so MPI_Init + MPI_Finalize cost about "
          f"{(launch['mpirun phongcl --help'] - launch['mpirun true'] - launch['phongcl --help']) * 1e3:.0f} ms")
    if args.without_mpi:
        a, b, ratio = startup_ratio(phongcl, os.path.join(args.without_mpi, "phongcl"), 4 * args.rounds)
        print(f"plain render of the default scene at 64x48, medians of {4 * args.rounds}: with MPI linked "
              f"{a * 1e3:.1f} ms, without {b * 1e3:.1f} ms, ratio {ratio:.3f}")
    os.makedirs(os.path.dirname(args.csv), exist_ok=True)
    with open(args.csv, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=header)
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()
