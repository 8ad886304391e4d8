#!/usr/bin/env python3
"""Plots a frame's solver step (10 substeps x 8 iterations) against the face
count, for every backend in the given tearcloth_bench JSON files, with the
paper's frame times (ALGORITHM.md, Table 2) beside them. Needs matplotlib
(pip install matplotlib); the build and the tests do not.

    scripts/plot_performance.py docs/data/bench_cpu_2threads_a8fdb3e.json \
        docs/data/bench_cuda_h100_95ecec8.json --out docs/images/step_time_vs_faces.png \
        --note "CPU: the 2-core development machine, tree a8fdb3e; GPU: H100, tree 95ecec8"
"""
import argparse
import json
import sys

# The paper's scene 16 (faces, ms a frame): GTX 1080 Ti and its CPU version.
PAPER_GPU = [(2822, 4.3), (9022, 9.1), (38298, 9.1)]
PAPER_CPU = [(2822, 3100.0), (9022, 9400.0), (38298, 17500.0)]


def series(path):
    """(label, [(faces, step ms)] of the sweep, [(faces, step ms)] of scene 16) per backend."""
    with open(path) as f:
        data = json.load(f)
    out = []
    for backend, run in data.items():
        sweep, scene16 = [], []
        for r in run.get("results", []):
            step = r.get("step", {}).get("median_ms")
            if step is None:
                continue
            if r.get("scene") == "sweep":
                sweep.append((r["faces"], step))
            elif str(r.get("scene", "")).startswith("16"):
                scene16.append((r["faces"], step))
        out.append((f"{backend}: {run.get('device', backend)}", sorted(sweep), sorted(scene16)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("json", nargs="+", help="tearcloth_bench --json outputs")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--note", default="", help="a second title line (the trees and machines measured)")
    args = ap.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot_performance.py needs matplotlib: pip install matplotlib")
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for path in args.json:
        for label, sweep, scene16 in series(path):
            if sweep:
                line, = ax.plot(*zip(*sweep), marker="o", label=f"{label}, square grids")
                color = line.get_color()
            else:
                color = None
            if scene16:
                ax.plot(*zip(*scene16), marker="s", linestyle="none", color=color,
                        label=f"{label}, scene 16 meshes")
    ax.plot(*zip(*PAPER_GPU), marker="^", linestyle="--", color="gray", label="paper, GTX 1080 Ti (frame)")
    ax.plot(*zip(*PAPER_CPU), marker="v", linestyle=":", color="gray", label="paper, CPU (frame)")
    ax.axhline(16.7, color="k", linewidth=0.6)
    ax.text(0.98, 16.7, "60 fps ", fontsize=8, ha="right", va="bottom", transform=ax.get_yaxis_transform())
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("faces")
    ax.set_ylabel("ms a frame (solver step, 10 x 8 iterations)")
    ax.set_title("tearcloth: a frame's step against the face count" + ("\n" + args.note if args.note else ""),
                 fontsize=10)
    ax.grid(True, which="both", linewidth=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
