"""A tournament's report as one HTML page, ``DIR/report.html`` (docs/tournaments-and-replays.md, section 7.3).

The page has the ranking and Table 7.2's rows (``arena.tournament.report``) as tables sorted
by a click on a column's head, the charts of ``DIR/plots/``, and in each row a link per run to
its game: the game's HTML replay where ``arena replay RECORD --html`` has written it beside the
record (``RECORD.html``: the demo writes one, any other on demand), else the record itself.
Every link is relative, so the folder can be moved or served as it is.
"""

from __future__ import annotations

import html
from pathlib import Path
from urllib.parse import quote

from arena.tournament.config import record_folder
from arena.tournament.report import Summary

STYLE = """
body { font: 14px system-ui, sans-serif; margin: 16px; color: #222; }
table { border-collapse: collapse; margin: 8px 0 20px; }
th, td { padding: 2px 8px; border-bottom: 1px solid #ddd; text-align: right; }
th { cursor: pointer; background: #eee; user-select: none; }
th.asc::after { content: " \\25B2"; } th.desc::after { content: " \\25BC"; }
td.text { text-align: left; }
img { max-width: 900px; margin: 4px 0 12px; border: 1px solid #ccc; }
"""

# a click on a column's head sorts the table's rows by it (numbers as numbers), again the other way
SORT = """
document.querySelectorAll("table.sortable").forEach((table) => {
  table.querySelectorAll("th").forEach((th, col) => th.addEventListener("click", () => {
    const rows = [...table.tBodies[0].rows], asc = !th.classList.contains("asc");
    const key = (row) => { const t = row.cells[col].dataset.sort ?? row.cells[col].textContent;
                           const n = parseFloat(t); return isNaN(n) ? t : n; };
    rows.sort((a, b) => { const x = key(a), y = key(b); return (x < y ? -1 : x > y ? 1 : 0) * (asc ? 1 : -1); });
    table.querySelectorAll("th").forEach((h) => h.classList.remove("asc", "desc"));
    th.classList.add(asc ? "asc" : "desc");
    rows.forEach((row) => table.tBodies[0].appendChild(row));
  }));
});
"""


def game_links(out_dir: Path, lines: list[dict], bot: str, pack: str, level: int) -> list[tuple[str, str, str]]:
    """Per run of ``bot`` on ``level`` of ``pack``: (text, relative link, title) to its game's
    HTML replay, or to its record when none is written."""
    out = []
    for run in sorted(
        {line["run"] for line in lines if (line["bot"], line["pack"], line["level"]) == (bot, pack, level)}
    ):
        for record in sorted(record_folder(out_dir, bot, run, pack).glob("*.jsonl")):
            page = record.with_suffix(".html")
            if page.is_file():
                out.append((f"run {run}", quote(page.relative_to(out_dir).as_posix()), "the game's replay"))
            else:
                rel = record.relative_to(out_dir).as_posix()
                out.append(
                    (f"run {run} (record)", quote(rel), f"arena replay {rel} --html {Path(rel).with_suffix('.html')}")
                )
    return out


def _table(head: list[str], rows: list[list[tuple[str, str | None]]], table_id: str) -> str:
    """A sortable table; a cell is (its HTML, its sort key or None)."""
    out = [f'<table class="sortable" id="{table_id}"><thead><tr>']
    out += [f"<th>{html.escape(h)}</th>" for h in head]
    out.append("</tr></thead><tbody>")
    for row in rows:
        cells = []
        for content, key in row:
            sort = f' data-sort="{html.escape(key)}"' if key is not None else ""
            text = "" if content[:1].isdigit() or content[:1] in "-±" else ' class="text"'
            cells.append(f"<td{sort}{text}>{content}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</tbody></table>")
    return "\n".join(out)


def report_page(summary: Summary, lines: list[dict], out_dir: Path) -> str:
    """The report's HTML (see the module's docstring)."""
    e = html.escape
    ranking = [
        [
            (str(k), None),
            (e(s.bot), None),
            (str(s.best_total), None),
            (f"{s.levels_won}/{s.levels}", str(s.levels_won)),
            (f"{s.mean_run_total:.0f}", None),
            (f"±{s.std_run_total:.0f}", str(s.std_run_total)),
        ]
        for k, s in enumerate(summary.ranking, 1)
    ]
    rows = []
    for r in summary.rows:
        links = game_links(out_dir, lines, r.bot, r.pack, r.level)
        games = " ".join(f'<a href="{e(href)}" title="{e(title)}">{e(text)}</a>' for text, href, title in links)
        rows.append(
            [
                (e(f"{r.pack}/{r.level:02d} {r.name}"), f"{r.pack}/{r.level:04d}"),
                (str(r.three_stars) if r.three_stars is not None else "-", str(r.three_stars or 0)),
                (e(r.bot), None),
                *((f"{v:.0f}", None) for v in (r.mean,)),
                (f"±{r.std:.0f}", str(r.std)),
                *((f"{v:.0f}", None) for v in (r.median, r.iqr, r.min, r.max)),
                (f"{r.win_rate:.0%}", str(r.win_rate)),
                (games or "-", None),
            ]
        )
    charts = [f for f in summary.files if f.parent == out_dir / "plots" and f.suffix in (".png", ".svg")]
    images = "\n".join(f'<img src="{e(quote(f.relative_to(out_dir).as_posix()))}" alt="{e(f.stem)}">' for f in charts)
    ranked = "sum of best scores" + (
        " (the competition format: a run's, ranked by its mean)" if summary.competition else ""
    )
    return "\n".join(
        [
            '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n<link rel="icon" href="data:,">',
            f"<title>arena tournament: {e(out_dir.name)}</title>\n<style>{STYLE}</style>\n</head>\n<body>",
            f"<h1>arena tournament: {e(out_dir.name)}</h1>",
            f"<h2>Ranking</h2>\n<p>by the {e(ranked)}; click a column to sort.</p>",
            _table(["rank", "bot", "sum of best scores", "levels won", "mean run total", "std"], ranking, "ranking"),
            "<h2>Levels (Table 7.2)</h2>\n<p>per level and bot, over the runs; each run links to its game.</p>",
            _table(
                ["level", "3 stars", "bot", "mean", "std", "median", "IQR", "min", "max", "won", "games"],
                rows,
                "levels",
            ),
            f"<h2>Charts</h2>\n{images}" if images else "",
            f"<script>{SORT}</script>\n</body>\n</html>\n",
        ]
    )


def write_report_page(summary: Summary, lines: list[dict], out_dir: Path) -> Path:
    """``out_dir/report.html``; returns its path."""
    path = out_dir / "report.html"
    path.write_text(report_page(summary, lines, out_dir), encoding="utf-8")
    return path
