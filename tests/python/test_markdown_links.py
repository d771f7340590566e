"""Every relative link of every Markdown file in the repository resolves, and README.md is short.

For each Markdown file git tracks (`git ls-files '*.md'`), every inline link `[text](target)`
and image `![alt](target)` outside fenced code blocks and inline code is checked, unless its
target is a web or mail address (http:, https:, mailto:):

- the file or folder it names exists, relative to the Markdown file (a target starting with
  `/` is relative to the repository root, as on GitHub);
- a `#anchor` (alone: in the same file; after a path: in that Markdown file) is the slug of one
  of the target file's headings under GitHub's rule: lowercase, every character other than a
  letter, a digit, a space, a hyphen or an underscore dropped, spaces to hyphens, and the second,
  third, ... heading with the same slug suffixed -1, -2, ...

Also: README.md has at most 250 lines (the rest is in docs/), and docs/README.md, the index,
links every page of docs/.
"""
from __future__ import annotations

import re
import subprocess
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from urllib.parse import unquote

import pytest

REPO = Path(__file__).resolve().parents[2]
README_MAX_LINES = 250

FENCE_OPEN = re.compile(r"^ {0,3}(?P<fence>`{3,}|~{3,})")
ATX_HEADING = re.compile(r"^ {0,3}#{1,6}(?:[ \t]+(?P<text>.*?))?(?:[ \t]+#+)?[ \t]*$")
SETEXT_UNDERLINE = re.compile(r"^ {0,3}(?:=+|-+)[ \t]*$")
# [text](target) or ![alt](target), optionally with a "title"; the text may hold one level of
# brackets (an image inside a link: its own link is found by scanning the text again)
LINK = re.compile(r"!?\[(?P<text>(?:[^\[\]\\]|\\.|\[[^\[\]]*\])*)\]"
                  r"\(\s*<?(?P<target>[^()\s<>]*)>?(?:\s+\"[^\"]*\")?\s*\)")
CODE_SPAN = re.compile(r"(?P<ticks>`+)(?:(?!(?P=ticks)).)+?(?P=ticks)", re.DOTALL)
HTML_COMMENT = re.compile(r"<!--.*?-->", re.DOTALL)
EXTERNAL = ("http://", "https://", "mailto:")


@dataclass(frozen=True)
class Link:
    source: Path    # the Markdown file, absolute
    line: int       # 1-based
    target: str

    def __str__(self) -> str:
        return f"{self.source.relative_to(REPO)}:{self.line}: ({self.target})"


def markdown_files() -> list[Path]:
    out = subprocess.run(["git", "ls-files", "-z", "*.md"], cwd=REPO, check=True,
                         capture_output=True, text=True).stdout
    return [REPO / name for name in out.split("\0") if name]


def prose_lines(text: str) -> list[str]:
    """The file's lines with those of fenced code blocks (fences included) blanked, so that
    line numbers stay those of the file."""
    lines = text.splitlines()
    out: list[str] = []
    fence: str | None = None
    for line in lines:
        if fence is None:
            m = FENCE_OPEN.match(line)
            if m:
                fence = m["fence"]
                out.append("")
            else:
                out.append(line)
        else:
            stripped = line.strip()
            if stripped.startswith(fence) and set(stripped) == {fence[0]}:
                fence = None
            out.append("")
    return out


def slug(heading: str) -> str:
    """GitHub's anchor of a heading's text (its Markdown: code spans, links and emphasis are
    reduced to their text first)."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    text = text.lower()
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


@cache
def anchors(path: Path) -> frozenset[str]:
    """The anchors of a Markdown file's headings (ATX and setext), outside code blocks."""
    lines = prose_lines(path.read_text())
    headings: list[str] = []
    for i, line in enumerate(lines):
        m = ATX_HEADING.match(line)
        if m and not line.lstrip().startswith("#" * 7):
            headings.append(m["text"] or "")
        elif (i > 0 and lines[i - 1].strip() and SETEXT_UNDERLINE.match(line)
              and not ATX_HEADING.match(lines[i - 1]) and not lines[i - 1].lstrip().startswith("|")):
            headings.append(lines[i - 1].strip())
    seen: dict[str, int] = {}
    out: set[str] = set()
    for h in headings:
        s = slug(h)
        n = seen.get(s, 0)
        seen[s] = n + 1
        out.add(s if n == 0 else f"{s}-{n}")
    return frozenset(out)


def _blank(m: re.Match[str]) -> str:
    """A match replaced by spaces, its newlines kept (line numbers stay right)."""
    return re.sub(r"[^\n]", " ", m[0])


def links(path: Path) -> list[Link]:
    """The inline links and images of a Markdown file, outside code blocks and code spans."""
    text = "\n".join(prose_lines(path.read_text()))
    text = HTML_COMMENT.sub(_blank, text)
    # a code span lies within a paragraph (it may wrap over lines, never over a blank line)
    text = "\n\n".join(CODE_SPAN.sub(_blank, para) for para in text.split("\n\n"))
    out: list[Link] = []

    def scan(chunk: str, offset: int) -> None:
        for m in LINK.finditer(chunk):
            out.append(Link(path, text.count("\n", 0, offset + m.start("target")) + 1, m["target"]))
            scan(m["text"], offset + m.start("text"))

    scan(text, 0)
    return out


def problem(link: Link) -> str | None:
    """Why the link does not resolve, or None when it does."""
    target = link.target
    if target.startswith(EXTERNAL):
        return None
    if not target:
        return "an empty target"
    if re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", target):
        return "a scheme other than http, https or mailto"
    path_part, _, anchor = target.partition("#")
    path_part = unquote(path_part)
    if not path_part:
        dest = link.source
    elif path_part.startswith("/"):
        dest = REPO / path_part.lstrip("/")
    else:
        dest = (link.source.parent / path_part).resolve()
    if not dest.exists():
        return f"{dest.relative_to(REPO) if dest.is_relative_to(REPO) else dest} does not exist"
    if anchor:
        if dest.is_dir() or dest.suffix != ".md":
            return f"an anchor #{anchor} into {dest.name}, which is no Markdown file"
        if unquote(anchor) not in anchors(dest):
            return f"{dest.relative_to(REPO)} has no heading with the anchor #{anchor}"
    return None


FILES = markdown_files()


def test_markdown_files_are_found() -> None:
    names = {p.relative_to(REPO).as_posix() for p in FILES}
    assert "README.md" in names and "docs/README.md" in names, sorted(names)


def test_slug_follows_githubs_rule() -> None:
    assert slug("FTDSMC (mode = 1, eqs. 10-18)") == "ftdsmc-mode--1-eqs-10-18"
    assert slug("`uuv_plant`") == "uuv_plant"
    assert slug("The FMUs' variables") == "the-fmus-variables"
    assert slug("SSP, OSP libcosim and fmpy.ssp") == "ssp-osp-libcosim-and-fmpyssp"
    assert slug("See [MODEL.md](docs/MODEL.md)") == "see-modelmd"


def test_links_are_found_outside_code(tmp_path: Path) -> None:
    md = tmp_path / "x.md"
    md.write_text("# A\n\n[one](a.md) `[not](b.md)` and ``[nor](c.md)``\n\n```sh\n[no](d.md)\n```\n"
                  "![img](e.png) [![badge](f.svg)](g.md) <!-- [hidden](h.md) -->\n\n# A\n")
    assert [(lk.line, lk.target) for lk in links(md)] == [(3, "a.md"), (8, "e.png"), (8, "g.md"),
                                                           (8, "f.svg")]
    assert anchors(md) == {"a", "a-1"}


def test_broken_links_are_reported() -> None:
    readme = REPO / "README.md"
    assert problem(Link(readme, 1, "docs/MODEL.md#the-paper")) is None
    assert problem(Link(readme, 1, "https://example.org/x.md#nowhere")) is None
    assert problem(Link(readme, 1, "docs/figures/")) is None
    assert "does not exist" in (problem(Link(readme, 1, "docs/NO-SUCH-PAGE.md")) or "")
    assert "no heading" in (problem(Link(readme, 1, "docs/MODEL.md#no-such-heading")) or "")
    assert "no heading" in (problem(Link(readme, 1, "#no-such-heading")) or "")


@pytest.mark.parametrize("path", FILES, ids=[p.relative_to(REPO).as_posix() for p in FILES])
def test_every_link_resolves(path: Path) -> None:
    broken = [f"{link}: {why}" for link in links(path) if (why := problem(link)) is not None]
    assert not broken, "broken links:\n" + "\n".join(broken)


def test_the_docs_index_lists_every_page() -> None:
    index = REPO / "docs" / "README.md"
    listed = {(index.parent / unquote(lk.target.partition("#")[0])).resolve() for lk in links(index)}
    pages = {p for p in FILES if p.parent == index.parent and p != index}
    missing = sorted(p.name for p in pages - listed)
    assert not missing, f"docs/README.md does not list {missing}"


def test_readme_is_short() -> None:
    n = len((REPO / "README.md").read_text().splitlines())
    assert n <= README_MAX_LINES, f"README.md has {n} lines, at most {README_MAX_LINES}: move detail to docs/"
