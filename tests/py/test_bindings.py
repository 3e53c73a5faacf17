"""The extension explains itself: riskplan._core holds one submodule per C++ module (re-exported by
riskplan.mdp, .ppddl, .mapping, .motion, .sim), every public class, function, method, property, enum
value and exception has a docstring and a signature in Python types, result types have one-line
reprs with their key figures, and the committed type stubs are what pybind11-stubgen makes of the
built extension, shipped with py.typed and good enough for mypy --strict on a script."""

import filecmp
import importlib
import inspect
import json
import math
import pathlib
import re
import subprocess
import sys
import types

import numpy as np
import pytest

import riskplan
from riskplan import _core
from riskplan._options import cpp_fields

SUBMODULES = ("mdp", "ppddl", "mapping", "motion", "sim")
REPO = pathlib.Path(__file__).resolve().parents[2]
STUBS = REPO / "python" / "riskplan" / "_core"
REGENERATE = ".venv/bin/pybind11-stubgen riskplan._core -o python --exit-code  (from the repository root, after bash scripts/setup.sh; docs/python.md, Type stubs)"
#: Dunder methods the bindings define and document (__repr__ is only checked for C++ names).
OWN_DUNDERS = {"__init__", "__str__", "__len__", "__copy__", "__deepcopy__", "__repr__"}


def public(module):
    return sorted(n for n in dir(module) if not n.startswith("_"))


def test_core_holds_only_the_five_submodules():
    assert public(_core) == sorted(SUBMODULES)
    for sub in SUBMODULES:
        mod = getattr(_core, sub)
        assert mod.__name__ == f"riskplan._core.{sub}"
        assert importlib.import_module(f"riskplan._core.{sub}") is mod
        assert mod.__doc__.startswith(f"riskplan::{sub}: ")
        for name in public(mod):
            obj = getattr(mod, name)
            if inspect.isclass(obj):
                assert obj.__module__ == mod.__name__, name
    # one name per thing: no class is bound in two submodules
    names = [n for sub in SUBMODULES for n in public(getattr(_core, sub))]
    assert len(names) == len(set(names))


@pytest.mark.parametrize("sub", SUBMODULES)
def test_public_modules_re_export_their_submodule(sub):
    mod, core = getattr(riskplan, sub), getattr(_core, sub)
    assert mod is importlib.import_module(f"riskplan.{sub}")
    assert sorted(mod.__all__) == public(core)
    for name in mod.__all__:
        assert getattr(mod, name) is getattr(core, name), name
    assert f"riskplan::{sub}" in mod.__doc__ and f"riskplan._core.{sub}" in mod.__doc__


def test_exceptions_keep_their_bases_and_attributes(tank_field):
    assert issubclass(riskplan.ppddl.ParseError, ValueError) and riskplan.ParseError is riskplan.ppddl.ParseError
    assert issubclass(riskplan.mdp.StateLimitExceeded, RuntimeError)
    assert issubclass(riskplan.mdp.SearchBudgetExceeded, RuntimeError)
    assert issubclass(riskplan.ppddl.GroundingBudgetExceeded, RuntimeError)
    assert issubclass(riskplan.mapping.FileError, OSError) and issubclass(riskplan.mapping.MapFileError, OSError)
    for name in ("MeshError", "ArtifactError", "RoadmapError"):
        assert issubclass(getattr(riskplan.mapping, name), ValueError)
    with pytest.raises(riskplan.ParseError) as e:
        riskplan.ppddl.parse_text("(define (domain d)\n  (:action)", name="bad.pddl")
    assert (e.value.file, e.value.line) == ("bad.pddl", 2) and str(e.value).startswith("bad.pddl:2:")
    assert riskplan.ppddl.ParseError("raised from Python").line == 0  # the class-level default the stubs type


def _descriptions(name, doc):
    """The text under each signature of a pybind11 docstring (one per overload)."""
    sig = re.compile(rf"^(\d+\. )?{re.escape(name)}\(")
    blocks, current = [], None
    for line in doc.splitlines():
        if sig.match(line):
            if current is not None:
                blocks.append(current)
            current = []
        elif current is not None and line.strip() and line.strip() != "Overloaded function.":
            current.append(line)
    if current is not None:
        blocks.append(current)
    if "Overloaded function." in doc:
        blocks = blocks[1:]  # the generic name(*args, **kwargs) header
    return blocks, [line for line in doc.splitlines() if sig.match(line)]


def _parameters(signature):
    """The parameter names of a pybind11 signature line, self left out."""
    inner = signature[signature.index("(") + 1:signature.rindex(")")]
    names, depth, current = [], 0, ""
    for ch in inner + ",":
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if ch == "," and depth == 0:
            name = current.split(":")[0].split("=")[0].strip().lstrip("*")
            if name and name != "self":
                names.append(name)
            current = ""
        else:
            current += ch
    return names


def _documented_parameters(block):
    """The names a NumPy-style Parameters section lists ('a, b : type' lists two)."""
    lines = [line.rstrip() for line in block]
    if "Parameters" not in lines:
        return None
    names = []
    for line in lines[lines.index("Parameters") + 2:]:
        if line in ("Returns", "Raises", "Yields", "Notes"):
            break
        if line and not line.startswith(" "):
            names += [n.strip().lstrip("*") for n in line.split(" : ")[0].split(",")]
    return names


def _check_routine(where, name, routine, problems, described=True):
    doc = routine.__doc__ or ""
    blocks, signatures = _descriptions(name, doc)
    if not signatures:
        problems.append(f"{where}: no signature in its docstring")
    if described and (not blocks or any(not b for b in blocks)):
        problems.append(f"{where}: missing description")
    for i, s in enumerate(signatures[1:] if "Overloaded function." in doc else signatures):
        if "::" in s:
            problems.append(f"{where}: C++ type in the signature {s!r}")
        params = _parameters(s)
        if described and params and i < len(blocks):
            listed = _documented_parameters(blocks[i])
            if listed is None:
                problems.append(f"{where}: parameters {params} without a NumPy-style Parameters section")
            elif sorted(listed) != sorted(params):
                problems.append(f"{where}: Parameters section lists {listed}, the signature has {params}")


def _walk(problems):
    """Every public attribute of the five submodules, and of their classes."""
    for sub in SUBMODULES:
        mod = getattr(_core, sub)
        for name in public(mod):
            obj, where = getattr(mod, name), f"{sub}.{name}"
            doc = obj.__doc__ or ""
            for cpp in ("riskplan::", "std::"):
                if cpp in doc:
                    problems.append(f"{where}: {cpp!r} in the docstring")
            if inspect.isroutine(obj):
                _check_routine(where, name, obj, problems)
                continue
            assert inspect.isclass(obj), where
            if not doc.strip():
                problems.append(f"{where}: no class docstring")
            if issubclass(obj, BaseException):
                continue
            if hasattr(obj, "__members__"):  # an enum: every value documented
                for value, (_, value_doc) in getattr(obj, "__entries").items():
                    if not value_doc:
                        problems.append(f"{where}.{value}: no docstring")
                continue
            for attr, raw in vars(obj).items():
                if attr.startswith("_") and attr not in OWN_DUNDERS:
                    continue
                # pybind11 methods sit in the class as instancemethod / staticmethod around a builtin
                member, here = getattr(raw, "__func__", raw), f"{where}.{attr}"
                if isinstance(raw, property):
                    if not (raw.__doc__ or "").strip():
                        problems.append(f"{here}: property without docstring")
                    for accessor in (raw.fget, raw.fset):
                        for s in (accessor.__doc__ or "").splitlines() if accessor else ():
                            if "::" in s:
                                problems.append(f"{here}: C++ type in {s!r}")
                    if any(c in (raw.__doc__ or "") for c in ("riskplan::", "std::")):
                        problems.append(f"{here}: C++ name in the docstring")
                elif isinstance(member, types.BuiltinFunctionType):  # a pybind11 function (not a slot wrapper)
                    _check_routine(here, attr, member, problems, described=attr != "__repr__")
                    if any(c in (member.__doc__ or "") for c in ("riskplan::", "std::")):
                        problems.append(f"{here}: C++ name in the docstring")


def test_every_public_attribute_has_a_docstring_and_python_signatures():
    problems = []
    _walk(problems)
    assert not problems, "\n".join(problems)


def test_the_walk_sees_what_it_checks():
    """The walk fails on what it must fail on (a pybind11 docstring without description, a C++ type)."""
    problems = []
    _check_routine("f", "f", type("F", (), {"__doc__": "f(self: F) -> float\n"}), problems)
    _check_routine("g", "g", type("G", (), {"__doc__": "g(self: G) -> riskplan::mdp::ExplicitMdp\n\nText.\n"}), problems)
    _check_routine("k", "k", type("K", (), {"__doc__": "k(self: K, x: dict[str, int], y_m: float = 1.0) -> None\n\n"
                                                         "Text.\n\nParameters\n----------\nx : dict\n    the x\n"}), problems)
    assert problems == ["f: missing description", "g: C++ type in the signature 'g(self: G) -> riskplan::mdp::ExplicitMdp'",
                        "k: Parameters section lists ['x'], the signature has ['x', 'y_m']"]
    assert _parameters("f(self: A, a: tuple[int, int] = (1, 2), *args, **kwargs) -> None") == ["a", "args", "kwargs"]
    overloaded = ("h(*args, **kwargs)\nOverloaded function.\n\n1. h(x: int) -> None\n\nOne.\n\n2. h(x: str) -> None\n\n")
    problems = []
    _check_routine("h", "h", type("H", (), {"__doc__": overloaded}), problems)
    assert problems == ["h: missing description"] + ["h: parameters ['x'] without a NumPy-style Parameters section"] * 2
    problems = []
    _check_routine("p", "p", type("P", (), {"__doc__": "p(x: int) -> None\n\nText.\n"}), problems)
    assert problems == ["p: parameters ['x'] without a NumPy-style Parameters section"]


def test_argument_names_are_the_cpp_names_with_units():
    m = riskplan.mapping
    assert "yaw_rad" in m.Scene.add_box.__doc__ and "z0" in m.Scene.add_seafloor.__doc__
    assert "speed_mps" in m.survey_poses.__doc__ and "ping_rate_hz" in m.survey_poses.__doc__
    assert "max_range_m" in m.OccupancyMap.insert_ping.__doc__ and "max_distance_m" in m.OccupancyMap.clearance.__doc__
    assert m.OccupancyMap(resolution_m=0.25).resolution == 0.25
    assert "options: riskplan._core.mapping.RoadmapOptions = RoadmapOptions()" in m.build_roadmap.__doc__


def test_options_reprs_list_their_fields():
    for cls in (riskplan.mdp.SolveOptions, riskplan.mdp.SearchOptions, riskplan.ppddl.GroundOptions,
                riskplan.ppddl.PlannerOptions, riskplan.mapping.RoadmapOptions, riskplan.mapping.ModelOptions,
                riskplan.mapping.SonarModel, riskplan.mapping.SensorModel, riskplan.motion.TimingOptions,
                riskplan.motion.RefineOptions, riskplan.motion.HelixSpec, riskplan.sim.SimConfig, riskplan.sim.VehicleParams,
                riskplan.sim.ThrusterParams, riskplan.sim.CurrentParams, riskplan.sim.NavigationParams,
                riskplan.sim.ControllerParams, riskplan.sim.SimOptions, riskplan.sim.Perturbation):
        obj = cls()
        text = repr(obj)
        assert text.startswith(cls.__name__ + "(") and "\n" not in text
        for name in cpp_fields(obj):
            assert f"{name}=" in text, (cls.__name__, name)
    o = riskplan.mdp.SolveOptions()
    o.gamma, o.dead_ends = 0.25, riskplan.mdp.DeadEndMode.maxprob
    assert repr(o).startswith("SolveOptions(gamma=0.25, dead_ends=<DeadEndMode.maxprob: 1>, dead_end_penalty=1000.0,")
    assert "timing=TimingOptions(max_speed_mps=0.7," in repr(riskplan.motion.RefineOptions())


def test_planning_reprs_show_the_figures(tank_field):
    planner = riskplan.ppddl.Planner.from_files(tank_field)
    s = planner.stats
    assert repr(s) == (f"<GroundStats atoms={s.atoms} relevant_atoms={s.relevant_atoms} ground_actions={s.ground_actions} "
                       f"relevant_actions={s.relevant_actions} estimated_bytes={s.estimated_bytes}>")
    r = planner.solve(0.8)
    assert repr(r).startswith(f"<PlanResult gamma=0.8 status=solved feasible=True expected_cost={r.expected_cost:.6g} "
                              f"certainty_equivalent={r.certainty_equivalent:.6g}")
    assert f" plan_length={len(r.plan)} " in repr(r)
    sweep = planner.sweep(riskplan.ppddl.sample_gammas(20, 0.4, 1.0, 1))
    assert repr(sweep).startswith(f"<SweepResult candidates={len(sweep.candidates)} infeasible_gammas=0 solve_s=")
    c = sweep.candidates[0]
    assert repr(c) == (f"<CandidatePlan id='P1' gammas=[{min(c.gammas):.4g}, {max(c.gammas):.4g}] ({len(c.gammas)}) "
                       f"expected_cost={c.expected_cost:.6g} goal_probability={c.goal_probability:.4g} "
                       f"plan_length={len(c.plan)}>")
    mdp = planner.explicit_mdp()
    assert repr(mdp) == (f"<ExplicitMdp states={mdp.num_states} choices={mdp.num_choices} "
                         f"transitions={mdp.num_transitions} initial=0>")
    o = riskplan.mdp.SolveOptions()
    o.gamma = 0.8
    exact = riskplan.mdp.solve_mdp(mdp, o)
    assert repr(exact).startswith(f"<MdpSolveResult feasible=True value_at_initial={exact.value_at_initial:.6g} bracket=[")
    assert repr(riskplan.mdp.StopReason.none) == "<StopReason.none: 0>"


def test_roadmap_and_map_reprs_count_their_parts():
    m = riskplan.mapping
    mission = m.MissionSpec((0.0, 0.0, -10.0), (30.0, 0.0, -10.0), [m.InspectionSpec("t1", (10.0, -5.0, -10.0), True, 60.0)],
                            [m.NamedWaypoint("w1", (20.0, 5.0, -10.0))])
    o = m.RoadmapOptions()
    o.unknown_space, o.find_critical = m.UnknownSpace.free, False
    occupancy = m.OccupancyMap(0.5)
    roadmap = m.build_roadmap(occupancy, mission, o)
    roadmap.actions = m.generate_model(roadmap).action_table()
    assert len(roadmap.waypoints) == 4 and len(roadmap.edges) == 6  # every pair within 40 m of empty water
    assert repr(roadmap) == f"<Roadmap waypoints=4 edges=6 critical=1 actions={len(roadmap.actions)}>"
    w = roadmap.waypoints[roadmap.find("w1")]
    assert repr(w).startswith("<RoadmapWaypoint w1 (critical) position=(20, 5, -10) clearance_m=")
    e = roadmap.edges[0]
    assert repr(e).startswith(f"<RoadmapEdge {e.a}-{e.b} length_m={e.length_m:.4g} travel_time_s={e.travel_time_s:.4g} ")
    a = roadmap.actions[roadmap.find_action("inspect-t1")]
    assert repr(a) == "<RoadmapAction inspect-t1 (inspect)>"
    assert repr(occupancy) == "<OccupancyMap resolution_m=0.5 occupied_voxels=0 free_voxels=0>"
    occupancy.insert_ping((0.25, 0.25, 0.25), np.array([[5.25, 0.25, 0.25]]), max_range_m=10.0)
    assert repr(occupancy) == f"<OccupancyMap resolution_m=0.5 occupied_voxels=1 free_voxels={occupancy.num_free}>"


def test_trajectory_repr_has_samples_duration_and_length(tmp_path):
    n, rate, speed = 5437, 10.0, 0.5
    t = [i / rate for i in range(n)]
    doc = {"format": "riskplan.trajectory", "version": 1, "plan_id": "P1", "sample_rate_hz": rate,
           "length_m": speed * t[-1], "duration_s": t[-1], "min_clearance_m": 2.5, "actions": ["move-a-b"], "t": t,
           "position": [[speed * x, 0.0, -10.0] for x in t], "velocity": [[speed, 0.0, 0.0]] * n,
           "heading": [0.0] * n, "action": [0] * n}
    tr = riskplan.motion.Trajectory.from_json(json.dumps(doc))
    assert len(tr) == n and math.isclose(tr.duration_s, 543.6)
    assert repr(tr) == "<Trajectory plan_id='P1' samples=5437 duration_s=543.6 length_m=271.8 min_clearance_m=2.5>"


def _stub_files(root):
    return sorted(p.relative_to(root).as_posix() for p in root.rglob("*.pyi"))


def test_committed_stubs_are_what_stubgen_makes_of_the_extension(tmp_path):
    out = subprocess.run([sys.executable, "-m", "pybind11_stubgen", "riskplan._core", "-o", str(tmp_path), "--exit-code"],
                         capture_output=True, text=True)
    assert out.returncode == 0, f"pybind11-stubgen failed (fix the binding, not the stub):\n{out.stderr}"
    fresh = tmp_path / "riskplan" / "_core"
    assert _stub_files(fresh) == _stub_files(STUBS) == ["__init__.pyi"] + [f"{s}.pyi" for s in sorted(SUBMODULES)]
    stale = [f for f in _stub_files(STUBS) if not filecmp.cmp(fresh / f, STUBS / f, shallow=False)]
    assert not stale, f"stale stubs {stale}: regenerate them with\n    {REGENERATE}"


def test_stubs_and_py_typed_are_installed_with_the_package():
    installed = pathlib.Path(riskplan.__file__).parent
    assert (installed / "py.typed").is_file()
    assert _stub_files(installed / "_core") == _stub_files(STUBS)
    for f in _stub_files(STUBS):
        assert filecmp.cmp(installed / "_core" / f, STUBS / f, shallow=False), f
    assert pathlib.Path(_core.__file__).suffix == ".so"  # the stub folder does not shadow the extension


def test_mypy_accepts_a_script_on_the_public_api_and_the_script_runs(tmp_path, tank_field):
    example = pathlib.Path(__file__).with_name("typed_example.py")
    out = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-incremental", "--cache-dir", str(tmp_path / "cache"),
                          str(example)], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stdout + out.stderr
    assert out.stdout.startswith("Success: no issues found in 1 source file")
    run = subprocess.run([sys.executable, str(example), *tank_field], capture_output=True, text=True, check=True)
    lines = run.stdout.splitlines()
    assert lines[0].startswith("expected cost ") and "(inspect bluerov2" in lines[0]
    assert lines[1] == "occupied voxels 1, cruise 0.50 m/s"
    assert lines[2] == "ParseError at broken.pddl:1"
