"""docs/robustness.md is the rendering of every tests/py/hardening/cases_*.py
(scripts/robustness_table.py), and every case names a test that exists."""

import importlib.util
import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parents[3]


def renderer():
    spec = importlib.util.spec_from_file_location("robustness_table", REPO / "scripts" / "robustness_table.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def test_the_committed_page_is_the_rendering_of_the_cases():
    m = renderer()
    text = m.render(m.load_cases())
    page = REPO / "docs" / "robustness.md"
    assert page.exists() and page.read_text(encoding="utf-8") == text, (
        f"docs/robustness.md differs from tests/py/hardening/cases_*.py: run '{m.REGENERATE}' and commit it")


def test_every_case_is_a_row_and_names_a_test_that_exists():
    m = renderer()
    cases = m.load_cases()
    assert "faults" in cases
    page = m.render(cases)
    for area, rows in cases.items():
        for c in rows:
            assert f"| {c['id']} |" in page
            path, _, name = c["test"].partition("::")
            if path.startswith("ctest"):
                continue
            source = (REPO / path).read_text(encoding="utf-8")
            # The test's name, without its parameter id and any note or other test after it
            # ("test_x[id] (why)", "test_x; ctest ...").
            func = re.sub(r"\[.*$", "", re.split(r"[\s;,]", name)[0])
            assert re.search(rf"^def {re.escape(func)}\(", source, re.M), (area, c["id"], c["test"])


def test_a_malformed_cases_file_is_named(tmp_path):
    m = renderer()
    (tmp_path / "cases_bad.py").write_text("CASES = [dict(id='x', input='i', how='h', exit='4', message='m', test='t')]\n")
    try:
        m.load_cases(tmp_path)
    except ValueError as e:
        assert "cases_bad.py" in str(e) and "exit" in str(e)
    else:
        raise AssertionError("a string exit code was accepted")
    assert m.load_cases(tmp_path / "none") == {}  # no cases files yet: an empty table
