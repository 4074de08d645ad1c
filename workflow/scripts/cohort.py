"""The cohort's table and page from each recording's row.json (calibrate_one.py).

    cohort.py --results OUT --csv OUT/cohort.csv --html OUT/cohort.html ROW.json...

cohort.csv has one row per recording (COLUMNS); cohort.html holds the same table, a link
to each recording's report, and one SVG of every recording's offset over the time of day.
"""

import argparse
import csv
import html
import io
import json
import os

COLUMNS = (["recording", "status", "hours", "offset_start_deg", "offset_end_deg",
            "offset_drift_deg_per_h", "steps"]
           + [f"bias_{a}_rad_s" for a in "xyz"] + [f"bias_sigma_{a}_rad_s" for a in "xyz"]
           # What decided each axis' bias: rest, quiet pauses, or only the zero-mean prior
           # (a recording without rest: its bias is not observed, its sigma says how little).
           + [f"bias_source_{a}" for a in "xyz"]
           + ["within_5deg_fraction", "sha256", "shankcal_version", "options", "message"])
# Times above this are taken as Unix times (UTC); below, t = 0 is taken as midnight.
EPOCH_THRESHOLD_S = 365 * 86400.0
PLOT_W, PLOT_H, MARGIN_L, MARGIN_R, MARGIN_T, MARGIN_B = 900, 360, 56, 170, 16, 40
COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf"]


def cohort_csv(rows):
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=COLUMNS, extrasaction="ignore",
                            lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: row.get(k, "") for k in COLUMNS})
    return out.getvalue()


def hour_of_day(t_s):
    return (t_s % 86400.0) / 3600.0 if t_s >= EPOCH_THRESHOLD_S else t_s / 3600.0


def curve_pieces(curve):
    """The curve as (hour, deg) pieces, cut where a Unix time wraps past midnight."""
    pieces, last = [], None
    for t_s, deg in curve:
        h = hour_of_day(t_s)
        if last is None or h < last:
            pieces.append([])
        pieces[-1].append((h, deg))
        last = h
    return pieces


def offset_svg(rows):
    """Every observable recording's offset against the hour of the day, one colour each."""
    plotted = [(r["recording"], curve_pieces(r["curve"])) for r in rows if r.get("curve")]
    if not plotted:
        return "<p>No recording has an observable offset to plot.</p>"
    points = [p for _, pieces in plotted for piece in pieces for p in piece]
    h_lo, h_hi = min(p[0] for p in points), max(p[0] for p in points)
    d_lo, d_hi = min(p[1] for p in points), max(p[1] for p in points)
    h_hi, d_hi = max(h_hi, h_lo + 1e-3), max(d_hi, d_lo + 1.0)
    w, h = PLOT_W - MARGIN_L - MARGIN_R, PLOT_H - MARGIN_T - MARGIN_B

    def x(hour):
        return MARGIN_L + (hour - h_lo) / (h_hi - h_lo) * w

    def y(deg):
        return MARGIN_T + (d_hi - deg) / (d_hi - d_lo) * h

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{PLOT_W}" height="{PLOT_H}" '
             f'viewBox="0 0 {PLOT_W} {PLOT_H}" font-family="sans-serif" font-size="12">',
             f'<rect x="{MARGIN_L}" y="{MARGIN_T}" width="{w}" height="{h}" fill="none" '
             'stroke="#888"/>']
    for i in range(5):
        hour, deg = h_lo + i * (h_hi - h_lo) / 4, d_lo + i * (d_hi - d_lo) / 4
        parts.append(f'<text x="{x(hour):.1f}" y="{PLOT_H - MARGIN_B + 16}" '
                     f'text-anchor="middle">{hour:.2f}</text>')
        parts.append(f'<text x="{MARGIN_L - 6}" y="{y(deg) + 4:.1f}" '
                     f'text-anchor="end">{deg:.1f}</text>')
    parts.append(f'<text x="{MARGIN_L + w / 2}" y="{PLOT_H - 6}" text-anchor="middle">'
                 'time of day, h (UTC for Unix times; else t / 3600)</text>')
    parts.append(f'<text x="14" y="{MARGIN_T + h / 2}" text-anchor="middle" '
                 f'transform="rotate(-90 14 {MARGIN_T + h / 2})">offset, deg</text>')
    for i, (name, pieces) in enumerate(plotted):
        colour = COLOURS[i % len(COLOURS)]
        for piece in pieces:
            coords = " ".join(f"{x(hh):.1f},{y(dd):.1f}" for hh, dd in piece)
            parts.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1.5" '
                         f'points="{coords}"><title>{html.escape(name)}</title></polyline>')
        ly = MARGIN_T + 14 * i + 10
        parts.append(f'<line x1="{PLOT_W - MARGIN_R + 10}" x2="{PLOT_W - MARGIN_R + 30}" '
                     f'y1="{ly}" y2="{ly}" stroke="{colour}" stroke-width="2"/>')
        parts.append(f'<text x="{PLOT_W - MARGIN_R + 34}" y="{ly + 4}">'
                     f'{html.escape(name)}</text>')
    parts.append("</svg>")
    return "\n".join(parts)


def cell(value):
    if isinstance(value, float):
        return f"{value:.4g}"
    return html.escape(str(value))


def cohort_html(rows, results_dir, html_path):
    counts = {}
    for row in rows:
        counts[row["status"]] = counts.get(row["status"], 0) + 1
    summary = ", ".join(f"{n} {status}" for status, n in sorted(counts.items()))
    base = os.path.dirname(os.path.abspath(html_path))
    lines = ["<!DOCTYPE html>", '<html><head><meta charset="utf-8"><title>shankcal cohort'
             "</title>", "<style>body{font-family:sans-serif}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:2px 6px;font-size:12px;max-width:40em}"
             ".ok{background:#efe}.unobservable{background:#ffe}.bad_input,.failed"
             "{background:#fee}</style></head><body>",
             f"<h1>shankcal cohort: {len(rows)} recordings</h1>",
             f"<p>{html.escape(summary or 'no recordings')}</p>",
             "<h2>Offset over the day</h2>", offset_svg(rows), "<h2>Recordings</h2>",
             "<p>Each recording's name links to its report.</p>",
             "<table><tr>" + "".join(f"<th>{c}</th>" for c in COLUMNS) + "</tr>"]
    for row in rows:
        report = os.path.join(results_dir, row["recording"], "report.html")
        link = html.escape(os.path.relpath(os.path.abspath(report), base))
        cells = [f'<td><a href="{link}">{cell(row["recording"])}</a></td>']
        for column in COLUMNS[1:]:
            value = row.get(column, "")
            if column == "sha256":  # the whole hash is in cohort.csv and the tooltip
                cells.append(f'<td title="{cell(value)}">{cell(value[:12])}</td>')
            else:
                cells.append(f"<td>{cell(value)}</td>")
        lines.append(f'<tr class="{html.escape(row["status"])}">{"".join(cells)}</tr>')
    lines += ["</table>", "</body></html>", ""]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", required=True)
    parser.add_argument("--csv", required=True)
    parser.add_argument("--html", required=True)
    parser.add_argument("rows", nargs="*")
    args = parser.parse_args()
    rows = []
    for path in args.rows:
        with open(path, encoding="utf-8") as f:
            rows.append(json.load(f))
    rows.sort(key=lambda r: r["recording"])
    with open(args.csv, "w", encoding="utf-8") as f:
        f.write(cohort_csv(rows))
    with open(args.html, "w", encoding="utf-8") as f:
        f.write(cohort_html(rows, args.results, args.html))


if __name__ == "__main__":
    main()
