"""Bad scenario files (issue 18): size, alias and nesting limits, bytes YAML or UTF-8 refuse, long
names echoed, --plot names, and every numeric setting tried with NaN, infinity, -1 and 0. The cases
are declared in cases_scenario.py (the docs' table); each test runs its case and asserts the exit
code and the message it declares."""

import copy
import math
import os
import pathlib
import subprocess
import sys

import pytest
import yaml

from cases_scenario import CASES
from riskplan import cli
from riskplan import scenario as S
from riskplan.scenario import reference, yaml_io
from riskplan.scenario.errors import key_str

REPO = pathlib.Path(__file__).resolve().parents[3]
SHIPPED = REPO / "scenarios" / "tank_field.yaml"
BY_ID = {c["id"]: c for c in CASES}


def _shipped_text() -> str:
    return SHIPPED.read_text(encoding="utf-8")


def _scenario_file(tmp_path, text, name="bad.yaml"):
    """A scenario file in the shipped scenario's folder layout (its meshes resolve) with ``text``."""
    p = tmp_path / name
    if isinstance(text, bytes):
        p.write_bytes(text)
    else:
        p.write_text(text, encoding="utf-8")
    return p


def _map(path, tmp_path):
    return ["map", os.fsdecode(path), "--out", str(tmp_path / "map.ot")]


def _bomb_text():
    """Billion laughs: nine levels of ten aliases each (10^9 'lol's when expanded)."""
    lines = ["a1: &a1 [" + ", ".join(["lol"] * 10) + "]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(2, 10)]
    return "\n".join(lines) + "\n"


def _bomb(tmp_path):
    return _map(_scenario_file(tmp_path, _bomb_text()), tmp_path)


def _deep_aliases(tmp_path):
    lines = ["a0: &a0 [1]"] + [f"a{i}: &a{i} [*a{i - 1}]" for i in range(1, 201)]
    return _map(_scenario_file(tmp_path, "\n".join(lines) + "\n"), tmp_path)


def _not_utf8_name(tmp_path):
    name = os.fsdecode(b"bad\xffname.yaml")
    p = _scenario_file(tmp_path, _shipped_text().replace("\nmission:", "\nmision: 1\nmission:", 1), name)
    return _map(p, tmp_path)


def _with(text_edit):
    return lambda tmp_path: _map(_scenario_file(tmp_path, text_edit(_shipped_text())), tmp_path)


def _set_key(section, key, value):
    """The shipped scenario with ``section.key: value`` (the section's mapping gets the key)."""
    def edit(text):
        data = yaml.safe_load(text)
        data.setdefault(section, {})[key] = value
        return yaml.safe_dump(data, sort_keys=False)
    return edit


def _long_domain_name(tmp_path):
    src = REPO / "scenarios" / "planning" / "tank_field"
    problem = (src / "problem.pddl").read_text().replace("(:domain tank-field)", "(:domain tank-field" + "x" * 1_000_000 + ")")
    (tmp_path / "problem.pddl").write_text(problem)
    return ["solve", str(src / "domain.pddl"), str(tmp_path / "problem.pddl"), "--gamma", "0.8"]


BUILDERS = {
    "yaml-alias-bomb": _bomb,
    "yaml-recursive-alias": lambda t: _map(_scenario_file(t, "name: x\na: &x [1, *x]\n"), t),
    "yaml-nested-100000-deep": lambda t: _map(_scenario_file(t, "name: " + "[" * 100000 + "]" * 100000 + "\n"), t),
    "yaml-nested-by-aliases": _deep_aliases,
    "yaml-nul-byte": _with(lambda s: s.replace("\nmission:", "\nx: \"a\x00b\"\nmission:", 1)),
    "yaml-control-character": _with(lambda s: "# bell \x07\n" + s),
    "yaml-non-string-key": _with(lambda s: s.replace("\nmission:", "\nmission:\n  true: 1", 1)),
    "scenario-not-utf8": lambda t: _map(_scenario_file(t, b"description: caf\xe9\n" + _shipped_text().encode()), t),
    "scenario-file-name-not-utf8": _not_utf8_name,
    "scenario-too-large": lambda t: _map(_scenario_file(t, "#" + "x" * (17 * 2**20) + "\n" + _shipped_text()), t),
    "scenario-dev-zero": lambda t: _map("/dev/zero", t),
    "scenario-long-key-echo": _with(lambda s: s.replace("\nmission:", "\n? " + "k" * 1_000_000 + "\n: 1\nmission:", 1)),
    "ppddl-long-name-echo": _long_domain_name,
    "plot-to-folder": lambda t: ["simulate", str(SHIPPED), "--trajectory", str(t / "P1.json"), "--plot", str(t)],
    "plot-unknown-suffix": lambda t: ["sweep", "d.ppddl", "p.ppddl", "--plot", "fig.tmp"],
    "sweep-samples-1e9": _with(_set_key("sweep", "samples", 1_000_000_000)),
    "history-rate-1e9": _with(_set_key("simulation", "history_rate_hz", 1e9)),
}


@pytest.mark.parametrize("case", [c for c in CASES if c["id"] in BUILDERS], ids=lambda c: c["id"])
def test_cli_case(case, tmp_path, capsys):
    """The command of each case fails with the declared exit code and message, in one line on
    stderr that names the file (no traceback, no whole echo of a long input)."""
    argv = BUILDERS[case["id"]](tmp_path)
    try:
        code = cli.main(argv)
    except SystemExit as e:  # usage errors: argparse exits
        code = e.code
    err = capsys.readouterr().err
    assert code == case["exit"], err[:2000]
    assert case["message"] in err, err[:2000]
    assert "Traceback" not in err and len(err) < 2000, err[:2000]
    if case["exit"] == 4 and argv[0] == "map":
        assert err.startswith("riskplan: error: ") and err.count("\n") == 1
        shown = os.fsdecode(argv[1]).encode("utf-8", "surrogateescape").decode("utf-8", "replace")
        assert shown in err  # the file is named (undecodable bytes as U+FFFD)
        assert not (tmp_path / "map.ot").exists()


def test_alias_bomb_refused_before_expansion():
    """A bomb of 10^9 expanded nodes (nine levels of ten) is refused in well under a second's worth of
    work: the count stops at the first value over MAX_NODES, at its line."""
    with pytest.raises(S.ScenarioError) as e:
        S.loads(_bomb_text(), source="bomb.yaml")
    # a6 expands to 1 + 10 (1 + 10 (...)) = 1111111 nodes: the first value over 1000000, line 6.
    assert e.value.line == 6 and "1111111 YAML nodes" in str(e.value) and str(e.value).startswith("bomb.yaml:6:")


def test_limits_admit_what_they_should():
    """The shipped scenario is far inside every limit; a document at MAX_DEPTH levels composes (and
    fails validation only for its content), one level more is refused."""
    S.load(SHIPPED)
    ok = "name: " + "[" * (yaml_io.MAX_DEPTH - 1) + "]" * (yaml_io.MAX_DEPTH - 1) + "\n"
    with pytest.raises(S.ScenarioError) as e:
        S.loads(ok, source="d.yaml")
    assert "MAX_DEPTH" not in str(e.value) and "name" in str(e.value)
    deep = "name: " + "[" * yaml_io.MAX_DEPTH + "]" * yaml_io.MAX_DEPTH + "\n"
    with pytest.raises(S.ScenarioError, match=r"^d.yaml:1:\d+: .*MAX_DEPTH"):
        S.loads(deep, source="d.yaml")


def test_lone_surrogate_in_text():
    """loads() of a str with a lone surrogate (no file has one) names the place, not a codec."""
    with pytest.raises(S.ScenarioError, match=r"^s.yaml:2:6: not valid text \(the lone surrogate U\+D800\)"):
        S.loads("name: x\nabc: \ud800\n", source="s.yaml")


def test_from_dict_limits():
    """Plain data gets the limits of a file: a list nested 100,000 deep (a RecursionError in
    validation before) and a dict that holds itself are refused naming the key path."""
    case = BY_ID["from-dict-deep"]
    deep = []
    cur = deep
    for _ in range(100_000):
        cur.append([])
        cur = cur[0]
    with pytest.raises(S.ScenarioError, match=r"^<dict>: scene\[0\]") as e:
        S.from_dict({"name": "x", "scene": deep})
    assert case["message"] in str(e.value) and len(str(e.value)) < 600
    loop = {"name": "x"}
    loop["scene"] = loop
    with pytest.raises(S.ScenarioError, match=r"^<dict>: scene\.scene") as e:
        S.from_dict(loop)
    assert case["message"] in str(e.value)
    s = S.load(SHIPPED)
    assert S.from_dict(s.to_dict(), base_dir=str(SHIPPED.parent)) == s


def test_not_utf8_file_name_in_a_real_process(tmp_path):
    """The console gets the non-UTF-8 file name as U+FFFD (no UnicodeEncodeError, no traceback)."""
    argv = _not_utf8_name(tmp_path)
    p = subprocess.run([sys.executable, "-m", "riskplan", *argv], capture_output=True, timeout=120)
    err = p.stderr.decode("utf-8")
    assert p.returncode == 4 and "bad\ufffdname.yaml" in err and "mision" in err, err
    assert "Traceback" not in err


# --- every numeric setting: NaN, infinity, -1, 0 --------------------------------------------------

#: Settings that may be negative or zero (and so have no lower bound in the definition): coordinates,
#: angles, signed offsets and coefficients (generic key paths, "*" for any list index).
SIGNED = {
    "scene.seafloor_z", "scene.objects.*.pose.*", "scene.objects.*.parts.*.pose.*",
    "scene.objects.*.parts.*.parts.*.pose.*",
    "mission.start.*", "mission.goal.*", "mission.targets.*.pattern.center.*", "mission.targets.*.pattern.dz_m",
    "mission.targets.*.pattern.start_angle_rad", "mission.targets.*.pattern.position.*",
    "routes.*.legs.*.point.*", "roadmap.critical_waypoints.*.position.*",
    "sonar.mount.offset.*", "sonar.mount.pitch_deg", "sonar.survey.pitch_deg", "sonar.survey.bounds.*",
    "sonar.survey.depths.*", "sonar.survey.points.*.*", "sonar.survey.*.bounds.*", "sonar.survey.*.depths.*",
    "sonar.survey.*.points.*.*", "sonar.survey.*.pitch_deg", "map.bounds.*",
    "vehicle.center_of_buoyancy_m.*", "vehicle.thrusters.layout.*.position_m.*",
    "vehicle.thrusters.layout.*.direction.*", "vehicle.thrusters.curve_coefficients.*",
    "environment.current.mean_mps.*",
}


def _leaves(v, path=()):
    if isinstance(v, dict):
        for k, x in v.items():
            yield from _leaves(x, path + (k,))
    elif isinstance(v, list):
        for i, x in enumerate(v):
            yield from _leaves(x, path + (i,))
    elif isinstance(v, (int, float)) and not isinstance(v, bool):
        yield path, v


def _generic(path):
    return ".".join("*" if isinstance(k, int) else str(k) for k in path)


def _set(data, path, value):
    node = data
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value


def _bounds(schema):
    """(lo, lo_open, hi, hi_open) of a numeric schema node (None where unbounded)."""
    lo, lo_open = (schema["exclusiveMinimum"], True) if "exclusiveMinimum" in schema else (schema.get("minimum"), False)
    hi, hi_open = (schema["exclusiveMaximum"], True) if "exclusiveMaximum" in schema else (schema.get("maximum"), False)
    return lo, lo_open, hi, hi_open


def _declared_valid(schema, v):
    if not math.isfinite(v):
        return False
    lo, lo_open, hi, hi_open = _bounds(schema)
    if lo is not None and (v <= lo if lo_open else v < lo):
        return False
    if hi is not None and (v >= hi if hi_open else v > hi):
        return False
    return True


def _variant(node, raw):
    """The schema of ``raw`` where ``node`` may be a union (tagged by its kind, or one-or-list)."""
    node = reference.resolve(node)
    while "oneOf" in node or "anyOf" in node:
        if "discriminator" in node:
            tag = raw[node["discriminator"]["propertyName"]]
            node = reference.resolve({"$ref": node["discriminator"]["mapping"][tag]})
            continue
        alts = [reference.resolve(a) for a in node.get("oneOf") or node["anyOf"] if a.get("type") != "null"]
        want = "array" if isinstance(raw, list) else "object" if isinstance(raw, dict) else None
        fits = [a for a in alts if (a.get("type") == want) or (want == "object" and "discriminator" in a)
                or (want is None and a.get("type") in ("number", "integer"))]
        node = fits[0]
    return node


def _schema_at(path, data):
    """The JSON Schema node of the value at ``path`` of the scenario data (the definition's bounds)."""
    node, raw = reference.json_schema(), data
    for k in path:
        node = _variant(node, raw)
        if isinstance(k, int):
            pre = node.get("prefixItems")
            node = pre[k] if pre is not None else node["items"]
        else:
            node = node["properties"][k]
        raw = raw[k]
    return _variant(node, raw)


def _numeric_settings():
    """The scenario data and one (generic key, path, schema) per generic numeric key of the shipped scenario with every default
    written out (the first list entry of each kind stands for the others)."""
    data = S.load(SHIPPED).to_dict()
    seen = {}
    for path, v in _leaves(data):
        g = _generic(path)
        if g not in seen:
            seen[g] = path
    out = []
    for g, path in seen.items():
        node = _schema_at(path, data)
        if "const" in node:  # schema_version: not a setting
            continue
        assert node is not None and node.get("type") in ("number", "integer"), (g, node)
        out.append((g, path, node))
    return data, out


def _schema_numbers(node, path, out, chain):
    """Every numeric key of the definition (all variants; a model inside itself is cut off)."""
    ref = node.get("$ref")
    if ref is not None:
        if ref in chain:
            return
        chain = chain + (ref,)
    node = reference.resolve(node)
    for alt in node.get("oneOf") or node.get("anyOf") or ():
        if alt.get("type") != "null":
            _schema_numbers(alt, path, out, chain)
    t = node.get("type")
    if t in ("number", "integer") and "const" not in node:
        out.setdefault(".".join(path), node)
    elif t == "object":
        for k, prop in node.get("properties", {}).items():
            _schema_numbers(prop, path + (k,), out, chain)
    elif t == "array":
        for item in node.get("prefixItems", ()):
            _schema_numbers(item, path + ("*",), out, chain)
        if "items" in node:
            _schema_numbers(node["items"], path + ("*",), out, chain)


def test_every_numeric_key_has_a_lower_bound_or_is_signed():
    """In the definition (every variant, not only the shipped scenario's), a numeric setting has a
    lower bound unless it is declared signed (SIGNED): no length, rate or count takes -1 or 0
    unnoticed."""
    out = {}
    _schema_numbers(reference.json_schema(), (), out, ())
    assert len(out) > 150
    unbounded = sorted(k for k, node in out.items() if _bounds(node)[0] is None and k not in SIGNED)
    assert unbounded == []
    assert sorted(SIGNED - set(out)) == []  # each declared signed key exists


_DATA, _SETTINGS = None, None


def _settings_of(section):
    global _DATA, _SETTINGS
    if _SETTINGS is None:
        _DATA, _SETTINGS = _numeric_settings()
    return _DATA, [x for x in _SETTINGS if x[1][0] == section]


SECTIONS = ("scene", "mission", "routes", "sonar", "map", "roadmap", "model", "vehicle", "sweep", "motion",
            "environment", "simulation", "assessment")


@pytest.mark.parametrize("section", SECTIONS)
def test_every_numeric_setting(section):
    """Each numeric setting of the shipped scenario (every default written out) set to NaN, infinity,
    -1 and 0 in turn: a value outside the definition's range is refused with the key's path,
    file:line and the range; a value the definition admits is accepted, or refused by a check
    between keys (also at file:line)."""
    data, settings = _settings_of(section)
    assert settings or section == "routes"
    case = BY_ID["parameter-nan-inf-negative-zero"]
    problems = []
    for g, path, node in settings:
        for v in (math.nan, math.inf, -1, 0):
            d = copy.deepcopy(data)
            _set(d, path, v)
            text = yaml.dump(d, Dumper=yaml.CSafeDumper, sort_keys=False)
            try:
                S.loads(text, source="walk.yaml", base_dir=str(SHIPPED.parent))
            except S.ScenarioError as e:
                msg = str(e)
                if not msg.startswith("walk.yaml:") or e.line is None:
                    problems.append((g, v, "no file:line", msg))
                elif not _declared_valid(node, v):
                    named = key_str(path)
                    if not (e.key == named or e.key == key_str(path[:-1]) and isinstance(path[-1], int)):
                        problems.append((g, v, f"names {e.key!r}, not {named!r}", msg))
                    elif "expected" not in msg:
                        problems.append((g, v, "no range", msg))
                    elif math.isnan(v) and case["message"] not in msg:
                        problems.append((g, v, "no value", msg))
                continue
            if not _declared_valid(node, v):
                problems.append((g, v, "accepted outside its declared range", ""))
    assert problems == []
