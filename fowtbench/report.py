"""Self-contained HTML reports (verification studies, comparisons).

One file, no external resources: the figures are PNGs embedded as base64 ``data:`` URIs
and the style is inline, so the report can be mailed, archived or opened offline. Layout:
a summary table up front (study, pass/fail against its tolerance, the key numbers,
runtime), then per study what was checked, against what, the result, its tables, its
figures and the full metrics (collapsed).
"""
from __future__ import annotations

import base64
import html
import json
from pathlib import Path
from typing import Iterable, Sequence

STYLE = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1180px;margin:2em auto;
     padding:0 1em;color:#1b1f24;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em} h2{font-size:1.25em;margin-top:2.2em;border-bottom:1px solid #ccd;padding-bottom:.2em}
table{border-collapse:collapse;margin:.8em 0;font-size:.88em} th,td{border:1px solid #ccd;padding:.3em .6em;text-align:left;
     vertical-align:top} th{background:#eef1f6}
.pass{color:#fff;background:#1a7f37;padding:.1em .5em;border-radius:.3em;font-weight:600}
.fail{color:#fff;background:#cf222e;padding:.1em .5em;border-radius:.3em;font-weight:600}
.skip{color:#fff;background:#6e7781;padding:.1em .5em;border-radius:.3em;font-weight:600}
dt{font-weight:600;margin-top:.5em} dd{margin-left:1.2em}
img{max-width:100%;border:1px solid #dde;margin:.5em 0} pre{background:#f6f8fa;padding:.6em;overflow-x:auto;font-size:.8em}
.meta{color:#57606a;font-size:.9em}
"""


def embed_png(path: str | Path) -> str:
    """``<img>`` tag with the PNG at ``path`` embedded as a data URI."""
    data = Path(path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG file")
    return f'<img alt="{html.escape(Path(path).name)}" src="data:image/png;base64,{base64.b64encode(data).decode()}">'


def _badge(passed) -> str:
    return {True: '<span class="pass">pass</span>', False: '<span class="fail">FAIL</span>',
            None: '<span class="skip">not run</span>'}[passed]


def table_html(header: Sequence, rows: Iterable[Sequence], caption: str = "") -> str:
    cap = f"<caption>{html.escape(caption)}</caption>" if caption else ""
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table>{cap}<tr>{head}</tr>{body}</table>"


def _page(title: str, body: str) -> str:
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title>"
            f"<style>{STYLE}</style></head><body>{body}</body></html>\n")


def study_section(r, root: Path) -> str:
    parts = [f'<h2 id="{html.escape(r.name)}">{html.escape(r.title)} {_badge(r.passed)}</h2>',
             f'<p class="meta">study <code>{html.escape(r.name)}</code>, runtime {r.runtime:.1f} s</p>']
    if r.skipped:
        parts.append(f"<p><b>Not run:</b> {html.escape(r.skipped)}</p>")
    dl = []
    for label, text in (("What was checked", r.checked), ("Against", r.against), ("Result", r.result)):
        if text:
            dl.append(f"<dt>{label}</dt><dd>{html.escape(text)}</dd>")
    if r.tolerance:
        dl.append(f"<dt>Tolerance</dt><dd><code>{html.escape(json.dumps(r.tolerance))}</code></dd>")
    if dl:
        parts.append("<dl>" + "".join(dl) + "</dl>")
    if r.error:
        parts.append(f"<pre>{html.escape(r.error)}</pre>")
    for caption, header, rows in r.tables:
        parts.append(table_html(header, rows, caption))
    for fig in r.figures:
        parts.append(f"<figure>{embed_png(root / fig)}<figcaption class=\"meta\">{html.escape(fig)}</figcaption></figure>")
    if r.metrics:
        from .studies.base import jsonable

        parts.append("<details><summary>All metrics (JSON)</summary><pre>"
                     + html.escape(json.dumps(jsonable(r.metrics), indent=1)) + "</pre></details>")
    return "\n".join(parts)


def _variant(meta: dict) -> str:
    q = meta.get("quick")
    v = "quick and full results mixed" if q == "mixed" else ("quick (CI) variant" if q else "full run")
    if meta.get("updated"):
        v += f" (updated: {', '.join(meta['updated'])}; other studies from {meta.get('previous_date') or 'an earlier run'})"
    return html.escape(v)


def write_report(results: Sequence, path: str | Path, meta: dict | None = None,
                 title: str = "fowtbench verification report") -> Path:
    """Write the verification report for a list of :class:`~fowtbench.studies.base.StudyResult`;
    figure paths in the results are relative to the report's folder."""
    path = Path(path)
    root = path.parent
    meta = meta or {}
    n_pass = sum(r.passed is True for r in results)
    n_fail = sum(r.passed is False for r in results)
    n_skip = sum(r.passed is None for r in results)
    head = [f"<h1>{html.escape(title)}</h1>",
            f'<p class="meta">{_variant(meta)}; '
            f'{html.escape(str(meta.get("date", "")))}; wall time {meta.get("wall_time_s", "?")} s. '
            f"{n_pass} passed, {n_fail} failed, {n_skip} not run.</p>"]
    rows = "".join(
        f'<tr><td><a href="#{html.escape(r.name)}">{html.escape(r.name)}</a></td><td>{_badge(r.passed)}</td>'
        f"<td>{html.escape(r.result or r.skipped or '')}</td><td>{r.runtime:.1f}</td></tr>" for r in results)
    head.append("<table><tr><th>study</th><th>status</th><th>result</th><th>runtime [s]</th></tr>" + rows + "</table>")
    body = "\n".join(head + [study_section(r, root) for r in results])
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(_page(title, body))
    return path


def write_comparison_report(path: str | Path, title: str, summary_rows: Sequence[Sequence], header: Sequence,
                            figures: Sequence[str | Path], notes: str = "") -> Path:
    """A one-section HTML report of a two-file comparison (``fowtbench compare``)."""
    path = Path(path)
    body = [f"<h1>{html.escape(title)}</h1>"]
    if notes:
        body.append(f"<p>{html.escape(notes)}</p>")
    body.append(table_html(header, summary_rows, "Difference statistics (A against reference B)"))
    body += [f"<figure>{embed_png(f)}</figure>" for f in figures]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(_page(title, "\n".join(body)))
    return path
