#!/usr/bin/python3
"""Benchmarks, charts: draws the PNG charts from a results CSV of the benchmark program.

usage: bench/plot.py RESULTS.csv [--out DIR] [--scene S] [--kind K] [--error METRIC]
                     [--error-lights L1,L2,...]

The CSV starts with "# key = value" lines (the machine and its measured ceilings, see
bench/machine.h) followed by one row per measurement (columns in bench/measurement.h).
Charts, each drawn only when the CSV holds what it needs, so a partial run still plots:

  throughput_<scene>_<kind>.png    pixel-lights/s against L, log-log, one line per method,
                                   with the machine's ceiling (roofline) where the header
                                   gives flops_per_pixel_light.<kind> and bytes_per_pixel
  error_vs_throughput_<scene>_<kind>_L<n>.png
                                   error (log) against throughput, one point per method,
                                   one chart per light count (or those --error-lights
                                   names), the Pareto front drawn
  frame_time_<scene>_<kind>.png    end-to-end frame time against L, where frames were timed
  scaling_resolution_<scene>_<kind>.png   throughput against pixels per frame
  scaling_threads_<scene>_<kind>.png      throughput at each thread count, per method
  shininess_throughput.png         pixel-lights/s against the material's shininess q, log-log,
                                   one line per method, q that are not whole numbers marked
  shininess_error.png              error (log) against q, one line per method

A many-light file (bench/many_lights.h: its column row names error_budget) gets its own charts:

  many_lights_throughput_<scene>.png   pixel-lights/s counting all L lights against L, one
                                       line per error budget E beside the dense kernel
  many_lights_time_split_<scene>.png   per L, each method's frame as shading + binning
  many_lights_error_vs_throughput_<scene>.png
                                       max error against the dense image against throughput,
                                       a line per L through its budgets

A frame-part file (bench/frames.h: its column row names png_sequence_ms) gets two charts:

  frames_per_second.png            frames/s against L: the sequence's raster + shade, the PNG
                                   sequence (encode overlapped), one `phongcl render` per frame
  frames_time_split.png            per L, the sequence's frame as raster + shade, beside the
                                   writer thread's encode per frame and the PNG sequence's wall time,
                                   with one PNG's encode alone at either zlib level

A stability file (bench/stability.h: its column row names verdict) gets one chart per case
family that varies a parameter:

  stability_<family>.png               the largest error against the double reference, in 8-bit
                                       steps (log), against the parameter, one line per method,
                                       and the case's condition (how far the reference itself
                                       moves under one-ulp perturbations of its inputs) in grey

Runs on Debian's python3-matplotlib (and the numpy it brings); hence /usr/bin/python3.
"""

import argparse
import collections
import csv
import math
import os
import sys

from results_file import ResultsError, read_header_and_lines, slug  # bench/, beside this file

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402  (must follow the backend choice)

INTEGER_COLUMNS = {"lights", "width", "height", "threads", "repetitions"}
TEXT_COLUMNS = {"scene", "method", "light_kind", "part", "note"}
REQUIRED_COLUMNS = {"scene", "method", "light_kind", "lights", "width", "height", "threads",
                    "shade_s_median", "pixel_lights_per_s"}
ERROR_METRICS = {"max_abs_error": "max absolute error", "rmse": "RMSE",
                 "differing_8bit_share": "share of 8-bit pixels that differ"}
# Where an error of exactly 0 is drawn on a log axis (labelled "exact").
EXACT_FLOOR = 1e-9


def read_table(path, required, text_columns, integer_columns, row_word):
    """Reads a results file: '# key = value' header lines, then a CSV column row and its rows.
    Returns (header dict, row dicts with numbers parsed, None where empty)."""
    header, lines = read_header_and_lines(path)
    if not lines:
        raise ResultsError(f"{path}: no column row and no measurements")
    reader = csv.DictReader(lines)
    missing = required - set(reader.fieldnames or [])
    if missing:
        raise ResultsError(f"{path}: missing columns {', '.join(sorted(missing))}")
    rows = []
    for number, raw in enumerate(reader, start=1):
        row = {}
        for key, text in raw.items():
            if key in text_columns or key is None:
                row[key] = text
            elif text is None or text == "":
                row[key] = None
            else:
                try:
                    row[key] = int(text) if key in integer_columns else float(text)
                except ValueError:
                    raise ResultsError(f"{path}: {row_word} {number}: column {key}: '{text}' is not a number")
        rows.append(row)
    return header, rows


def read_results(path):
    """Returns (header dict, list of row dicts with numbers parsed, None where empty)."""
    header, rows = read_table(path, REQUIRED_COLUMNS, TEXT_COLUMNS, INTEGER_COLUMNS, "measurement")
    # A row without a rate (an interrupted measurement) has nothing to draw.
    rows = [row for row in rows if row.get("pixel_lights_per_s") and row["pixel_lights_per_s"] > 0]
    if not rows:
        raise ResultsError(f"{path}: a column row but no measured rates")
    return header, rows


def header_float(header, key):
    try:
        return float(header[key])
    except (KeyError, ValueError):
        return None


def method_colors(rows):
    """One color per method, the same in every chart."""
    methods = sorted({r["method"] for r in rows})
    # tab20's ten strong colors first, then their light partners: a dozen methods stay apart.
    palette = list(plt.get_cmap("tab20").colors)
    cycle = palette[0::2] + palette[1::2]
    return {m: cycle[i % len(cycle)] for i, m in enumerate(methods)}


def line_style(method, colors):
    """Solid, dashed, dash-dot or dotted by method, so that methods of the same speed, whose
    lines lie on one another, still show."""
    return ["-", "--", "-.", ":"][sorted(colors).index(method) % 4]


def most_common(values):
    return collections.Counter(values).most_common(1)[0][0]


def rate_range(row):
    """(low, high) pixel-lights/s from the slowest and fastest repetition."""
    work = row["width"] * row["height"] * row["lights"]
    slow, fast = row.get("shade_s_max"), row.get("shade_s_min")
    low = work / slow if slow else row["pixel_lights_per_s"]
    high = work / fast if fast else row["pixel_lights_per_s"]
    return low, high


def part_rows(rows, part):
    """The rows one part of the run measured (threads, sweep, resolution); every row when the
    file does not say which part measured them."""
    if any(r.get("part") for r in rows):
        return [r for r in rows if r.get("part") == part]
    return rows


def sweep_rows(rows):
    """The rows of the main sweep: the most common frame size, each method at its most threads."""
    if not rows:
        return []
    size = most_common((r["width"], r["height"]) for r in rows)
    at_size = [r for r in rows if (r["width"], r["height"]) == size]
    most_threads = {}
    for r in at_size:
        most_threads[r["method"]] = max(most_threads.get(r["method"], 0), r["threads"])
    return [r for r in at_size if r["threads"] == most_threads[r["method"]]]


def save(fig, out_dir, name, written):
    path = os.path.join(out_dir, name)
    # 100 dpi and Pillow's optimizer keep a chart near 50 KB, small enough to commit.
    fig.savefig(path, dpi=100, bbox_inches="tight", pil_kwargs={"optimize": True})
    plt.close(fig)
    written.append(path)


def ceiling(header, key):
    """A ceiling the run measured at its start and, in newer files, again at its end: the
    higher of the two, since anything else the machine ran meanwhile can only lower it."""
    values = [v for v in (header_float(header, key), header_float(header, key + "_end")) if v]
    return max(values) if values else None


def machine_caption(header):
    parts = [header.get("cpu_model", "")]
    peak, bandwidth = ceiling(header, "fma_peak_gflops"), ceiling(header, "bandwidth_gbs")
    if peak:
        parts.append(f"FMA peak {peak:.0f} GFLOP/s")
    if bandwidth:
        parts.append(f"bandwidth {bandwidth:.0f} GB/s")
    return ", ".join(p for p in parts if p)


def plot_throughput(header, rows, scene, kind, colors, out_dir, written):
    rows = sweep_rows(rows)
    by_method = collections.defaultdict(list)
    for r in rows:
        by_method[r["method"]].append(r)
    if not any(len(v) >= 1 for v in by_method.values()):
        return
    fig, ax = plt.subplots(figsize=(8, 5.5))
    all_lights = sorted({r["lights"] for r in rows})
    for method in sorted(by_method):
        points = sorted(by_method[method], key=lambda r: r["lights"])
        xs = [r["lights"] for r in points]
        ys = [r["pixel_lights_per_s"] for r in points]
        ranges = [rate_range(r) for r in points]
        # max(0, …): with one repetition the three times are one number, rounded apart in the CSV.
        yerr = [[max(0.0, y - lo) for y, (lo, _) in zip(ys, ranges)],
                [max(0.0, hi - y) for y, (_, hi) in zip(ys, ranges)]]
        ax.errorbar(xs, ys, yerr=yerr, marker="o", markersize=4, capsize=2, color=colors[method], label=method,
                    linestyle=line_style(method, colors))

    # The roofline: compute-bound at peak / flops, memory-bound at bandwidth · L / bytes. The
    # peak is the median of the short FMA runs taken at each point where the file has them: on
    # a shared machine the cores this process got during the sweep, not at its start.
    now = sorted(r["fma_peak_gflops_now"] for r in rows if r.get("fma_peak_gflops_now"))
    peak = now[len(now) // 2] if now else ceiling(header, "fma_peak_gflops")
    flops = header_float(header, f"flops_per_pixel_light.{kind}")
    bandwidth = ceiling(header, "bandwidth_gbs")
    bytes_per_pixel = header_float(header, "bytes_per_pixel")
    lo, hi = min(all_lights), max(all_lights)
    xs = [lo * (hi / lo) ** (i / 50) for i in range(51)] if hi > lo else [lo]
    compute = peak * 1e9 / flops if peak and flops else None
    if compute or (bandwidth and bytes_per_pixel):
        ys = []
        for x in xs:
            limits = []
            if compute:
                limits.append(compute)
            if bandwidth and bytes_per_pixel:
                limits.append(bandwidth * 1e9 * x / bytes_per_pixel)
            ys.append(min(limits))
        what = "compute" if compute and not (bandwidth and bytes_per_pixel) else \
               "memory" if not compute else "compute and memory"
        during = f", FMA {peak:.0f} GFLOP/s during the sweep" if now else ""
        ax.plot(xs, ys, color="black", linestyle="--", linewidth=1.2, label=f"machine ceiling ({what}{during})")

    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    width, height = rows[0]["width"], rows[0]["height"]
    ax.set_xlabel("lights L")
    ax.set_ylabel("pixel-lights per second (median; bars: min–max)")
    ax.set_title(f"Shading throughput, {kind} lights, {scene} {width}×{height}\n{machine_caption(header)}",
                 fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, f"throughput_{scene}_{kind}.png", written)


def pareto_front(points):
    """The points no other point beats on both speed (higher) and error (lower)."""
    front = []
    best_error = math.inf
    for rate, error, method in sorted(points, key=lambda p: (-p[0], p[1])):
        if error < best_error:
            front.append((rate, error, method))
            best_error = error
    return front


def plot_error_vs_throughput(rows, scene, kind, metric, colors, out_dir, written, only_lights=None):
    rows = [r for r in sweep_rows(rows) if r.get(metric) is not None]
    for lights in sorted({r["lights"] for r in rows}):
        if only_lights and lights not in only_lights:
            continue
        at_l = [r for r in rows if r["lights"] == lights]
        points = [(r["pixel_lights_per_s"], max(r[metric], EXACT_FLOOR), r["method"]) for r in at_l]
        if not points:
            continue
        fig, ax = plt.subplots(figsize=(7, 5))
        # Methods of about the same speed and error sit on one spot: each label goes above or
        # below the ones already placed near it, so they do not print over each other.
        placed = []
        for rate, error, method in sorted(points):
            ax.scatter([rate], [error], color=colors[method], s=40, zorder=3)
            label = method + (" (exact)" if error <= EXACT_FLOOR else "")
            near = sum(1 for r, e in placed if abs(math.log(rate / r)) < 0.15 and abs(math.log10(error / e)) < 0.5)
            placed.append((rate, error))
            ax.annotate(label, (rate, error), textcoords="offset points", xytext=(5, [4, -11, 15, -22][near % 4]),
                        fontsize=8)
        front = pareto_front(points)
        if len(front) > 1:
            xs, ys = [p[0] for p in front], [p[1] for p in front]
            ax.step(xs, ys, where="post", color="gray", linestyle="-", linewidth=1, zorder=2, label="Pareto front")
            ax.legend(fontsize=8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("pixel-lights per second (median)")
        ax.set_ylabel(f"{ERROR_METRICS[metric]} against the double reference")
        ax.set_title(f"Speed against accuracy, L = {lights} {kind} lights, {scene}", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        save(fig, out_dir, f"error_vs_throughput_{scene}_{kind}_L{lights}.png", written)


def plot_frame_time(rows, scene, kind, colors, out_dir, written):
    """Frame time (rasterize + shade + image) against L, for the methods whose frames were timed."""
    rows = [r for r in sweep_rows(rows) if r.get("frame_s_median")]
    by_method = collections.defaultdict(list)
    for r in rows:
        by_method[r["method"]].append(r)
    if not by_method:
        return
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for method in sorted(by_method):
        points = sorted(by_method[method], key=lambda r: r["lights"])
        xs = [r["lights"] for r in points]
        ys = [1e3 * r["frame_s_median"] for r in points]
        low = [1e3 * (r.get("frame_s_min") or r["frame_s_median"]) for r in points]
        high = [1e3 * (r.get("frame_s_max") or r["frame_s_median"]) for r in points]
        yerr = [[max(0.0, y - lo) for y, lo in zip(ys, low)], [max(0.0, hi - y) for y, hi in zip(ys, high)]]
        ax.errorbar(xs, ys, yerr=yerr, marker="o", markersize=4, capsize=2, color=colors[method], label=method,
                    linestyle=line_style(method, colors))
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    width, height = rows[0]["width"], rows[0]["height"]
    ax.set_xlabel("lights L")
    ax.set_ylabel("frame time, ms (median; bars: min–max)")
    ax.set_title(f"End-to-end frame (geometry, rasterization, shading, image), {kind} lights, "
                 f"{scene} {width}×{height}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, f"frame_time_{scene}_{kind}.png", written)


def plot_resolution_scaling(rows, scene, kind, colors, out_dir, written):
    # Each method at its most threads; L is the light count measured at the most frame sizes.
    most_threads = {}
    for r in rows:
        most_threads[r["method"]] = max(most_threads.get(r["method"], 0), r["threads"])
    rows = [r for r in rows if r["threads"] == most_threads[r["method"]]]
    sizes_per_l = collections.defaultdict(set)
    for r in rows:
        sizes_per_l[r["lights"]].add((r["width"], r["height"]))
    if not sizes_per_l:
        return
    lights = max(sizes_per_l, key=lambda l: (len(sizes_per_l[l]), l))
    if len(sizes_per_l[lights]) < 2:
        return
    fig, ax = plt.subplots(figsize=(7, 5))
    by_method = collections.defaultdict(list)
    for r in rows:
        if r["lights"] == lights:
            by_method[r["method"]].append(r)
    for method in sorted(by_method):
        points = sorted(by_method[method], key=lambda r: r["width"] * r["height"])
        if len(points) < 2:
            continue
        ax.plot([r["width"] * r["height"] for r in points], [r["pixel_lights_per_s"] for r in points],
                marker="o", color=colors[method], label=method)
    ax.set_xscale("log")
    ax.set_yscale("log")
    # The frame sizes themselves as the ticks: a reader knows 1920×1080 better than 2.07e6.
    sizes = sorted(sizes_per_l[lights], key=lambda s: s[0] * s[1])
    ax.set_xticks([w * h for w, h in sizes])
    ax.set_xticklabels([f"{w}×{h}" for w, h in sizes], rotation=20, fontsize=8)
    ax.minorticks_off()
    ax.set_xlabel("frame size (log of pixels per frame)")
    ax.set_ylabel("pixel-lights per second (median)")
    ax.set_title(f"Scaling with resolution, L = {lights} {kind} lights, {scene}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, f"scaling_resolution_{scene}_{kind}.png", written)


def plot_thread_scaling(rows, scene, kind, colors, out_dir, written):
    if not rows:
        return
    size = most_common((r["width"], r["height"]) for r in rows)
    rows = [r for r in rows if (r["width"], r["height"]) == size]
    # The light count where the most methods were measured at more than one thread count (a
    # one-thread method such as the reference beside a two-thread one is no comparison).
    threads_of = collections.defaultdict(lambda: collections.defaultdict(set))
    for r in rows:
        threads_of[r["lights"]][r["method"]].add(r["threads"])

    def compared(l):
        return sorted(m for m, counts in threads_of[l].items() if len(counts) >= 2)

    lights = max(threads_of, key=lambda l: (len(compared(l)), l))
    methods = compared(lights)
    if not methods:
        return
    thread_counts = sorted({t for m in methods for t in threads_of[lights][m]})
    rate = {(r["method"], r["threads"]): r["pixel_lights_per_s"] for r in rows if r["lights"] == lights}
    fig, ax = plt.subplots(figsize=(max(6, 1.4 * len(methods) + 2), 5))
    width = 0.8 / len(thread_counts)
    for j, threads in enumerate(thread_counts):
        xs = [i + (j - (len(thread_counts) - 1) / 2) * width for i in range(len(methods))]
        ys = [rate.get((m, threads), 0) for m in methods]
        bars = ax.bar(xs, ys, width=width, label=f"{threads} thread{'s' if threads > 1 else ''}",
                      color=[colors[m] for m in methods], alpha=0.45 + 0.55 * (j + 1) / len(thread_counts),
                      edgecolor="black", linewidth=0.5)
        if j > 0:
            for bar, m in zip(bars, methods):
                base = rate.get((m, thread_counts[0]))
                here = rate.get((m, threads))
                if base and here:
                    ax.annotate(f"×{here / base:.2f}", (bar.get_x() + bar.get_width() / 2, here),
                                textcoords="offset points", xytext=(0, 2), ha="center", fontsize=7)
    ax.set_xticks(range(len(methods)))
    ax.set_xticklabels(methods, rotation=20, ha="right", fontsize=8)
    ax.set_yscale("log")
    ax.set_ylabel("pixel-lights per second (median)")
    ax.set_title(f"Scaling with threads, L = {lights} {kind} lights, {scene} {size[0]}×{size[1]}\n"
                 f"(×: speed-up over {thread_counts[0]} thread{'s' if thread_counts[0] > 1 else ''})", fontsize=10)
    ax.grid(True, axis="y", which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, f"scaling_threads_{scene}_{kind}.png", written)


def shininess_rows(rows):
    """The shininess part's rows at its most common point (scene, kind, L, frame size), each
    method at its most threads; [] when the file has no such part (older files have none)."""
    rows = [r for r in rows if r.get("part") == "shininess" and r.get("shininess") is not None]
    if not rows:
        return []
    point = most_common((r["scene"], r["light_kind"], r["lights"], r["width"], r["height"]) for r in rows)
    rows = [r for r in rows if (r["scene"], r["light_kind"], r["lights"], r["width"], r["height"]) == point]
    most_threads = {}
    for r in rows:
        most_threads[r["method"]] = max(most_threads.get(r["method"], 0), r["threads"])
    return [r for r in rows if r["threads"] == most_threads[r["method"]]]


def shininess_axis(ax, rows):
    """A log x axis with the measured q as its ticks; q = 0, which a log axis cannot show, is
    drawn at half the smallest other q and labelled 0. Returns the function placing a q."""
    values = sorted({r["shininess"] for r in rows})
    positive = [q for q in values if q > 0]
    zero_at = positive[0] / 2 if positive else 0.5

    def at(q):
        return q if q > 0 else zero_at

    ax.set_xscale("log")
    ax.set_xticks([at(q) for q in values])
    # Four digits and a slant keep neighbours such as 96.078431 and 128 from overlapping.
    ax.set_xticklabels([f"{q:.4g}" + ("" if q.is_integer() else "*") for q in values], fontsize=8, rotation=30,
                       ha="right")
    ax.minorticks_off()
    # The q that are not whole numbers: the exact kernel's squaring does not apply there.
    for q in values:
        if not q.is_integer():
            ax.axvline(at(q), color="gray", linestyle=":", linewidth=1, zorder=1)
    ax.set_xlabel("material shininess q (log; * and hollow markers: not a whole number)")
    return at


def plot_shininess_lines(rows, value, colors, ax, at, spread=None):
    """One line per method through its q, whole q filled, the others hollow; `spread` gives a
    point's (low, high) for its bar."""
    by_method = collections.defaultdict(list)
    for r in rows:
        if value(r) is not None:
            by_method[r["method"]].append(r)
    for method in sorted(by_method):
        points = sorted(by_method[method], key=lambda r: r["shininess"])
        xs = [at(r["shininess"]) for r in points]
        ys = [value(r) for r in points]
        ax.plot(xs, ys, color=colors[method], label=method, zorder=2, linestyle=line_style(method, colors))
        if spread:
            ranges = [spread(r) for r in points]
            yerr = [[max(0.0, y - lo) for y, (lo, _) in zip(ys, ranges)],
                    [max(0.0, hi - y) for y, (_, hi) in zip(ys, ranges)]]
            ax.errorbar(xs, ys, yerr=yerr, fmt="none", ecolor=colors[method], capsize=2, zorder=2)
        for x, y, r in zip(xs, ys, points):
            whole = r["shininess"].is_integer()
            ax.scatter([x], [y], s=30, zorder=3, color=colors[method] if whole else "white",
                       edgecolors=colors[method], linewidths=1.5)
    return bool(by_method)


def plot_shininess(header, rows, metric, colors, out_dir, written):
    rows = shininess_rows(rows)
    if not rows:
        return
    scene, kind, lights = rows[0]["scene"], rows[0]["light_kind"], rows[0]["lights"]
    width, height = rows[0]["width"], rows[0]["height"]

    fig, ax = plt.subplots(figsize=(8, 5.5))
    at = shininess_axis(ax, rows)
    plot_shininess_lines(rows, lambda r: r["pixel_lights_per_s"], colors, ax, at, rate_range)
    ax.set_yscale("log")
    ax.set_ylabel("pixel-lights per second (median; bars: min–max)")
    ax.set_title(f"Shading throughput against shininess, L = {lights} {kind} lights, {scene} {width}×{height}\n"
                 f"{machine_caption(header)}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, "shininess_throughput.png", written)

    fig, ax = plt.subplots(figsize=(8, 5.5))
    at = shininess_axis(ax, rows)
    drawn = plot_shininess_lines(rows, lambda r: None if r.get(metric) is None else max(r[metric], EXACT_FLOOR),
                                 colors, ax, at)
    if not drawn:
        plt.close(fig)
        return
    ax.set_yscale("log")
    ax.set_ylabel(f"{ERROR_METRICS[metric]} against the double reference (exact: {EXACT_FLOOR:g})")
    ax.set_title(f"Error against shininess, L = {lights} {kind} lights, {scene} {width}×{height}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, "shininess_error.png", written)


# ---- The many-light part (bench/many_lights.h): its own file, its own columns -------------

MANY_LIGHTS_TEXT_COLUMNS = {"scene", "part", "light_kind", "method", "note"}
MANY_LIGHTS_REQUIRED = {"scene", "part", "lights", "method", "error_budget", "binning_s_median",
                        "shading_s_median", "total_s_median", "pixel_lights_per_s", "max_error_vs_dense"}


def is_many_lights_file(path):
    """Whether the file is the many-light part's (its column row names error_budget)."""
    try:
        with open(path, newline="") as f:
            for line in f:
                if not line.startswith("#") and line.strip():
                    return "error_budget" in next(csv.reader([line]))
    except OSError:
        return False
    return False


def read_many_lights(path):
    """Returns (header dict, measured rows with numbers parsed, None where empty)."""
    header, rows = read_table(path, MANY_LIGHTS_REQUIRED, MANY_LIGHTS_TEXT_COLUMNS, set(), "row")
    rows = [row for row in rows if row.get("pixel_lights_per_s")]
    if not rows:
        raise ResultsError(f"{path}: a column row but no measured rows")
    return header, rows


def budget_label(row):
    if row["method"] == "dense":
        return "dense (culling off)"
    # culled-host: the same budget with the binning's bounds on the host (in double).
    where = ", host binning" if row["method"] == "culled-host" else ""
    e = row["error_budget"]
    if e == 0:
        return "E = 0" + where
    for denominator in (255, 510):
        steps = e * denominator
        if abs(steps - round(steps)) < 1e-6:
            return f"E = {round(steps)}/{denominator}{where}"
    return f"E = {e:g}{where}"


def budget_order(row):
    if row["method"] == "dense":
        return -1.0
    return row["error_budget"] + (1e-9 if row["method"] == "culled-host" else 0.0)


def many_lights_labels(rows):
    """The methods in order (dense, then E rising) with a color each."""
    seen = {}
    for r in sorted(rows, key=budget_order):
        seen.setdefault(budget_label(r), budget_order(r))
    labels = sorted(seen, key=seen.get)
    palette = ["black"] + list(plt.get_cmap("viridis")(i / max(1, len(labels) - 1)) for i in range(len(labels) - 1))
    return labels, dict(zip(labels, palette))


def plot_many_lights_throughput(header, rows, scene, out_dir, written):
    labels, colors = many_lights_labels(rows)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label in labels:
        points = sorted((r["lights"], r["pixel_lights_per_s"]) for r in rows if budget_label(r) == label)
        if not points:
            continue
        ax.plot([p[0] for p in points], [p[1] for p in points], marker="o", color=colors[label],
                linestyle="--" if label.startswith("dense") else "-", label=label)
    # Where the dense kernel was over its limit, the rows carry its earlier L's time scaled by L.
    extrapolated = {}
    for r in rows:
        if r.get("dense_extrapolated") and r.get("dense_total_s_median"):
            extrapolated[r["lights"]] = r["width"] * r["height"] * r["lights"] / r["dense_total_s_median"]
    measured = sorted((r["lights"], r["pixel_lights_per_s"]) for r in rows if r["method"] == "dense")
    if extrapolated and measured:
        points = [measured[-1]] + sorted(extrapolated.items())
        ax.plot([p[0] for p in points], [p[1] for p in points], color="black", linestyle=":", marker="x",
                label="dense, extrapolated (linear in L)")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("lights L")
    ax.set_ylabel("pixel-lights/s, all L lights counted")
    width, height = int(rows[0]["width"]), int(rows[0]["height"])
    ax.set_title(f"Many lights, {scene}, {width}×{height}: culled within E against dense\n"
                 "(time = binning + shading kernel, medians)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.text(0.01, -0.04, machine_caption(header), fontsize=7, alpha=0.7)
    save(fig, out_dir, f"many_lights_throughput_{scene}.png", written)


def plot_many_lights_split(header, rows, scene, out_dir, written):
    """Per L, a stacked bar per method: shading (device time) under binning (wall)."""
    labels, colors = many_lights_labels(rows)
    lights = sorted({r["lights"] for r in rows})
    fig, axes = plt.subplots(1, len(lights), figsize=(2.6 * len(lights) + 1, 4.2), squeeze=False)
    for ax, l in zip(axes[0], lights):
        at = [r for r in rows if r["lights"] == l]
        names = [lab for lab in labels if any(budget_label(r) == lab for r in at)]
        shading = [next(r["shading_s_median"] for r in at if budget_label(r) == lab) for lab in names]
        binning = [next(r["binning_s_median"] or 0.0 for r in at if budget_label(r) == lab) for lab in names]
        x = range(len(names))
        ax.bar(x, shading, color=[colors[n] for n in names], label="shading")
        ax.bar(x, binning, bottom=shading, color="white", edgecolor=[colors[n] for n in names], hatch="///",
               label="binning")
        for i, (s, b) in enumerate(zip(shading, binning)):
            if s + b > 0 and b > 0:
                ax.text(i, s + b, f"{100 * b / (s + b):.0f}%", ha="center", va="bottom", fontsize=7)
        ax.set_xticks(list(x))
        ax.set_xticklabels([n.replace("dense (culling off)", "dense").replace("E = ", "") for n in names],
                           rotation=60, fontsize=7)
        ax.set_title(f"L = {int(l)}", fontsize=9)
        ax.tick_params(axis="y", labelsize=7)
    axes[0][0].set_ylabel("seconds per frame (median)")
    handles = [plt.Rectangle((0, 0), 1, 1, color="grey"),
               plt.Rectangle((0, 0), 1, 1, facecolor="white", edgecolor="grey", hatch="///")]
    fig.legend(handles, ["shading kernel", "binning (its share of the frame above the bar)"], loc="lower center",
               bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8)
    fig.suptitle(f"Many lights, {scene}: where a frame's time goes (bars: dense, then E)", fontsize=10, y=1.02)
    fig.tight_layout()
    fig.text(0.01, -0.14, machine_caption(header), fontsize=7, alpha=0.7)
    save(fig, out_dir, f"many_lights_time_split_{scene}.png", written)


def plot_many_lights_error(header, rows, scene, out_dir, written):
    """The many-light points on speed against accuracy: each L a line through its budgets."""
    fig, ax = plt.subplots(figsize=(7, 4.5))
    lights = sorted({r["lights"] for r in rows})
    cmap = plt.get_cmap("plasma")
    for i, l in enumerate(lights):
        at = sorted((r for r in rows if r["lights"] == l and r["method"] == "culled"
                     and r.get("max_error_vs_dense") is not None), key=budget_order)
        if not at:
            continue
        color = cmap(i / max(1, len(lights) - 1) * 0.85)
        xs = [r["pixel_lights_per_s"] for r in at]
        ys = [max(r["max_error_vs_dense"], EXACT_FLOOR) for r in at]
        ax.plot(xs, ys, marker="o", color=color, label=f"L = {int(l)}, culled")
        for r, x, y in zip(at, xs, ys):
            ax.annotate(budget_label(r).replace("E = ", ""), (x, y), fontsize=6, xytext=(3, 3),
                        textcoords="offset points")
        dense = [r for r in rows if r["lights"] == l and r["method"] == "dense"]
        if dense:
            ax.plot([dense[0]["pixel_lights_per_s"]], [EXACT_FLOOR], marker="s", color=color, linestyle="none")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("pixel-lights/s (all L lights, binning + shading)")
    ax.set_ylabel("max error against the dense image")
    ax.axhline(EXACT_FLOOR, color="grey", linewidth=0.5)
    ax.text(ax.get_xlim()[0], EXACT_FLOOR, " exact (squares: dense)", fontsize=7, va="bottom")
    ax.set_title(f"Many lights, {scene}: speed against accuracy, a line per L through E", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.text(0.01, -0.04, machine_caption(header), fontsize=7, alpha=0.7)
    save(fig, out_dir, f"many_lights_error_vs_throughput_{scene}.png", written)


def plot_many_lights(path, out_dir, only_scene=None):
    """Draws the many-light charts of one file; returns the paths written."""
    header, rows = read_many_lights(path)
    os.makedirs(out_dir, exist_ok=True)
    written = []
    sweep = [r for r in rows if r["part"] == "many-lights"]
    for scene in sorted({r["scene"] for r in sweep}):
        if only_scene and scene != only_scene:
            continue
        at = [r for r in sweep if r["scene"] == scene]
        plot_many_lights_throughput(header, at, scene, out_dir, written)
        plot_many_lights_split(header, at, scene, out_dir, written)
        plot_many_lights_error(header, at, scene, out_dir, written)
    return written


# ---- The frame part (bench/frames.h): a sequence in one process against a process per frame --

FRAMES_REQUIRED = {"lights", "width", "height", "raster_ms", "shade_ms", "raster_shade_ms", "encode_ms",
                   "png_sequence_ms", "process_ms"}


def is_frames_file(path):
    """Whether the file is the frame part's (its column row names png_sequence_ms)."""
    try:
        with open(path, newline="") as f:
            for line in f:
                if not line.startswith("#") and line.strip():
                    return "png_sequence_ms" in next(csv.reader([line]))
    except OSError:
        return False
    return False


def plot_frames(path, out_dir):
    header, rows = read_table(path, FRAMES_REQUIRED, {"scene", "planes"}, set(), "row")
    rows = sorted((r for r in rows if r.get("raster_shade_ms")), key=lambda r: r["lights"])
    if not rows:
        raise ResultsError(f"{path}: a column row but no measured rows")
    os.makedirs(out_dir, exist_ok=True)
    written = []
    lights = [r["lights"] for r in rows]
    size = f"{int(rows[0]['width'])}×{int(rows[0]['height'])}"

    fig, ax = plt.subplots(figsize=(9.5, 4.5))
    ax.plot(lights, [1e3 / r["raster_shade_ms"] for r in rows], marker="o", label="sequence: raster + shade")
    ax.plot(lights, [1e3 / r["png_sequence_ms"] for r in rows], marker="s",
            label="sequence of PNG files (encode on its own thread)")
    if all(r.get("png_core_writers_ms") for r in rows):
        ax.plot(lights, [1e3 / r["png_core_writers_ms"] for r in rows], marker="s", fillstyle="none",
                linestyle="-.", label=f"sequence of PNG files, {int(rows[0]['writer_threads'])} writer threads")
    ax.plot(lights, [1e3 / r["process_ms"] for r in rows], marker="x", linestyle="--",
            label="one `phongcl render` process per frame")
    ax.axhline(60, color="grey", linestyle=":", linewidth=1, label="60 frames/s")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("point lights L")
    ax.set_ylabel("frames/s (medians)")
    ax.set_title(f"Frames of the bunny at {size}, orbiting: in one process against a process each", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.text(0.01, -0.04, machine_caption(header), fontsize=7, alpha=0.7)
    save(fig, out_dir, "frames_per_second.png", written)

    fig, ax = plt.subplots(figsize=(9.5, 4.5))
    x = list(range(len(rows)))
    raster = [r["raster_ms"] for r in rows]
    shade = [r["shade_ms"] for r in rows]
    ax.bar([i - 0.2 for i in x], raster, width=0.4, color="tab:blue", label="raster (rendering thread)")
    ax.bar([i - 0.2 for i in x], shade, width=0.4, bottom=raster, color="tab:orange", label="shade (rendering thread)")
    ax.bar([i + 0.2 for i in x], [r["encode_ms"] for r in rows], width=0.4, color="tab:green",
           label="PNG encode + write (writer thread)")
    ax.plot(x, [r["png_sequence_ms"] for r in rows], color="black", marker="o", linestyle="-",
            label="PNG sequence, wall time per frame")
    if all(r.get("png_smallest_ms") for r in rows):
        ax.plot([i + 0.2 for i in x], [r["png_smallest_ms"] for r in rows], color="tab:red", marker="_",
                markersize=20, linestyle="none", label="one PNG alone, zlib level 6 (single renders)")
        ax.plot([i + 0.2 for i in x], [r["png_fastest_ms"] for r in rows], color="darkgreen", marker="_",
                markersize=20, linestyle="none", label="one PNG alone, zlib level 1 (sequences)")
    ax.set_xticks(x)
    ax.set_xticklabels([str(int(l)) for l in lights])
    ax.set_xlabel("point lights L")
    ax.set_ylabel("milliseconds per frame (medians)")
    ax.set_title(f"Where a frame's time goes, bunny at {size}", fontsize=10)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.text(0.01, -0.04, machine_caption(header), fontsize=7, alpha=0.7)
    save(fig, out_dir, "frames_time_split.png", written)
    return written


# ---- The stability part (bench/stability.h): its own file, its own columns -----------------

STABILITY_TEXT_COLUMNS = {"group", "family", "case", "parameter", "method", "verdict"}
STABILITY_REQUIRED = {"group", "family", "case", "parameter", "value", "method", "applies", "max_error_lsb",
                      "condition_lsb", "verdict"}
# Where an error or condition of exactly 0 is drawn on the log axis, in 8-bit steps.
STABILITY_FLOOR = 1e-7


def is_stability_file(path):
    """Whether the file is the stability part's (its column row names verdict)."""
    try:
        with open(path, newline="") as f:
            for line in f:
                if not line.startswith("#") and line.strip():
                    return "verdict" in next(csv.reader([line]))
    except OSError:
        return False
    return False


def read_stability(path):
    header, rows = read_table(path, STABILITY_REQUIRED, STABILITY_TEXT_COLUMNS, {"applies"}, "row")
    if not rows:
        raise ResultsError(f"{path}: a column row but no rows")
    return header, rows


def plot_stability_family(family, rows, out_dir, written):
    parameter = rows[0]["parameter"]
    values = sorted({r["value"] for r in rows})
    methods = []
    for r in rows:
        if r["method"] not in methods and r["applies"]:
            methods.append(r["method"])
    fig, ax = plt.subplots(figsize=(8, 5))
    cmap = plt.get_cmap("tab20")
    failed_any = False
    for k, method in enumerate(methods):
        points = sorted((r["value"], r) for r in rows if r["method"] == method and r["applies"])
        xs = [v for v, _ in points]
        ys = [max(r["max_error_lsb"] or 0.0, STABILITY_FLOOR) for _, r in points]
        ax.plot(xs, ys, marker="o", markersize=4, label=method, color=cmap(k % 20),
                linestyle="-" if k < 10 else "--")
        for v, r in points:
            if r["verdict"].startswith("fails: "):  # NaN, Inf or out of range: crossed out
                ax.plot([v], [max(r["max_error_lsb"] or 0.0, STABILITY_FLOOR)], marker="x", markersize=12,
                        color="red")
                failed_any = True
    conditions = {}
    for r in rows:
        conditions[r["value"]] = max(conditions.get(r["value"], 0.0), r["condition_lsb"] or 0.0)
    ax.plot(values, [max(conditions[v], STABILITY_FLOOR) for v in values], color="grey", linewidth=4, alpha=0.5,
            label="condition (reference's move)")
    ax.axhline(0.5, color="black", linestyle=":", linewidth=1)
    ax.text(values[0], 0.55, "half an 8-bit step", fontsize=8)
    ax.set_yscale("log")
    positive = [v for v in values if v > 0]
    if positive and min(values) >= 0 and max(values) / min(positive) >= 100:
        if min(values) == 0:
            ax.set_xscale("symlog", linthresh=min(positive))
            ax.set_xlim(left=0, right=max(values) * 1.5)
        else:
            ax.set_xscale("log")
    elif positive and min(values) < 0 and max(abs(v) for v in values) / min(abs(v) for v in values if v) >= 100:
        ax.set_xscale("symlog", linthresh=min(abs(v) for v in values if v))
    ax.set_xlabel(parameter)
    ax.set_ylabel(f"largest error vs the double reference, 8-bit steps ({STABILITY_FLOOR:g}: exact)")
    title = f"Stability: {family}" + ("  (x: NaN, Inf or out of range)" if failed_any else "")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save(fig, out_dir, f"stability_{slug(family)}.png", written)


def plot_stability(path, out_dir):
    _, rows = read_stability(path)
    os.makedirs(out_dir, exist_ok=True)
    written = []
    families = []
    for r in rows:
        if r["family"] not in families:
            families.append(r["family"])
    for family in families:
        at = [r for r in rows if r["family"] == family]
        if not at[0]["parameter"] or len({r["value"] for r in at}) < 2:
            continue
        plot_stability_family(family, at, out_dir, written)
    return written


def main(argv):
    parser = argparse.ArgumentParser(description="Draw the benchmark charts from a results CSV.")
    parser.add_argument("results", help="the CSV the benchmark program wrote")
    parser.add_argument("--out", default=".", help="folder for the PNG files (default: here)")
    parser.add_argument("--scene", help="only this scene (default: every scene in the file)")
    parser.add_argument("--kind", help="only this light kind (default: every kind in the file)")
    parser.add_argument("--error", default="max_abs_error", choices=sorted(ERROR_METRICS),
                        help="the error metric of the speed-against-accuracy charts")
    parser.add_argument("--error-lights", help="draw speed-against-accuracy charts only for these light "
                        "counts, e.g. 1,64,1024 (default: every light count)")
    args = parser.parse_args(argv)
    only_lights = None
    if args.error_lights:
        try:
            only_lights = {int(x) for x in args.error_lights.split(",") if x}
        except ValueError:
            print(f"plot.py: --error-lights wants light counts separated by commas, not '{args.error_lights}'",
                  file=sys.stderr)
            return 2

    if is_frames_file(args.results):
        try:
            written = plot_frames(args.results, args.out)
        except ResultsError as e:
            print(f"plot.py: {e}", file=sys.stderr)
            return 1
        for path in written:
            print(path)
        return 0

    if is_stability_file(args.results):
        try:
            written = plot_stability(args.results, args.out)
        except ResultsError as e:
            print(f"plot.py: {e}", file=sys.stderr)
            return 1
        if not written:
            print(f"plot.py: {args.results}: no case family varies a parameter", file=sys.stderr)
            return 1
        for path in written:
            print(path)
        return 0

    if is_many_lights_file(args.results):
        try:
            written = plot_many_lights(args.results, args.out, args.scene)
        except ResultsError as e:
            print(f"plot.py: {e}", file=sys.stderr)
            return 1
        if not written:
            print(f"plot.py: {args.results}: no many-light rows match the scene asked for", file=sys.stderr)
            return 1
        for path in written:
            print(path)
        return 0

    try:
        header, rows = read_results(args.results)
    except ResultsError as e:
        print(f"plot.py: {e}", file=sys.stderr)
        return 1
    os.makedirs(args.out, exist_ok=True)
    colors = method_colors(rows)
    written = []
    groups = sorted({(r["scene"], r["light_kind"]) for r in rows})
    for scene, kind in groups:
        if (args.scene and scene != args.scene) or (args.kind and kind != args.kind):
            continue
        group = [r for r in rows if r["scene"] == scene and r["light_kind"] == kind]
        sweep = part_rows(group, "sweep")
        plot_throughput(header, sweep, scene, kind, colors, args.out, written)
        plot_error_vs_throughput(sweep, scene, kind, args.error, colors, args.out, written, only_lights)
        plot_frame_time(sweep, scene, kind, colors, args.out, written)
        plot_resolution_scaling(part_rows(group, "resolution"), scene, kind, colors, args.out, written)
        plot_thread_scaling(part_rows(group, "threads"), scene, kind, colors, args.out, written)
    plot_shininess(header, [r for r in rows if (not args.scene or r["scene"] == args.scene) and
                            (not args.kind or r["light_kind"] == args.kind)], args.error, colors, args.out, written)
    if not written:
        print(f"plot.py: {args.results}: no rows match the scene and kind asked for", file=sys.stderr)
        return 1
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
