"""Check every internal link of the built documentation site: each href and src to a local file exists, and
each ``#anchor`` is an ``id`` in the page it points to.

Run after ``sphinx-build`` (``make docs`` does): ``python tools/check_docs_links.py docs/_build/html``.
Prints one line per broken link and exits with 1 if there is any. External links (http, https, mailto) are not
fetched: the build and this check work offline.
"""

from __future__ import annotations

import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit


class _Page(HTMLParser):
    """The ids a page defines and the links (href, src) it holds."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.links: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for name, value in attrs:
            if value is None:
                continue
            if name in ("id", "name") and (name == "id" or tag == "a"):
                self.ids.add(value)
            elif (name == "href" and tag in ("a", "link", "area")) or (name == "src" and tag in ("img", "script", "source")):
                self.links.append(value)


def _parse(path: Path, cache: dict[Path, _Page]) -> _Page:
    if path not in cache:
        page = _Page()
        page.feed(path.read_text(encoding="utf-8", errors="replace"))
        cache[path] = page
    return cache[path]


def broken_links(site: Path) -> list[str]:
    """Every broken internal link under ``site``, as ``page: link (why)``.

    Parameters
    ----------
    site : pathlib.Path
        The folder of the built HTML (``docs/_build/html``).

    Returns
    -------
    list of str
        Empty when every internal link resolves.

    Examples
    --------
    >>> import tempfile
    >>> site = Path(tempfile.mkdtemp())
    >>> _ = (site / "index.html").write_text('<a href="a.html#top">a</a> <a href="#here" id="here">b</a>')
    >>> _ = (site / "a.html").write_text('<h1 id="top">A</h1> <img src="missing.png">')
    >>> broken_links(site)
    ['a.html: missing.png (no such file)']
    """
    site = site.resolve()
    cache: dict[Path, _Page] = {}
    problems = []
    for page_path in sorted(site.rglob("*.html")):
        if page_path.relative_to(site).parts[0] in ("_static", "_sources"):
            continue  # the theme's template fragments and the sources, not pages of the site
        page = _parse(page_path, cache)
        for link in page.links:
            parts = urlsplit(link)
            if parts.scheme or parts.netloc or link.startswith(("mailto:", "javascript:", "data:")):
                continue
            target = page_path if not parts.path else (page_path.parent / unquote(parts.path)).resolve()
            if target.is_dir():
                target = target / "index.html"
            where = page_path.relative_to(site).as_posix()
            if not target.is_relative_to(site):
                problems.append(f"{where}: {link} (outside the site)")
            elif not target.exists():
                problems.append(f"{where}: {link} (no such file)")
            elif parts.fragment and target.suffix == ".html" and unquote(parts.fragment) not in _parse(target, cache).ids:
                problems.append(f"{where}: {link} (no anchor #{parts.fragment})")
    return problems


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    site = Path(args[0] if args else "docs/_build/html")
    if not (site / "index.html").exists():
        print(f"{site}: no index.html (build the site first: make docs)")
        return 1
    problems = broken_links(site)
    for problem in problems:
        print(problem)
    pages = len(list(site.rglob("*.html")))
    print(f"{pages} pages, {len(problems)} broken internal links")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
