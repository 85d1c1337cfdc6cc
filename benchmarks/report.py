#!/usr/bin/env python3
"""Google Benchmark JSON -> results.csv, summary.md and a gnuplot script for scaling.png.

usage: report.py OUT_DIR FILE.json...   (standard library only)
"""
import csv
import json
import os
import re
import statistics
import sys
from collections import defaultdict

STAGES = ["snap", "rasterize", "concave", "decompose", "pipeline"]
TARGET_SPEED, TARGET_MEMORY, TARGET_SCALING = 20.0, 10.0, 16.0
TARGET_MAPPING = 0.70  # mapping queries/s as a fraction of the bare Embree closest-point rate
SCALING_LO, SCALING_HI, RATIO_R = 256, 4096, 512
UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def load(paths):
    runs = defaultdict(list)
    errors = {}
    context = {}
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        context = data.get("context", context)
        for b in data["benchmarks"]:
            if b.get("run_type") == "aggregate":
                continue
            parts = b.get("run_name", b["name"]).split("/")
            key = (parts[0], parts[1], parts[2], int(parts[3]))
            if b.get("error_occurred"):
                errors[key] = b.get("error_message", "")
                continue
            runs[key].append(b)
    rows = {}
    for key, bs in runs.items():
        t = statistics.median(b["real_time"] * UNIT[b["time_unit"]] for b in bs)
        first = bs[0]
        rows[key] = {
            "seconds": t,
            "repetitions": len(bs),
            "iterations": first["iterations"],
            **{c: first.get(c, 0) for c in
               ("voxels", "voxels_per_s", "bytes", "maxrss_delta", "planes", "pieces",
                "queries_per_s", "vertices", "skin_vertices")},
        }
    return rows, errors, context


def needs(message):
    m = re.search(r"needs=(\d+)", message)
    return int(m.group(1)) if m else None


def fmt_time(s):
    if s is None:
        return "-"
    return f"{s * 1e3:.3g} ms" if s < 1 else f"{s:.3g} s"


def fmt_bytes(b):
    if b is None:
        return "-"
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if b >= scale:
            return f"{b / scale:.3g} {unit}"
    return f"{b:.0f} B"


def verdict(value, target, higher_is_better=True):
    if value is None:
        return "not measured"
    ok = value >= target if higher_is_better else value <= target
    if ok:
        return "met"
    if higher_is_better:
        return f"MISSED by {target / value:.2f}x ({value:.1f}x < {target:g}x)"
    return f"MISSED by {value / target:.2f}x ({value:.1f} > {target:g})"


def fmt_rate(q):
    return "-" if not q else f"{q / 1e6:.2f} M/s"


def mapping_section(rows, errors):
    """Queries/s of mapPieces vs the bare Embree loop vs the baseline octree, per input and R."""
    order = []
    for k in list(rows) + list(errors):
        if k[0] == "mapping" and k[2] not in order:
            order.append(k[2])
    keys = sorted({(k[2], k[3]) for k in list(rows) + list(errors) if k[0] == "mapping"},
                  key=lambda k: (order.index(k[0]), k[1]))
    if not keys:
        return ["## Mapping", "", "No mapping benchmarks in this run (bench_mapping).", ""]
    lines = [f"## Mapping: point queries per second (target: mapping >= {TARGET_MAPPING:.0%} of "
             "the bare Embree rate)", "",
             "`mapping`: every vertex mapPieces places (skin: Embree closest point, interface: "
             "Embree tet location) over the whole stage's wall time, quads and vertex numbering "
             "included. `Embree`: a bare rtcPointQuery loop with the mapping's closest-point "
             "callback over the same skin points, in the same process (all CPUs, and one). "
             "`octree`: the baseline's octree, one thread, on a strided subset of those points.",
             "",
             "| input | R | vertices | mapping time | mapping | Embree | Embree 1 thread | "
             "octree 1 thread | mapping / Embree | octree / Embree 1 thread | target |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    skipped = set()
    for inp, r in keys:
        m, e, e1, o = (rows.get(("mapping", impl, inp, r))
                       for impl in ("engine", "embree", "embree_1thread", "octree"))
        if m is None and e is None:
            msg = errors.get(("mapping", "engine", inp, r), "")
            if "absent" in msg:
                skipped.add(inp)
                continue
            lines.append(f"| {inp} | {r} | - | - | - | - | - | - | - | - | not measured: "
                         f"{msg or 'no data'} |")
            continue
        q = lambda row: row["queries_per_s"] if row else None
        frac = q(m) / q(e) if q(m) and q(e) else None
        octo = q(o) / q(e1) if q(o) and q(e1) else None
        if frac is None:
            verdict_text = "not measured"
        elif frac >= TARGET_MAPPING:
            verdict_text = "met"
        else:
            verdict_text = (f"MISSED by {(TARGET_MAPPING - frac) * 100:.0f} points "
                            f"({frac:.0%} < {TARGET_MAPPING:.0%})")
        lines.append(f"| {inp} | {r} | {int(m['vertices']) if m else '-'} | "
                     f"{fmt_time(m['seconds'] if m else None)} | {fmt_rate(q(m))} | "
                     f"{fmt_rate(q(e))} | {fmt_rate(q(e1))} | {fmt_rate(q(o))} | "
                     f"{'-' if frac is None else f'{frac:.0%}'} | "
                     f"{'-' if octo is None else f'{octo:.2f}x'} | {verdict_text} |")
    lines.append("")
    if skipped:
        lines += [f"Mapping inputs skipped (data absent): {', '.join(sorted(skipped))}.", ""]
    return lines


def main():
    out_dir, paths = sys.argv[1], sys.argv[2:]
    rows, errors, context = load(paths)
    inputs = []
    for key in list(rows) + list(errors):
        if key[2] not in inputs and key[0] in STAGES:
            inputs.append(key[2])
    resolutions = sorted({k[3] for k in list(rows) + list(errors)})

    with open(os.path.join(out_dir, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["stage", "impl", "input", "R", "seconds", "repetitions", "iterations",
                    "active_voxels", "voxels_per_s", "bytes", "maxrss_delta_bytes", "planes",
                    "pieces", "status", "baseline_bytes_needed", "queries_per_s", "vertices"])
        for key in sorted(set(rows) | set(errors), key=lambda k: (k[2], k[3], STAGES.index(k[0])
                                                                    if k[0] in STAGES else 99, k[1])):
            if key in rows:
                r = rows[key]
                w.writerow([*key, f"{r['seconds']:.6g}", r["repetitions"], r["iterations"],
                            int(r["voxels"]), f"{r['voxels_per_s']:.4g}", int(r["bytes"]),
                            int(r["maxrss_delta"]), int(r["planes"]), int(r["pieces"]), "ok", "",
                            f"{r['queries_per_s']:.4g}" if r["queries_per_s"] else "",
                            int(r["vertices"]) if r["vertices"] else ""])
            else:
                w.writerow([*key, "", "", "", "", "", "", "", "", "", errors[key],
                            needs(errors[key]) or "", "", ""])

    def t(stage, impl, inp, r):
        row = rows.get((stage, impl, inp, r))
        return row["seconds"] if row else None

    def mem(stage, impl, inp, r):
        row = rows.get((stage, impl, inp, r))
        return row["bytes"] if row else None

    def ratio(a, b):
        return a / b if a is not None and b else None

    def rsl(impl, inp, r):  # rasterize + sweep + label
        a, b = t("rasterize", impl, inp, r), t("decompose", impl, inp, r)
        return a + b if a is not None and b is not None else None

    lines = ["# polyfab benchmarks: engine vs dense baseline", ""]
    lines.append(f"Host: {context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs, "
                 f"{context.get('date', '')}. Baseline: {context.get('baseline', 'dense')}; "
                 "engine: TBB on all CPUs (`engine_1thread`: one thread). Times are medians of the "
                 "repetitions; memory is the stage's data structures (engine: OpenVDB grid "
                 "`memoryBytes()` + compressed arrays; baseline: the dense array + BFS queue); "
                 "`maxrss_delta_bytes` in results.csv is the getrusage view.")
    lines.append("")
    missing = sorted({k[2] for k, m in errors.items() if "absent" in m})
    if missing:
        lines += [f"Skipped inputs (data absent): {', '.join(missing)}.", ""]

    if not inputs:  # a mapping-only run (bench_mapping alone)
        lines = ["# polyfab benchmarks: mapping", "",
                 f"Host: {context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs, "
                 f"{context.get('date', '')}. Times are medians of the repetitions.", ""]
        lines += mapping_section(rows, errors)
        with open(os.path.join(out_dir, "summary.md"), "w") as f:
            f.write("\n".join(lines))
        print(f"wrote {out_dir}/results.csv and summary.md (mapping only, no plot)", file=sys.stderr)
        return
    lines += [f"## End to end at R={RATIO_R} (target: >= {TARGET_SPEED:g}x faster, "
              f">= {TARGET_MEMORY:g}x less memory)", "",
              "| input | engine | engine 1 thread | baseline | speed-up | speed-up (1 thread) | "
              "engine memory | baseline memory | memory ratio | time target | memory target |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for inp in inputs:
        e, e1, b = (t("pipeline", i, inp, RATIO_R) for i in ("engine", "engine_1thread", "baseline"))
        me, mb = mem("pipeline", "engine", inp, RATIO_R), mem("pipeline", "baseline", inp, RATIO_R)
        s, s1, m = ratio(b, e), ratio(b, e1), ratio(mb, me)
        lines.append(f"| {inp} | {fmt_time(e)} | {fmt_time(e1)} | {fmt_time(b)} | "
                     f"{'-' if s is None else f'{s:.1f}x'} | {'-' if s1 is None else f'{s1:.1f}x'} | "
                     f"{fmt_bytes(me)} | {fmt_bytes(mb)} | {'-' if m is None else f'{m:.1f}x'} | "
                     f"{verdict(s, TARGET_SPEED)} | {verdict(m, TARGET_MEMORY)} |")
    lines.append("")

    lines += [f"## Scaling: time(R={SCALING_HI}) / time(R={SCALING_LO}), engine "
              f"(target for rasterize + sweep + label: <= {TARGET_SCALING:g}; volume-bound would be "
              f"{(SCALING_HI // SCALING_LO) ** 3}, surface-bound {(SCALING_HI // SCALING_LO) ** 2})", "",
              "| input | rasterize | concave | decompose | rasterize + decompose | pipeline | target |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for inp in inputs:
        cells = []
        for stage in ("rasterize", "concave", "decompose"):
            q = ratio(t(stage, "engine", inp, SCALING_HI), t(stage, "engine", inp, SCALING_LO))
            cells.append("-" if q is None else f"{q:.1f}")
        q = ratio(rsl("engine", inp, SCALING_HI), rsl("engine", inp, SCALING_LO))
        p = ratio(t("pipeline", "engine", inp, SCALING_HI), t("pipeline", "engine", inp, SCALING_LO))
        lines.append(f"| {inp} | {' | '.join(cells)} | {'-' if q is None else f'{q:.1f}'} | "
                     f"{'-' if p is None else f'{p:.1f}'} | "
                     f"{verdict(q, TARGET_SCALING, higher_is_better=False)} |")
    lines.append("")

    lines += [f"## Per stage at R={RATIO_R}: baseline time / engine time (memory ratio)", "",
              "| input | " + " | ".join(STAGES[1:]) + " |", "| --- " * len(STAGES) + "|"]
    for inp in inputs:
        cells = []
        for stage in STAGES[1:]:
            s = ratio(t(stage, "baseline", inp, RATIO_R), t(stage, "engine", inp, RATIO_R))
            m = ratio(mem(stage, "baseline", inp, RATIO_R), mem(stage, "engine", inp, RATIO_R))
            cells.append("-" if s is None else f"{s:.1f}x ({'-' if m is None else f'{m:.1f}x'})")
        lines.append(f"| {inp} | " + " | ".join(cells) + " |")
    lines.append("")

    lines += ["## Engine time per stage and resolution", "",
              "| input | stage | " + " | ".join(f"R={r}" for r in resolutions) + " |",
              "| --- | --- |" + " --- |" * len(resolutions)]
    for inp in inputs:
        for stage in STAGES:
            lines.append(f"| {inp} | {stage} | " +
                         " | ".join(fmt_time(t(stage, "engine", inp, r)) for r in resolutions) + " |")
    lines.append("")

    refused = sorted({(k[2], k[3]): m for k, m in errors.items() if "baseline not run" in m}.items())
    if refused:
        lines += ["## Baseline not run (memory need of its dense array reported instead)", "",
                  "| input | R | needs | why |", "| --- | --- | --- | --- |"]
        for (inp, r), m in refused:
            why = "over the 8 GiB budget" if "budget;" in m and "time budget" not in m else \
                "time budget (BASELINE_MAX_R)"
            lines.append(f"| {inp} | {r} | {fmt_bytes(needs(m))} | {why} |")
        lines.append("")
    lines += mapping_section(rows, errors)
    with open(os.path.join(out_dir, "summary.md"), "w") as f:
        f.write("\n".join(lines))

    # Plot data: per (stage, impl) over R for the first input with data, time and memory.
    plot_input = next((i for i in ("bunny", *inputs) if any(k[2] == i for k in rows)), None)
    series = []
    if plot_input:
        for stage in STAGES[1:]:
            for impl in ("engine", "baseline"):
                pts = [(r, rows[(stage, impl, plot_input, r)]) for r in resolutions
                       if (stage, impl, plot_input, r) in rows]
                if not pts:
                    continue
                name = f"{stage}_{impl}"
                with open(os.path.join(out_dir, f"plot_{name}.dat"), "w") as f:
                    for r, row in pts:
                        f.write(f"{r} {row['seconds']} {max(row['bytes'], 1)}\n")
                series.append((name, stage, impl))
    colors = {"rasterize": "#1f77b4", "concave": "#2ca02c", "decompose": "#d62728",
              "pipeline": "#000000"}
    with open(os.path.join(out_dir, "plot.gp"), "w") as f:
        f.write(f"""set terminal pngcairo size 1400,600 font ',10'
set output '{os.path.join(out_dir, 'scaling.png')}'
set multiplot layout 1,2 title 'polyfab scaling on {plot_input}: engine (solid) vs dense baseline (dashed)'
set logscale xy
set xlabel 'lattice resolution R (cells along the longest side)'
set xtics (64,128,256,512,1024,2048,4096)
set grid
set key top left
""")
        for col, label in ((2, "time (s)"), (3, "memory (bytes)")):
            f.write(f"set ylabel '{label}'\n")
            if not series:
                f.write("plot 1/0 title 'no data'\n")
                continue
            plots = []
            for name, stage, impl in series:
                dash = 1 if impl == "engine" else 2
                plots.append(f"'{os.path.join(out_dir, 'plot_' + name + '.dat')}' using 1:{col} "
                             f"with linespoints dt {dash} lw 2 lc rgb '{colors[stage]}' "
                             f"title '{stage} {impl}'")
            f.write("plot " + ", \\\n     ".join(plots) + "\n")
        f.write("unset multiplot\n")
    print(f"wrote {out_dir}/results.csv and summary.md", file=sys.stderr)


if __name__ == "__main__":
    main()
