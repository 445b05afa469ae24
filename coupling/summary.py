"""Validation summary table: one CSV of rows per case, merged into ``summary.csv``.

Header (fixed, other issues rely on it): ``case,quantity,reference,computed,error,target,pass``.
``error`` is relative unless the quantity name says otherwise (e.g. ``..._abs_K``); ``pass`` is
``true``/``false``. Each validation case writes its own rows file so that cases can run in
parallel; :func:`merge_rows` concatenates them for ``results/validation/summary.csv``.
"""
from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass
from pathlib import Path

HEADER = ("case", "quantity", "reference", "computed", "error", "target", "pass")


@dataclass(frozen=True)
class Row:
    case: str
    quantity: str
    reference: float
    computed: float
    error: float
    target: float

    @property
    def passed(self) -> bool:
        return bool(math.isfinite(self.error) and abs(self.error) <= self.target)

    def as_list(self) -> list[str]:
        return [self.case, self.quantity, f"{self.reference:.6g}", f"{self.computed:.6g}",
                f"{self.error:.4g}", f"{self.target:.4g}", "true" if self.passed else "false"]


def relative_row(case: str, quantity: str, reference: float, computed: float, target: float) -> Row:
    """Row whose error is |computed − reference| / |reference|."""
    err = abs(computed - reference) / abs(reference) if reference != 0 else math.inf
    return Row(case, quantity, float(reference), float(computed), float(err), float(target))


def write_csv(path: str | os.PathLike, header, rows) -> Path:
    """Write ``header`` and ``rows`` (lists of strings) to ``path`` atomically (temporary name + rename)."""
    buf = io.StringIO(newline="")
    w = csv.writer(buf)
    w.writerow(header)
    w.writerows(rows)
    return write_text(path, buf.getvalue())


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically (temporary name + rename), line ends as given."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    tmp.write_text(text, newline="")
    os.replace(tmp, path)
    return path


def markdown_table(head, body) -> str:
    """``head`` (column names) and ``body`` (rows of strings) as a Markdown table."""
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in body]
    return "\n".join(lines)


def write_rows(path: str | os.PathLike, rows: list[Row]) -> Path:
    """Write validation ``rows`` (with the header) to ``path`` atomically."""
    return write_csv(path, HEADER, [r.as_list() for r in rows])


def merge_rows(paths: list[str | os.PathLike], out: str | os.PathLike) -> Path:
    """Concatenate rows files (each with the header) into one summary table."""
    rows: list[list[str]] = []
    for p in paths:
        with open(p, newline="") as f:
            r = csv.reader(f)
            head = next(r)
            if tuple(head) != HEADER:
                raise ValueError(f"{p}: header {head} is not {list(HEADER)}")
            rows.extend(r)
    return write_csv(out, HEADER, rows)


def markdown(path: str | os.PathLike) -> str:
    """The summary table as a Markdown table (for the README)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return markdown_table(rows[0], rows[1:])


if __name__ == "__main__":
    import sys

    if len(sys.argv) != 2:
        sys.exit("usage: python -m coupling.summary results/validation/summary.csv")
    print(markdown(sys.argv[1]))
