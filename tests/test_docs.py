"""The docs are references, not lab notebooks: each docs/*.md at most 450 lines, no section
heading carrying a date (history is git's)."""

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
