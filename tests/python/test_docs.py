"""The documentation as a newcomer meets it: a short README with the two commands on its first
screen, every page of docs/ one click from it, no broken relative link or anchor, no work-log
history, the design's section numbers that the code cites, and benchmark tables that match the
JSON they are written from. No build or DDS needed."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
README = REPO / "README.md"
DOCS = sorted((REPO / "docs").glob("*.md"))
OTHER_READMES = [REPO / "bench" / "README.md", REPO / "sim_backend" / "README.md",
                 REPO / "sim_backend" / "tools" / "README.md"]
PAGES = [README, *DOCS, *OTHER_READMES]
COMMANDS = ("bash scripts/demo.sh", "bash scripts/test.sh")

LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)


def rel(path: Path) -> str:
    return str(path.relative_to(REPO))


def prose(path: Path) -> str:
    """The page without its fenced code blocks (a `[x](y)` in a code sample is not a link)."""
    return FENCE.sub("", path.read_text())


def links(path: Path) -> list[str]:
    return [t for t in LINK.findall(prose(path)) if not re.match(r"[a-z]+:", t)]


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, markup and punctuation dropped, spaces to '-'."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(path: Path) -> set[str]:
    seen: dict[str, int] = {}
    out = set()
    for line in prose(path).splitlines():
        m = re.match(r"#{1,6}\s+(.*)", line)
        if m:
            s = slug(m.group(1))
            n = seen.get(s, 0)
            seen[s] = n + 1
            out.add(s if n == 0 else f"{s}-{n}")
    return out


def test_readme_is_a_short_landing_page_with_both_commands_on_its_first_screen():
    lines = README.read_text().splitlines()
    assert len(lines) <= 260, f"README.md has {len(lines)} lines; move detail to docs/"
    first_screen = "\n".join(lines[:25])
    for command in COMMANDS:
        assert command in first_screen, f"'{command}' is not in README.md's first 25 lines"


@pytest.mark.parametrize("page", PAGES, ids=rel)
def test_every_relative_link_resolves(page: Path):
    broken = []
    for target in links(page):
        file_part, _, anchor = target.partition("#")
        dest = (page.parent / file_part).resolve() if file_part else page
        if not dest.exists():
            broken.append(f"{target}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
            broken.append(f"{target}: no heading '#{anchor}' in {rel(dest)}")
    assert not broken, f"{rel(page)}: " + "; ".join(broken)


def test_every_docs_page_is_one_click_from_the_readme():
    linked = {(REPO / t.partition("#")[0]).resolve() for t in links(README) if t.partition("#")[0]}
    unlinked = [rel(p) for p in DOCS if p.resolve() not in linked]
    assert not unlinked, f"not linked from README.md: {unlinked}"


@pytest.mark.parametrize("page", PAGES, ids=rel)
def test_no_work_log_history(page: Path):
    text = page.read_text()
    found = [m.group(0) for m in re.finditer(r"\bissues?[ -]#?\d+|\bsessions?\b|\bearlier runs?\b", text, re.I)]
    assert not found, f"{rel(page)} says when things came, not what they are: {found}"


def test_design_keeps_the_section_numbers_the_code_cites():
    headings = re.findall(r"^## §(\d+) ", (REPO / "docs" / "design.md").read_text(), re.M)
    assert [int(n) for n in headings] == list(range(1, 16))


def test_benchmark_tables_match_their_json():
    r = subprocess.run([sys.executable, str(REPO / "bench" / "write_figures.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
