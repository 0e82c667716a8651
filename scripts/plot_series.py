#!/usr/bin/env python3
"""Plot columns of a CSV against one column, one line per value of an optional group column.

usage: plot_series.py CSV PNG --x COL --y COL[,COL...] [--group COL] [--logy] [--title T]
       [--ylabel L] [--ref COL]   (--ref: a column drawn dashed, e.g. an analytic reference)
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--x", required=True)
    ap.add_argument("--y", required=True)
    ap.add_argument("--group")
    ap.add_argument("--ref")
    ap.add_argument("--logy", action="store_true")
    ap.add_argument("--abs", action="store_true", help="plot absolute values")
    ap.add_argument("--title", default="")
    ap.add_argument("--ylabel", default="")
    a = ap.parse_args()
    with open(a.csv) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print(f"plot_series: {a.csv} has no rows", file=sys.stderr)
        return 1
    groups = {}
    for r in rows:
        groups.setdefault(r[a.group] if a.group else "", []).append(r)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, rs in groups.items():
        x = [float(r[a.x]) for r in rs]
        for col in a.y.split(","):
            y = [float(r[col]) for r in rs]
            if a.abs:
                y = [abs(v) for v in y]
            label = " ".join(s for s in (name, col if "," in a.y else "") if s)
            ax.plot(x, y, label=label or col)
        if a.ref:
            ax.plot(x, [float(r[a.ref]) for r in rs], "k--", lw=1, label=f"{name} {a.ref}".strip())
    if a.logy:
        ax.set_yscale("log")
    ax.set_xlabel(a.x)
    ax.set_ylabel(a.ylabel or a.y)
    ax.set_title(a.title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.png, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
