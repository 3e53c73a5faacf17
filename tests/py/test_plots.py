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


# --- every plot function leaves the user's backend alone and draws on the Axes it is given -----------


@pytest.fixture(scope="module")
def small_results(small_pipeline):
    """From the small pipeline: a sweep of its model, a simulation with histories of its selected
    plan, an edge calibration, and the report's data with that calibration."""
    import dataclasses

    from riskplan import _core, calibrate, report, simulate

    sc, result = small_pipeline
    sweep = riskplan.sweep([f"{result.out_dir}/model/domain.pddl", f"{result.out_dir}/model/problem.pddl"],
                           samples=20, seed=4)
    data = report.load(result.db)
    chosen = next(p for p in data.plans if p.plan_id == result.selection["chosen"])
    sim = simulate.simulate(sc, chosen.trajectory_path, runs=3, seed=3, workers=1, history_runs=[0, 1])
    cal = calibrate.calibrate(sc, f"{result.out_dir}/model", runs=3, seed=5)
    return {"scenario": riskplan.scenario.load(sc), "sweep": sweep, "sim": sim, "cal": cal,
            "trajectory": _core.motion.Trajectory.load(chosen.trajectory_path),
            "data": dataclasses.replace(data, calibration=cal)}


@pytest.fixture
def svg_backend():
    """The user's choice of backend (svg: not the default of a headless process)."""
    import matplotlib

    before = matplotlib.get_backend()
    matplotlib.use("svg")
    yield "svg"
    matplotlib.use(before)


def test_every_plot_keeps_the_backend_and_draws_on_the_given_axes(small_results, svg_backend):
    import matplotlib
    from matplotlib.figure import Figure

    from riskplan import plots, report

    r = small_results
    sweep, sim, cal, traj, data = r["sweep"], r["sim"], r["cal"], r["trajectory"], r["data"]
    # name -> (draw into ax, what the first panel must then hold)
    one_panel = {
        "plot_sweep": (lambda ax: plots.plot_sweep(sweep, ax=ax), lambda ax: len(ax.get_lines()) == len(sweep.candidates)),
        "plot_runs": (lambda ax: plots.plot_runs(sim, traj, scenario=r["scenario"], ax=ax),
                      lambda ax: len(ax.get_lines()) == 1 + len(sim.histories) and len(ax.patches) == 2),
        "plot_reliability": (lambda ax: plots.plot_reliability(cal, ax=ax),
                             lambda ax: len(ax.collections[-1].get_offsets()) == cal.summary.flown),
    }
    for name in ("plot_exec_time", "plot_map", "plot_gamma", "plot_predicted", "plot_calibration",
                 "plot_edge_calibration"):
        fn = getattr(report, name)
        one_panel[name] = ((lambda fn: lambda ax: fn(data, ax=ax))(fn), lambda ax: ax.has_data())
    assert set(one_panel) >= {n for n in dir(plots) if n.startswith("plot_")}
    assert set(one_panel) >= {n for n in report.__all__ if n.startswith("plot_")}
    for name, (draw, holds) in one_panel.items():
        new = draw(None)
        assert isinstance(new, Figure) and new.axes, name
        assert new.canvas.manager is None, f"{name}: a pyplot-managed figure"  # never registered with pyplot
        fig = Figure()
        ax = fig.add_subplot()
        assert draw(ax) is fig, name
        assert holds(ax), name
        assert matplotlib.get_backend() == svg_backend, f"{name} changed the backend"
    # The two-panel plots draw both panels into a pair of Axes.
    fig = Figure()
    a, b = fig.subplots(1, 2)
    assert plots.plot_sweep(sweep, ax=(a, b)) is fig
    assert [p.get_height() for p in b.patches] == [c.expected_cost for c in sweep.candidates]
    fig = Figure()
    a, b = fig.subplots(1, 2)
    assert plots.plot_runs(sim, traj, ax=[a, b]) is fig
    assert len(b.get_lines()) >= len(sim.histories)
    with pytest.raises(ValueError, match="ax: expected one matplotlib Axes or a pair"):
        plots.plot_sweep(sweep, ax=(a, b, a))
    assert matplotlib.get_backend() == svg_backend
