"""Reading a CSV table of the directory (header line of column names, then numbers; RFC 4180
quoting; "inf"/"nan" allowed) into a dict column name -> float numpy array."""
import csv

import numpy as np

from .errors import ReportError


def read_csv(path):
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise ReportError(f"cannot read {path}: {e.strerror}") from None
    if not rows:
        raise ReportError(f"{path}: empty CSV file")
    header = [h.strip() for h in rows[0]]
    data = [r for r in rows[1:] if r and any(c.strip() for c in r)]
    cols = {h: np.empty(len(data)) for h in header}
    for line, r in enumerate(data, start=2):
        if len(r) != len(header):
            raise ReportError(f"{path}:{line}: {len(r)} values for {len(header)} columns")
        for h, v in zip(header, r):
            try:
                cols[h][line - 2] = float(v)
            except ValueError:
                raise ReportError(f"{path}:{line}: column '{h}': not a number: {v!r}") from None
    return cols


def columns(path, names):
    """The named columns of a CSV file, an error naming the missing ones."""
    cols = read_csv(path)
    missing = [n for n in names if n not in cols]
    if missing:
        raise ReportError(f"{path}: no column {', '.join(repr(m) for m in missing)} "
                          f"(columns: {', '.join(cols)})")
    return cols


def read_text_table(path, max_rows=1000):
    """A CSV shown as a table: (header, rows of strings), numbers re-printed to 6 digits."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise ReportError(f"cannot read {path}: {e.strerror}") from None
    if not rows:
        raise ReportError(f"{path}: empty CSV file")
    header = [h.strip() for h in rows[0]]
    out = []
    for line, r in enumerate(rows[1:max_rows + 1], start=2):
        if not r or not any(c.strip() for c in r):
            continue
        if len(r) != len(header):
            raise ReportError(f"{path}:{line}: {len(r)} values for {len(header)} columns")
        cells = []
        for v in r:
            try:
                cells.append(f"{float(v):.6g}")
            except ValueError:
                cells.append(v)
        out.append(cells)
    return header, out
