"""Shared helpers of the explicit-dynamics checks: the CSV series of a
dynamic run, and the precision they are written with."""
import csv
import os
import re

import numpy as np

from common import check


def read_series(directory, name):
    """A CSV series of a dynamic run (energy.csv, crack.csv, probes.csv) as a
    dict column -> numpy array, plus the raw strings under key '_text'."""
    with open(os.path.join(directory, name)) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    out = {c: np.array([float(r[k]) for r in body]) for k, c in enumerate(header)}
    out["_text"] = {c: [r[k] for r in body] for k, c in enumerate(header)}
    return out


_mantissa = re.compile(r"^[-+]?(\d*)\.?(\d*)(?:[eE][-+]?\d+)?$")


def significant_digits(text):
    """Significant digits of a number as printed ('1.234e-05' -> 4)."""
    m = _mantissa.match(text.strip())
    if not m:
        return 0
    digits = (m.group(1) + m.group(2)).lstrip("0")
    return len(digits)


def printed_digits(series, column):
    """The largest number of significant digits of a column on file: the
    precision the series is written with (trailing zeros are not printed)."""
    return max(significant_digits(s) for s in series["_text"][column])


def half_unit(values, digits):
    """Half a unit in the last printed place of each value: the rounding of
    a number printed with `digits` significant digits."""
    v = np.abs(np.asarray(values, dtype=float))
    e = np.floor(np.log10(np.where(v > 0, v, 1.0)))
    return np.where(v > 0, 0.5 * 10.0 ** (e - digits + 1), 0.0)


def check_full_precision(series, name, columns):
    """A 1e-12 comparison needs the file to carry (nearly) full double
    precision: at least 16 significant digits (17 round-trip)."""
    d = max(printed_digits(series, c) for c in columns)
    check(d >= 16,
          f"{name} carries {d} significant digits (>= 16 needed to resolve 1e-12 relative; "
          f"10 digits resolve only 5e-10 to 5e-11)")
    return d
