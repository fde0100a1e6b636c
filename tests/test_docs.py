"""Every code snippet of the README and the docs runs: Python blocks are executed (the blocks of
one page in order, in one namespace, in a scratch folder); every ``airshipsim`` command of a bash
block parses with the real command line (its options exist and its values are valid), and every
script it names exists."""

import re
import shlex
from pathlib import Path

import pytest

from airshipsim.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
FENCE = re.compile(r"```(\w+)\n(.*?)```", re.S)


def blocks(page: Path, language: str) -> list[str]:
    return [code for lang, code in FENCE.findall(page.read_text()) if lang == language]


def commands(code: str) -> list[list[str]]:
    """The command lines of a bash block (comments dropped, ``&&`` and ``&`` split)."""
    lines = []
    for line in code.splitlines():
        line = line.split(" #", 1)[0].strip()
        for part in re.split(r"\s*&&\s*|\s+&\s*$", line):
            if part.strip():
                lines.append(shlex.split(part))
    return lines


PYTHON_PAGES = [p for p in PAGES if blocks(p, "python")]


@pytest.mark.parametrize("page", PYTHON_PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_the_python_snippets_run(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__docs__"}
    for code in blocks(page, "python"):
        exec(compile(code, str(page), "exec"), namespace)  # noqa: S102 - the docs' own snippets


@pytest.mark.parametrize("page", [p for p in PAGES if blocks(p, "bash")], ids=lambda p: str(p.relative_to(ROOT)))
def test_the_commands_exist_with_these_options(page):
    parser = build_parser()
    for code in blocks(page, "bash"):
        for words in commands(code):
            if words[0] == "airshipsim":
                try:
                    parser.parse_args(words[1:])
                except SystemExit as exc:
                    pytest.fail(f"{page.name}: {' '.join(words)}: rejected by the command line ({exc.code})")
            elif words[0] == "python" and words[1].endswith(".py"):
                assert (ROOT / words[1]).exists(), f"{page.name}: {words[1]} does not exist"


def test_every_page_is_in_the_site():
    nav = (ROOT / "mkdocs.yml").read_text()
    missing = [str(p.relative_to(ROOT / "docs")) for p in PAGES[1:] if str(p.relative_to(ROOT / "docs")) not in nav]
    assert not missing, missing


def test_the_claims_page_lists_every_claim_as_the_code_states_it():
    from airshipsim.reproduce.claims import CLAIMS

    claims = (ROOT / "docs" / "claims.md").read_text().split("## Claims")[1].split("## Every part")[0]
    rows = [line.split(" | ") for line in claims.splitlines() if re.match(r"\| \d+ \|", line)]
    assert [int(r[0].strip("| ")) for r in rows] == sorted(c.id for c in CLAIMS)
    by_id = {c.id: c for c in CLAIMS}
    for r in rows:
        c = by_id[int(r[0].strip("| "))]
        assert (r[1], r[2].replace("\\|", "|"), r[3].replace("\\|", "|")) == (c.section, c.claim, c.metric)



def test_the_envelope_table_of_the_model_page_is_what_the_envelope_computes():
    """docs/model.md's reachable-wrench table: each cell is ``wrench_envelope``'s, as rounded."""
    from airshipsim.analysis.envelope import wrench_envelope

    text = (ROOT / "docs" / "model.md").read_text()
    rows = re.findall(r"^\| (\d+) \| ([\d.]+) \| (\d+) \| (\d+) \| (\d+) \|$", text, re.M)
    assert len(rows) >= 4
    envelope = {(r["airspeed_m_s"], r["axis"]): r["alone"] for r in wrench_envelope([float(row[0]) for row in rows])}
    for V, fy, fz, mx, mz in rows:
        V = float(V)
        assert float(fy) == round(envelope[(V, "Fy")], 1)
        assert [int(fz), int(mx), int(mz)] == [round(envelope[(V, a)]) for a in ("Fz", "Mx", "Mz")]


def test_every_physics_md_section_cited_by_the_package_is_in_the_shipped_reference():
    """The airship file, the code and `airshipsim airship` cite "physics.md N": docs/physics.md
    ships it, and each section cited is one of its headings."""
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    headings = set(re.findall(r"^#{2,3} (\d+(?:\.\d+)?)\.? ", (root / "docs" / "physics.md").read_text(), re.M))
    cited = set()
    for path in [*(root / "src").rglob("*.py"), *(root / "src").rglob("*.toml"), *(root / "docs").glob("*.md")]:
        cited |= set(re.findall(r"physics\.md,? (?:section )?(\d+(?:\.\d+)?)", path.read_text()))
    assert len(cited) >= 10 and {"1.4", "6"} <= cited
    assert cited <= headings, sorted(cited - headings)
