#!/usr/bin/python3
"""Draws docs/img/*.png from bench/results/ (written by bench/run_benchmarks.sh).

Run with Debian's interpreter, which has python3-matplotlib (scripts/install-bench-deps.sh):
    /usr/bin/python3 bench/plot.py [--results bench/results] [--out docs/img]

Figures:
    vs_cgal.png          CPU seconds and triangles per CPU second, gdmr serial vs CGAL, per configuration
    iterations.png       gdmr's per-iteration candidates / winners / phase times for the 1M-triangle q30 run
    paper_table.png      final triangles and serial time per domain, ours next to the paper's Tables 1 and 2
    paper_fig1.png       the six refined meshes (paper stop, shells on) laid out like the paper's Fig. 1;
                         paper_fig1_q30.png the same at -q30
    backends_<card>_run<k>.png  end-to-end seconds against triangles per backend, and where the GPU runs' time
                         goes, one figure per bench/results/backends_<card>_run<k>.csv (device runs of bench_backends)
    scale_<card>_run<k>.png  the scale series (scripts/device-scale-run.sh): end-to-end seconds against triangles
                         (log-log), triangles per second and device bytes per triangle against triangles, one line per
                         backend/MIS mode and domain, from bench/results/scale_<card>_run<k>.csv
    mesh_<domain>_<stop>.png  the refined meshes (shells on), recompressed from bench's uncompressed PNGs

One scale CSV straight from a device run, nothing else redrawn:
    /usr/bin/python3 bench/plot.py --scale out/device/scale.csv --out /tmp/plots   # -> /tmp/plots/scale.png
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def short_label(label):
    """'q30 1M, CGAL edge matched to count' -> 'q30 1M\nequal count' (tick labels must stay narrow)."""
    head = label.split(", ")[0]
    return head + ("\nequal count" if "matched" in label else "\nequilateral edge")


def plot_vs_cgal(rows, out):
    if not rows:
        return
    labels = [short_label(r["label"]) for r in rows]
    x = list(range(len(rows)))
    w = 0.38
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(14, 5.4))
    # Bars: median CPU seconds over the repeats; black ticks: the fastest repeat.
    g_med = [float(r["gdmr_cpu_s"]) for r in rows]
    c_med = [float(r["cgal_cpu_s"]) for r in rows]
    ax1.bar([i - w / 2 for i in x], g_med, w, color="#3182bd", label="gdmr serial: read+validate+triangulate+refine")
    ax1.bar([i + w / 2 for i in x], c_med, w, color="#e6550d", label="CGAL 5.5: insert constraints + Delaunay_mesher_2")
    ax1.plot([i - w / 2 for i in x], [float(r["gdmr_cpu_min_s"]) for r in rows], "_", color="black", ms=14)
    ax1.plot([i + w / 2 for i in x], [float(r["cgal_cpu_min_s"]) for r in rows], "_", color="black", ms=14,
             label="fastest repeat")
    for i, r in enumerate(rows):
        ax1.text(i, max(g_med[i], c_med[i]), "x%.2f" % float(r["time_ratio"]), ha="center", va="bottom", fontsize=7)
    ax1.set_xticks(x)
    ax1.set_xticklabels(labels, fontsize=7, rotation=25, ha="right")
    ax1.set_ylabel("CPU seconds (one thread), median of %s" % rows[0]["repeat"])
    ax1.set_title("End to end, Lake Superior (label: time gdmr / CGAL)")
    ax1.legend(fontsize=8)
    g_tps = [float(r["gdmr_tri_per_cpu_s"]) * 1e-6 for r in rows]
    c_tps = [float(r["cgal_tri_per_cpu_s"]) * 1e-6 for r in rows]
    ax2.bar([i - w / 2 for i in x], g_tps, w, color="#3182bd", label="gdmr serial")
    ax2.bar([i + w / 2 for i in x], c_tps, w, color="#e6550d", label="CGAL 5.5")
    for i, r in enumerate(rows):
        ax2.text(i - w / 2, g_tps[i], "%.0fk" % (int(r["gdmr_triangles"]) / 1e3), ha="center", va="bottom", fontsize=6)
        ax2.text(i + w / 2, c_tps[i], "%.0fk" % (int(r["cgal_triangles"]) / 1e3), ha="center", va="bottom", fontsize=6)
    ax2.set_xticks(x)
    ax2.set_xticklabels(labels, fontsize=7, rotation=25, ha="right")
    ax2.set_ylabel("million triangles per CPU second")
    ax2.set_title("Throughput (bar labels: triangles produced)")
    ax2.legend(fontsize=8)
    fig.suptitle(rows[0]["machine"], fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "vs_cgal.png"), dpi=110)
    plt.close(fig)


def plot_iterations(rows, out):
    if not rows:
        return
    it = [int(r["iteration"]) for r in rows]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 4.6))
    ax1.semilogy(it, [max(1, int(r["candidates"])) for r in rows], "o-", ms=3, label="candidates")
    ax1.semilogy(it, [max(1, int(r["winners"])) for r in rows], "s-", ms=3, label="winners (independent set)")
    ax1.semilogy(it, [int(r["triangles"]) for r in rows], "-", color="grey", label="triangles")
    seg = [i for i, r in zip(it, rows) if r["segment_phase"] == "1"]
    if seg:
        ax1.plot(seg, [1.2] * len(seg), "|", color="black", ms=10, label="segment-split iteration")
    ax1.set_xlabel("iteration")
    ax1.set_title("Work per iteration: " + rows[0]["label"])
    ax1.legend(fontsize=8)
    bottom = [0.0] * len(rows)
    for key, colour in (("seconds_classify", "#3182bd"), ("seconds_select", "#756bb1"),
                        ("seconds_insert", "#31a354"), ("seconds_flip", "#e6550d")):
        vals = [1e3 * float(r[key]) for r in rows]
        ax2.bar(it, vals, bottom=bottom, color=colour, label=key.replace("seconds_", ""))
        bottom = [b + v for b, v in zip(bottom, vals)]
    ax2.set_xlabel("iteration")
    ax2.set_ylabel("wall ms (serial backend)")
    ax2.set_title("Time per iteration and pass")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "iterations.png"), dpi=110)
    plt.close(fig)


def serial_rows(rows):
    """bench_paper_table's rows of the serial backend (files written before --backends existed have only those)."""
    return [r for r in rows if r.get("backend", "cpu") in ("cpu", "")]


# The paper's Fig. 1, panel by panel: (row, column) -> domain file, top left to bottom right.
FIG1_LAYOUT = [["plate_with_hole", "airfoil"], ["guitar", "key"], ["africa_coarse", "lake_superior_coarse"]]


def compose_fig1(rows, meshes_dir, out, stop):
    """The six refined meshes (shells on) in the paper's Fig. 1 layout, from bench_paper_table's per-domain PNGs."""
    if not os.path.isdir(meshes_dir):
        return
    from PIL import Image

    by_file = {r["file"]: r for r in serial_rows(rows) if r["stop"] == stop and r["shells"] == "1"}
    fig, axes = plt.subplots(3, 2, figsize=(12, 11.5))
    for i, line in enumerate(FIG1_LAYOUT):
        for j, name in enumerate(line):
            ax = axes[i][j]
            ax.axis("off")
            path = os.path.join(meshes_dir, "%s_%s_shells.png" % (name, stop))
            if not os.path.exists(path):
                continue
            ax.imshow(Image.open(path).convert("RGB"), interpolation="antialiased")
            r = by_file.get(name)
            title = r["domain"] if r else name
            if r:
                title += " (%s triangles, min angle %.1f°, mean quality %.3f)" % (
                    r["final_triangles"], float(r["min_angle"]), float(r["final_mean_quality"]))
            ax.set_title(title, fontsize=9)
    criterion = {"paper": "the paper's stop (no angle below 20.7°, or mean quality ≥ 0.8)", "q30": "-q30"}.get(stop, stop)
    fig.suptitle("gdmr, concentric shells on, %s; colour = smallest angle (0-60°)" % criterion, fontsize=11)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "paper_fig1%s.png" % ("" if stop == "paper" else "_" + stop)), dpi=100)
    plt.close(fig)


def plot_paper_table(rows, out):
    if not rows:
        return
    domains = []
    for r in rows:
        if r["domain"] not in domains:
            domains.append(r["domain"])

    rows = serial_rows(rows)

    # The process's CPU time where the CSV has it (a shared machine), else wall time (older files).
    serial_key = "refine_cpu_ms_median" if rows and rows[0].get("refine_cpu_ms_median") else "refine_ms_median"

    def pick(stop, shells, key):
        got = {r["domain"]: r for r in rows if r["stop"] == stop and r["shells"] == shells}
        return [float(got[d][key]) for d in domains]

    x = range(len(domains))
    w = 0.2
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 4.8))
    series = [
        ("paper, shells off (Table 1)", pick("paper", "0", "paper_final_triangles"), "#bdbdbd"),
        ("paper, shells on (Table 2)", pick("paper", "1", "paper_final_triangles"), "#636363"),
        ("gdmr, paper stop, shells off", pick("paper", "0", "final_triangles"), "#9ecae1"),
        ("gdmr, paper stop, shells on", pick("paper", "1", "final_triangles"), "#3182bd"),
    ]
    for k, (name, vals, colour) in enumerate(series):
        ax1.bar([i + (k - 1.5) * w for i in x], vals, w, color=colour, label=name)
    ax1.set_yscale("log")
    ax1.set_xticks(list(x))
    ax1.set_xticklabels(domains, fontsize=8)
    ax1.set_ylabel("final triangles")
    ax1.legend(fontsize=7)
    ax1.set_title("Final mesh size")
    series = [
        ("paper serial, shells off", pick("paper", "0", "paper_serial_ms"), "#bdbdbd"),
        ("paper serial, shells on", pick("paper", "1", "paper_serial_ms"), "#636363"),
        ("gdmr serial, shells off", pick("paper", "0", serial_key), "#9ecae1"),
        ("gdmr serial, shells on", pick("paper", "1", serial_key), "#3182bd"),
    ]
    for k, (name, vals, colour) in enumerate(series):
        ax2.bar([i + (k - 1.5) * w for i in x], vals, w, color=colour, label=name)
    ax2.set_yscale("log")
    ax2.set_xticks(list(x))
    ax2.set_xticklabels(domains, fontsize=8)
    ax2.set_ylabel("refinement time, ms (log)")
    ax2.legend(fontsize=7)
    ax2.set_title("Serial time (other machine, other shapes: see PAPER.md)", fontsize=10)
    fig.suptitle(rows[0]["machine"], fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "paper_table.png"), dpi=110)
    plt.close(fig)


# bench_backends' row names: backend, then the MIS mode ("" host, "/device-mis" the resident loop, "/device-passes").
BACKEND_STYLES = (("cpu", "o-"), ("cgal", "s--"), ("vulkan", "^-"), ("cuda", "v-"),
                  ("cpu/device-mis", "o:"), ("vulkan/device-mis", "^:"), ("cuda/device-mis", "v:"),
                  ("cpu/device-passes", "o-."), ("vulkan/device-passes", "^-."), ("cuda/device-passes", "v-."))
BACKEND_COLOURS = {"cpu": "#636363", "cgal": "#e6550d", "vulkan": "#3182bd", "cuda": "#31a354"}
# The scale figure: one colour per backend and mode (darker: the resident loop, lighter: device MIS pass by pass).
MODE_COLOURS = {"vulkan": "#3182bd", "vulkan/device-mis": "#08519c", "vulkan/device-passes": "#6baed6",
                "cuda": "#31a354", "cuda/device-mis": "#006d2c", "cuda/device-passes": "#74c476",
                "cpu": "#636363", "cpu/device-mis": "#252525", "cpu/device-passes": "#969696",
                # a baseline build's rows in the same run (bench/results/scale_*_run14.csv: backend + " baseline")
                "vulkan/device-mis baseline": "#9ecae1", "cuda/device-mis baseline": "#a1d99b"}


def short_backend(name):
    """Bar labels: 'vulkan/device-mis' on two lines, 'vulkan' over 'dev-MIS'."""
    return name.replace("/device-mis", "\ndev-MIS").replace("/device-passes", "\ndev-passes")


def gpu_card(rows, fallback):
    """The device name of the first GPU row (the serial and CGAL rows say '1 CPU core')."""
    for r in rows:
        if r["backend"].split("/")[0] in ("vulkan", "cuda"):
            return r["device"]
    return fallback


def plot_backends(results, out):
    """One figure per device run: time against size per backend (log-log), and the phases of each GPU run."""
    for name in sorted(os.listdir(results)):
        if not (name.startswith("backends_") and name.endswith(".csv")) or "lavapipe" in name:
            continue
        rows = [r for r in read_csv(os.path.join(results, name)) if r["backend"] != "cgal" or r["triangles"] != "0"]
        if not rows:
            continue
        card = gpu_card(rows, name)
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(15, 5), gridspec_kw={"width_ratios": [1, 1.6]})
        for backend, style in BACKEND_STYLES:
            pts = sorted((int(r["triangles"]), float(r["seconds"])) for r in rows if r["backend"] == backend)
            if pts:
                ax.plot([p[0] / 1e6 for p in pts], [p[1] for p in pts], style, label=backend,
                        color=BACKEND_COLOURS[backend.split("/")[0]])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("triangles (millions)")
        ax.set_ylabel("end to end (s)")
        ax.set_title("Lake Superior -q30, " + card)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        gpu = [r for r in rows if r["backend"].split("/")[0] in ("vulkan", "cuda")]
        labels = ["%s\n%.1fM" % (short_backend(r["backend"]), int(r["triangles"]) / 1e6) for r in gpu]
        bottom = [0.0] * len(gpu)
        # The resident loop's iterations are timed as one (its phases run in one submit): column "resident", newer files.
        phases = ("classify", "select", "insert", "flip") + (("resident",) if gpu and "resident" in gpu[0] else ())
        for phase in phases:
            vals = [float(r[phase] or 0) for r in gpu]
            bx.bar(labels, vals, bottom=bottom,
                   label={"select": "select (MIS)", "resident": "resident loop (whole iterations)"}.get(phase, phase))
            bottom = [b + v for b, v in zip(bottom, vals)]
        rest = [float(r["seconds"]) - b for r, b in zip(gpu, bottom)]
        bx.bar(labels, rest, bottom=bottom, color="lightgrey", label="read, triangulate, upload, fetch")
        bx.tick_params(axis="x", labelsize=6)
        bx.set_ylabel("seconds")
        bx.set_title("where the GPU runs' time goes")
        bx.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, name[: -len(".csv")] + ".png"), dpi=110)
        plt.close(fig)


DOMAIN_NAMES = {"lake_superior": "Lake Superior", "square_holes": "square with 50 holes"}
DOMAIN_MARKERS = ["o", "s", "D", "^"]


def domain_of(row):
    base = os.path.basename(row["input"])
    base = base[: -len(".poly")] if base.endswith(".poly") else base
    return DOMAIN_NAMES.get(base, base)


def plot_scale(path, png):
    """Time, triangles/s and device bytes per triangle against mesh size, one line per backend/mode and domain."""
    rows = [r for r in read_csv(path) if r["backend"] != "cgal" and int(r["triangles"] or 0) > 0]
    # A device call's rows (bench/results/scale_*_runN.csv): `run_step` names the step. The baseline build's steps
    # (NAME_base, base) are drawn as their own series; repeats (NAME_again, new_again) and environment variants
    # (NAME_GDMR_..., v_...) are not drawn: they would zigzag the curves they share a backend with.
    drawn = []
    for r in rows:
        step = r.get("run_step", "").split(":")[-1]
        if "again" in step or "GDMR_" in step or step.startswith("v_"):
            continue
        if (step == "base" or step.endswith("_base")) and not r["backend"].endswith(" baseline"):
            r = dict(r, backend=r["backend"] + " baseline")
        drawn.append(r)
    rows = drawn
    if not rows:
        return
    domains = []
    for r in rows:
        if domain_of(r) not in domains:
            domains.append(domain_of(r))
    series = {}  # (backend, domain) -> [(triangles, seconds, tri/s, bytes/tri, check failed)]
    for r in rows:
        tri, sec = int(r["triangles"]), float(r["seconds"])
        tps = float(r["tri_per_s"]) if r.get("tri_per_s") else tri / sec
        # The peak where the row has it (bench_backends since H100 run 5), else what was held at the end.
        key = "peak_device_bytes_per_triangle" if r.get("peak_device_bytes_per_triangle") else "device_bytes_per_triangle"
        bpt = float(r[key]) if r.get(key) else 0.0
        series.setdefault((r["backend"], domain_of(r)), []).append((tri, sec, tps, bpt, "FAILED" in r["status"]))
    fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(18, 5.4))
    for (backend, domain), pts in sorted(series.items()):
        pts.sort()
        colour = MODE_COLOURS.get(backend, "black")
        k = domains.index(domain)
        line = ("-", "--", "-.", ":")[k % 4]  # line and marker: the domain
        marker = DOMAIN_MARKERS[k % len(DOMAIN_MARKERS)]
        kw = dict(color=colour, linestyle=line, marker=marker, ms=5, label="%s, %s" % (backend, domain))
        x = [p[0] for p in pts]
        ax.plot(x, [p[1] for p in pts], **kw)
        bx.plot(x, [p[2] / 1e6 for p in pts], **kw)
        if any(p[3] > 0 for p in pts):
            cx.plot([p[0] for p in pts if p[3] > 0], [p[3] for p in pts if p[3] > 0], **kw)
        bad = [p for p in pts if p[4]]
        if bad:
            ax.plot([p[0] for p in bad], [p[1] for p in bad], "x", color="red", ms=12, mew=2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylabel("end to end (s): read, triangulate, refine, mesh in host memory")
    ax.set_title("Time against size (red x: checker failed)")
    bx.set_xscale("log")
    bx.set_ylabel("million triangles per second, end to end")
    bx.set_title("Throughput")
    cx.set_xscale("log")
    cx.set_ylabel("device bytes per triangle (peak; older rows: held at the end)")
    cx.set_title("Device memory")
    for a in (ax, bx, cx):
        a.set_xlabel("triangles")
        a.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.suptitle("-q%s scale series, %s (%s)" % (rows[0]["angle"], gpu_card(rows, "serial only"), rows[0]["machine"]),
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def plot_scales(results, out):
    for name in sorted(os.listdir(results)):
        if name.startswith("scale") and name.endswith(".csv"):
            plot_scale(os.path.join(results, name), os.path.join(out, name[: -len(".csv")] + ".png"))


def recompress_meshes(meshes_dir, out):
    """bench_paper_table writes stored (uncompressed) PNGs; keep deflated copies of the shells-on ones."""
    if not os.path.isdir(meshes_dir):
        return
    from PIL import Image

    for name in sorted(os.listdir(meshes_dir)):
        if not name.endswith("_shells.png"):
            continue
        target = "mesh_" + name[: -len("_shells.png")] + ".png"
        Image.open(os.path.join(meshes_dir, name)).save(os.path.join(out, target), optimize=True)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default=os.path.join(here, "results"))
    ap.add_argument("--out", default=os.path.join(here, "..", "docs", "img"))
    ap.add_argument("--scale", action="append", default=[],
                    help="only draw this scale CSV (bench_backends rows) into OUT/<its name>.png; repeatable")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.scale:
        for path in a.scale:
            png = os.path.join(a.out, os.path.splitext(os.path.basename(path))[0] + ".png")
            plot_scale(path, png)
            print("wrote", os.path.abspath(png))
        return
    plot_vs_cgal(read_csv(os.path.join(a.results, "vs_cgal.csv")), a.out)
    plot_iterations(read_csv(os.path.join(a.results, "iterations.csv")), a.out)
    paper_rows = read_csv(os.path.join(a.results, "paper_table.csv"))
    plot_paper_table(paper_rows, a.out)
    for stop in ("paper", "q30"):
        compose_fig1(paper_rows, os.path.join(a.results, "meshes"), a.out, stop)
    plot_backends(a.results, a.out)
    plot_scales(a.results, a.out)
    recompress_meshes(os.path.join(a.results, "meshes"), a.out)
    print("plots written to", os.path.abspath(a.out))


if __name__ == "__main__":
    main()
