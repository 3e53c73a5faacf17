"""examples/: each notebook is committed without outputs and runs from top to bottom in a fresh
kernel of this environment (nbclient; any cell error fails the test), with its figures inline."""

import json
import pathlib

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")
pytest.importorskip("pandas")
pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def notebook_path(repo):
    return repo / "examples" / "tank_field.ipynb"


def test_notebooks_are_committed_without_outputs(repo):
    books = sorted((repo / "examples").glob("*.ipynb"))
    assert books, "no notebook in examples/"
    for path in books:
        nb = nbformat.read(path, as_version=4)
        nbformat.validate(nb)
        for i, cell in enumerate(nb.cells):
            if cell.cell_type == "code":
                assert cell.outputs == [] and cell.execution_count is None, f"{path.name}: cell {i} has outputs"


def test_tank_field_notebook_runs_to_the_selected_plan(notebook_path, tmp_path, monkeypatch):
    out = tmp_path / "out"
    monkeypatch.setenv("RISKPLAN_EXAMPLE_RUNS", "4")  # few runs: the pipeline's code paths, in seconds
    monkeypatch.setenv("RISKPLAN_EXAMPLE_OUT", str(out))
    monkeypatch.setenv("MPLBACKEND", "agg")  # what a headless user has; the notebook asks for inline itself
    nb = nbformat.read(notebook_path, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=240, kernel_name="python3",
                                     resources={"metadata": {"path": str(notebook_path.parent)}})
    client.execute()  # raises CellExecutionError on the first failing cell

    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    images = [o for o in outputs if o.output_type in ("execute_result", "display_data") and "image/png" in o.data]
    # The sweep, five of the report's figures and the runs of the selected plan, drawn inline.
    assert len(images) == 7
    frames = [o for o in outputs if o.output_type == "execute_result" and "text/html" in o.data
              and "<table" in o.data["text/html"]]
    assert len(frames) == 3  # the plans, the candidates, the runs
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assessment = json.loads((out / "assessment.json").read_text())
    chosen = assessment["selection"]["chosen"]
    assert f"selected {chosen} " in text
    assert sorted(p.name for p in (out / "selected").iterdir()) == [f"{chosen}.plan.json", f"waypoints_{chosen}.yaml"]
    plans_table = frames[0].data["text/plain"]
    assert all(pid in plans_table for pid in assessment["plans"])
