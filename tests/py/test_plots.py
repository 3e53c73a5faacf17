"""Figures: what is drawn is the sweep's data, files are written whole."""

import os

import pytest

import riskplan
from riskplan.plots import plot_sweep



@pytest.fixture(scope="module")
def tank_sweep(tank_field):
    return riskplan.sweep(tank_field, samples=100, gamma_range=(0.4, 1.0), seed=1)


def test_sweep_figure_draws_each_candidates_certainty_equivalents(tank_sweep, tmp_path):
    out = tmp_path / "sweep.png"
    fig = plot_sweep(tank_sweep, out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ax, bx, px = fig.axes
    lines = [l for l in ax.get_lines() if l.get_marker() == "o"]
    assert len(lines) == len(tank_sweep.candidates) >= 3
    for line, c in zip(lines, tank_sweep.candidates):
        pts = sorted(zip(c.gammas, c.certainty_equivalents))
        assert list(line.get_xdata()) == [g for g, _ in pts]
        assert list(line.get_ydata()) == [ce for _, ce in pts]
        assert line.get_label().startswith(f"{c.id}: E[C] ")
    # Right panel: one bar per candidate at its expected cost, goal probabilities on the twin axis.
    assert [b.get_height() for b in bx.patches] == [c.expected_cost for c in tank_sweep.candidates]
    assert list(px.get_lines()[0].get_ydata()) == [c.goal_probability for c in tank_sweep.candidates]
    # The risk-neutral candidate holds gamma = 1, where its certainty equivalent is its expected cost.
    p1 = tank_sweep.candidates[0]
    assert max(p1.gammas) == pytest.approx(max(tank_sweep.gammas))


def test_a_failed_figure_write_keeps_the_old_file(tank_sweep, tmp_path, monkeypatch):
    out = tmp_path / "sweep.png"
    out.write_bytes(b"earlier figure")

    def fail(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        plot_sweep(tank_sweep, out)
    assert out.read_bytes() == b"earlier figure"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sweep.png"]


def test_cli_sweep_plot(tank_field, tmp_path):
    import subprocess
    import sys

    out = tmp_path / "s.svg"
    p = subprocess.run([sys.executable, "-m", "riskplan", "sweep", *tank_field, "--samples", "30", "--gamma-seed", "3",
                        "--plot", str(out)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert f"figure: {out}" in p.stdout
    assert out.read_text().lstrip().startswith(("<?xml", "<svg"))


def test_a_figure_in_a_missing_folder_names_the_users_path(tank_sweep, tmp_path):
    out = tmp_path / "no-such-folder" / "sweep.png"
    with pytest.raises(OSError, match=f"cannot write the figure {out}"):
        plot_sweep(tank_sweep, out)


def test_the_cost_axes_carry_the_cost_unit(tank_sweep):
    # The shipped example's files state no unit; a riskplan model's say minutes.
    assert tank_sweep.cost_unit_s is None
    ax, bx, _ = plot_sweep(tank_sweep).axes
    assert ax.get_ylabel() == "certainty equivalent of the optimal plan (cost units of the model)"
    assert bx.get_ylabel().startswith("expected cost (cost units of the model;")
    ax, bx, _ = plot_sweep(tank_sweep, cost_unit="min").axes
    assert ax.get_ylabel().endswith("(min)") and bx.get_ylabel().startswith("expected cost (min;")
    assert ax.get_lines()[0].get_label().startswith(f"P1: E[C] {tank_sweep.candidates[0].expected_cost:.4g} min,")
