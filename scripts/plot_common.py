"""Shared look of granula's figures."""
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({"figure.dpi": 150, "font.size": 9, "axes.grid": True, "grid.alpha": 0.3})


def read_csv(path):
    """Columns of a CSV file as a dict of lists (numbers where they parse)."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {k: [] for k in (rows[0].keys() if rows else [])}
    for row in rows:
        for k, v in row.items():
            try:
                cols[k].append(float(v))
            except (TypeError, ValueError):
                cols[k].append(v)
    return cols


def tick_label(v):
    """A study's axis value as a fraction of its reference where it is one (1/10, 1/3, 1, 3),
    else to three digits (values given to a few digits: 2.3567e-3 of 7.07e-3 is 1/3)."""
    from fractions import Fraction

    f = Fraction(v).limit_denominator(12)
    if abs(float(f) - v) > 1e-3 * v:
        return f"{v:.3g}"
    return str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}"
