"""The docs are references, not lab notebooks: each docs/*.md at most 450 lines, no section
heading carrying a date (history is git's), and every docs/results page a link resolves to."""

import pathlib
import re

DOCS = pathlib.Path(__file__).parent.parent / "docs"
DATE = re.compile(r"\b20\d\d-\d\d(-\d\d)?\b")


def test_every_doc_is_a_reference_of_at_most_450_lines():
    for page in sorted(DOCS.glob("*.md")):
        n = len(page.read_text().splitlines())
        assert n <= 450, f"docs/{page.name}: {n} lines (at most 450; results go to docs/results/)"


def test_no_section_heading_carries_a_date():
    for page in sorted([*DOCS.glob("*.md"), *DOCS.glob("results/*.md")]):
        for line in page.read_text().splitlines():
            if line.startswith("#"):
                assert not DATE.search(line), f"{page.name}: dated heading {line!r}"


def test_every_results_page_named_in_the_docs_exists():
    named = set()
    for page in [*DOCS.glob("*.md"), DOCS.parent / "README.md"]:
        named |= set(re.findall(r"results/([a-z0-9_-]+)\.md", page.read_text()))
    missing = sorted(n for n in named if not (DOCS / "results" / f"{n}.md").exists())
    assert not missing, f"docs name results pages that do not exist: {missing}"
