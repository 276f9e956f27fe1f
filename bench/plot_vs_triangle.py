#!/usr/bin/python3
"""Plots bench/vs_triangle.py's CSV: gdmr's triangle count over Triangle 1.6's, per asset, against the -q bound
(runs without an area bound), one line per asset (solid: the mesh written, after the coarsening; dashed: refinement's
own count before it, where the CSV has it); runs that did not finish are marked at the top.

  bench/plot_vs_triangle.py bench/results/vs_triangle_cpu.csv docs/img/vs_triangle.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    src, dst = sys.argv[1], sys.argv[2]
    rows = [r for r in csv.DictReader(open(src)) if "a" not in r["switches"][2:]]
    fig, ax = plt.subplots(figsize=(8, 4.8))
    assets = sorted({r["asset"] for r in rows})
    top = 2.0
    for a in assets:
        pts = [(float(r["switches"][3:]), r) for r in rows if r["asset"] == a]
        pts.sort(key=lambda p: p[0])
        ok = [(q, r) for q, r in pts if r["ratio"] and r["status"] == "ok"]
        xs = [q for q, r in ok]
        ys = [min(float(r["ratio"]), top) for q, r in ok]
        line, = ax.plot(xs, ys, marker="o", ms=3, label=a)
        refined = [(q, r) for q, r in ok if r.get("refined") and r["refined"] != r["ours"]]
        if refined:
            ax.plot([q for q, r in refined],
                    [min(float(r["refined"]) / float(r["triangle_1.6_triangles"]), top) for q, r in refined],
                    ls="--", lw=0.7, color=line.get_color())
        dnf = [q for q, r in pts if r["status"] != "ok" and not r["triangle_1.6_triangles"].startswith("no_")]
        ax.plot(dnf, [top] * len(dnf), "x", color=line.get_color(), ms=8)
    ax.axhline(1.0, color="black", lw=0.8)
    ax.set_xlabel("-q bound (degrees), no area bound")
    ax.set_ylabel("gdmr triangles / Triangle 1.6 triangles")
    ax.set_ylim(0, top + 0.3)
    ax.set_title("Mesh size against Triangle 1.6 (dashed: before coarsening; x: gdmr stopped, Triangle finished; "
                 "capped at %g)" % top, fontsize=9)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    main()
