"""A small TOML writer for fowtbench case files (numbers at full precision, matrices
one row per line, comments). Only what case files need: tables, arrays of tables,
strings, booleans, integers, floats, (nested) arrays and inline tables."""
from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np


def _key(k: str) -> str:
    return k if k.replace("_", "").replace("-", "").isalnum() else _str(k)


def _str(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _num(x: float, finite: bool) -> str:
    x = float(x)
    if not math.isfinite(x):
        if finite:
            raise ValueError(f"cannot write non-finite number {x} to a case file")
        return repr(x)  # TOML's inf, -inf, nan
    r = repr(x)
    return r if ("." in r or "e" in r) else r + ".0"


def value(v: Any, indent: str = "", *, inline: bool = False, finite: bool = True) -> str:
    """The TOML literal of ``v`` -- the one TOML value writer of the project (case files,
    ``fowtbench.api``'s overrides). ``inline``: nested arrays on one line (as a ``--set``
    value) instead of one row per line; ``finite``: refuse inf and nan (an imported case
    value that is not finite is a bug), else write TOML's ``inf``/``nan``."""
    if isinstance(v, bool) or isinstance(v, np.bool_):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return _num(v, finite)
    if isinstance(v, str):
        return _str(v)
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(v, (list, tuple)):
        if not inline and v and all(isinstance(r, (list, tuple, np.ndarray)) for r in v):
            rows = ",\n".join(indent + "  " + value(r, finite=finite) for r in v)
            return "[\n" + rows + ",\n" + indent + "]"
        return "[" + ", ".join(value(x, inline=inline, finite=finite) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{" + ", ".join(f"{_key(k)} = {value(x, inline=inline, finite=finite)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _is_table_list(v) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, Mapping) for x in v)


def _emit(out: list[str], name: str, t: Mapping[str, Any], array: bool = False) -> None:
    """One table: its plain keys, then its sub-tables, then its arrays of tables."""
    out.append(f"[[{name}]]" if array else f"[{name}]")
    subs, lists = {}, {}
    for k, v in t.items():
        if isinstance(v, Mapping):
            subs[k] = v
        elif _is_table_list(v):
            lists[k] = v
        else:
            out.append(f"{_key(k)} = {value(v)}")
    for k, v in subs.items():
        _emit(out, f"{name}.{_key(k)}", v)
    for k, lst in lists.items():
        for x in lst:
            _emit(out, f"{name}.{_key(k)}", x, array=True)


def dumps(doc: Mapping[str, Any], header: list[str] | None = None,
          comments: Mapping[str, list[str]] | None = None) -> str:
    """``doc``: section name -> table (dict) or list of tables (array of tables); nested
    dicts become sub-tables ``[a.b]``, lists of dicts arrays of tables ``[[a.b]]``.
    ``comments``: section name -> comment lines written above the section."""
    out: list[str] = [f"# {h}" if h else "#" for h in (header or [])]
    comments = comments or {}
    for name, table in doc.items():
        out.append("")
        out += [f"# {c}" for c in comments.get(name, [])]
        if _is_table_list(table):
            for t in table:
                _emit(out, _key(name), t, array=True)
        else:
            _emit(out, _key(name), table)
    return "\n".join(out) + "\n"
