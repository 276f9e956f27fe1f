#!/usr/bin/env python3
"""Mesh size against Triangle 1.6: every shared asset at every switch string of the reference file.

For each row of bench/triangle_reference.csv (a copy of ../shared/data/triangle_reference.csv, see
bench/TRIANGLE_REFERENCE.md) (asset, switches, Triangle's triangle count with and without
its off-centres) this runs `gdmr SWITCHES --check --stats` on assets/ASSET.poly with a time limit and records our
triangle count, the ratio to Triangle's, the smallest angle our checker measured (exempt triangles at small input
angles left out, as the reference does), the number of parallel iterations and the refinement time, then writes a
CSV and a markdown table (docs/BENCHMARKS.md quotes it).

  bench/vs_triangle.py [--gdmr build/src/cli/gdmr] [--backend cpu] [--timeout 60] [--extra "--circumcentres"]
                       [--only lake_superior,africa] [--csv out.csv] [--md out.md] [--jobs 1]

A run that stops without meeting the bounds (exit 6: the non-convergence stop, a cap) or that runs past the time
limit is reported as such; Triangle's `no_termination_Ns` rows are reported the same way.
"""
import argparse
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def reference_rows(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    return list(csv.DictReader(lines))


def run_one(args, row):
    asset, switches = row["asset"], row["switches"]
    poly = os.path.join(ROOT, "assets", asset + ".poly")
    with tempfile.TemporaryDirectory() as tmp:
        stats = os.path.join(tmp, "s.json")
        cmd = [args.gdmr, switches, "-Q", "-NEP", "--check", "--backend", args.backend, "--stats", stats,
               "--output", os.path.join(tmp, "m")] + args.extra.split() + [poly]
        start = time.monotonic()
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout)
        except subprocess.TimeoutExpired:
            return dict(row, ours="timeout_%ds" % args.timeout, status="timeout")
        wall = time.monotonic() - start
        out = dict(row, wall_s="%.3f" % wall, exit=p.returncode)
        if p.returncode not in (0, 6) or not os.path.exists(stats):
            out.update(ours="error", status="exit %d: %s" % (p.returncode, p.stderr.strip()[-200:]))
            return out
        with open(stats) as f:
            s = json.load(f)
    out["ours"] = s["counts"]["triangles"]
    out["exempt"] = s["counts"]["exempt_triangles"]
    out["iterations"] = s["iterations"]
    out["min_angle"] = "%.2f" % s["quality"]["min_angle_deg"] if s["quality"]["min_angle_deg"] is not None else ""
    out["refine_s"] = "%.4f" % s["seconds"]["refine"]
    c = s.get("coarsen", {})
    # Refinement's own count before the coarsening removed the points the bounds did not need (docs/CLI.md).
    out["refined"] = c["triangles_before"] if c.get("ran") else out["ours"]
    out["coarsen_s"] = "%.4f" % c["seconds"] if c.get("ran") else ""
    out["status"] = "ok" if p.returncode == 0 else "stopped: " + s.get("stop_message", "")[:80]
    return out


def ratio(ours, theirs):
    try:
        return "%.3f" % (float(ours) / float(theirs))
    except (TypeError, ValueError):
        return ""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gdmr", default=os.path.join(ROOT, "build", "src", "cli", "gdmr"))
    ap.add_argument("--backend", default="cpu")
    ap.add_argument("--reference", default=os.path.join(ROOT, "bench", "triangle_reference.csv"))
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--extra", default="")
    ap.add_argument("--only", default="")
    ap.add_argument("--switches", default="", help="comma-separated switch strings to keep (default: all)")
    ap.add_argument("--csv", default="")
    ap.add_argument("--md", default="")
    ap.add_argument("--jobs", type=int, default=1)
    args = ap.parse_args()
    rows = reference_rows(args.reference)
    if args.only:
        keep = set(args.only.split(","))
        rows = [r for r in rows if r["asset"] in keep]
    if args.switches:
        keep = set(args.switches.split(","))
        rows = [r for r in rows if r["switches"] in keep]
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as ex:
        results = list(ex.map(lambda r: run_one(args, r), rows))
    cols = ["asset", "switches", "ours", "triangle_1.6_triangles", "ratio", "min_angle", "triangle_1.6_min_angle_deg",
            "exempt", "iterations", "refine_s", "status", "triangle_1.6_without_offcentres_triangles", "refined",
            "coarsen_s"]
    for r in results:
        r["ratio"] = ratio(r.get("ours"), r.get("triangle_1.6_triangles"))
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, cols, extrasaction="ignore")
            w.writeheader()
            w.writerows(results)
    lines = ["| asset | switches | gdmr triangles | Triangle 1.6 | ratio | refined (before coarsening) | gdmr min angle (exempt) | iterations | refine s | coarsen s | status |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in results:
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["asset"], r["switches"], r.get("ours", ""), r["triangle_1.6_triangles"], r["ratio"], r.get("refined", ""),
            r.get("min_angle", "") + (" (%s)" % r["exempt"] if r.get("exempt") else ""), r.get("iterations", ""),
            r.get("refine_s", ""), r.get("coarsen_s", ""), r.get("status", "")))
    text = "\n".join(lines) + "\n"
    if args.md:
        with open(args.md, "w") as f:
            f.write(text)
    sys.stdout.write(text)
    worse = [r for r in results if r["ratio"] and float(r["ratio"]) > 1.0]
    print("rows: %d, ratio > 1: %d, not finished: %d" % (
        len(results), len(worse), sum(1 for r in results if r.get("status") != "ok")), file=sys.stderr)


if __name__ == "__main__":
    main()
