"""Sphinx extension: drop repeated <script> entries from every HTML page.

sphinx-thebe registers its inline configuration script on each
``env-before-read-docs`` event; in a jupyter-book build that event fires more
than once, so every page declared ``const THEBE_JS_URL`` twice and the browser
reported "Uncaught SyntaxError: Identifier 'THEBE_JS_URL' has already been
declared" (found by tests/test_browser.py).  Keeping the first copy of each
identical script is all the pages need.
"""


def _dedupe(app, pagename, templatename, context, doctree):
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for js in scripts:
        attrs = getattr(js, "attributes", {}) or {}
        # an inline script is its body (it is registered once with filename None
        # and once with ''); a file is its name and attributes
        key = ("body", attrs["body"]) if attrs.get("body") else (str(js), repr(attrs))
        if key not in seen:
            seen.add(key)
            unique.append(js)
    context["script_files"] = unique


def setup(app):
    app.connect("html-page-context", _dedupe, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
