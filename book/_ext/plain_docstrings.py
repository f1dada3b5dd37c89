"""Sphinx extension: docstrings written for ``help()`` read right in the API page.

The package's docstrings use plain-text mathematics, where ``|x|`` is an absolute
value; reStructuredText would take ``|x|`` for a substitution.  Before autodoc
parses a docstring, every ``|`` outside inline literals is escaped.
"""

from __future__ import annotations

import re

_LITERAL = re.compile(r"(``.*?``)")


def _escape(line: str) -> str:
    parts = _LITERAL.split(line)
    return "".join(p if p.startswith("``") else p.replace("|", r"\|") for p in parts)


def _process(app, what, name, obj, options, lines: list[str]) -> None:
    lines[:] = [_escape(ln) for ln in lines]


def setup(app):
    app.connect("autodoc-process-docstring", _process)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
