"""CSV tables as self-contained HTML pages, for the Snakemake report (it shows HTML inline
and offers other files only for download).

``python -m pool.post.report_tables TABLE.csv OUT.html --title TITLE``

The page holds the CSV's header and rows as they are (no number is reformatted); a column
named ``pass`` is coloured (``True`` green, ``False`` red) so a validation table reads at a
glance.
"""
from __future__ import annotations

import argparse
import csv
import html
from pathlib import Path

from coupling.summary import write_text

STYLE = ("body{font-family:sans-serif;font-size:13px}table{border-collapse:collapse}"
         "th,td{border:1px solid #bbb;padding:2px 6px;text-align:left}"
         "th{background:#eee;position:sticky;top:0}tr:nth-child(even){background:#f8f8f8}"
         "td.pass-True{background:#d9f2d9}td.pass-False{background:#f6d0d0}")


def csv_to_html(path, title: str) -> str:
    """The CSV file at ``path`` as one HTML page with a title and row count."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty CSV (no header)")
    head, body = rows[0], rows[1:]
    p = head.index("pass") if "pass" in head else -1
    out = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
           f"<style>{STYLE}</style></head><body>",
           f"<h2>{html.escape(title)}</h2><p>{len(body)} rows, from {html.escape(Path(path).name)}</p>",
           "<table><thead><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head)
           + "</tr></thead><tbody>"]
    for row in body:
        cells = []
        for k, v in enumerate(row):
            cls = f" class='pass-{html.escape(v)}'" if k == p else ""
            cells.append(f"<td{cls}>{html.escape(v)}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</tbody></table></body></html>")
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pool.post.report_tables",
                                 description="a CSV table as an HTML page")
    ap.add_argument("table", help="CSV file with a header row")
    ap.add_argument("out", help="HTML file to write")
    ap.add_argument("--title", required=True)
    a = ap.parse_args(argv)
    write_text(a.out, csv_to_html(a.table, a.title))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
