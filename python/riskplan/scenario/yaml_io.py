"""Reading and writing scenario files: YAML with the position of every key, validation by the
pydantic models, and every problem turned into one :class:`ScenarioError` that names the file,
line and column, the key path, the bad value and what was expected."""

from __future__ import annotations

import difflib
import os
import re
from typing import Any, Dict, List, Optional, Tuple, Union

import yaml
from pydantic import ValidationError

from riskplan._io import atomic_write_text
from riskplan.scenario import reference
from riskplan.scenario.document import SCHEMA_VERSION, Scenario
from riskplan.scenario.errors import FieldProblem, ScenarioError, key_str, shorten, show, value_at

#: Limits of a scenario file, checked before it is validated: its size (bytes), the YAML nodes it
#: expands to (an alias counted at every use, so that an alias bomb is refused before it is
#: expanded) and how deep its mappings and lists nest (aliases expanded too).
MAX_FILE_BYTES = 16 * 2**20
MAX_NODES = 1_000_000
MAX_DEPTH = 100

#: Sections a file may not have yet: what will read them (riskplan reads no such key today).
NOT_READ: Dict[str, str] = {}

#: Keys of schema version 1 that version 2 renamed or moved ("*" is any list index), with their
#: new place; and the ones it no longer reads.
RENAMED_V1 = {
    ("map", "resolution"): "map.resolution_m",
    ("roadmap", "critical_clearance"): "roadmap.critical_clearance_m",
    ("roadmap", "vehicle_radius"): "roadmap.vehicle_radius_m",
    ("roadmap", "nav_sigma"): "roadmap.nav_sigma_m",
    ("roadmap", "max_edge_length"): "roadmap.max_edge_length_m",
    ("roadmap", "unknown_hazard_length"): "roadmap.unknown_hazard_length_m",
    ("roadmap", "inspection_success_probability"): "model.inspection_success_probability",
    ("roadmap", "collision", "outcome"): "model.collision",
    ("roadmap", "collision", "recovery_cost_s"): "model.recovery_cost_s",
    ("environment", "navigation", "vertical_sigma"): "roadmap.nav_vertical_sigma_m",
    ("environment", "navigation", "correlation_time_s"):
        "roadmap.nav_correlation_length_m (a length: correlation_time_s x vehicle.slow_speed_mps)",
    ("environment", "navigation", "sigma"):
        "roadmap.nav_sigma_m (the planner's assumption; the simulated error is environment.navigation's "
        "heading_bias_sigma_rad, scale_factor_sigma and random_walk_m_per_sqrt_m)",
    ("environment", "water_density_kgm3"): "environment.water_density_kgpm3",
    ("environment", "perturbations", "*", "radius"): "environment.perturbations[].radius_m",
    ("environment", "perturbations", "*", "height"): "environment.perturbations[].height_m",
    ("vehicle", "cob_offset"): "vehicle.center_of_buoyancy_m",
    ("vehicle", "size"): "vehicle.hull_size_m",
    ("vehicle", "thrusters", "horizontal"): "vehicle.thrusters.layout (one entry per thruster)",
    ("vehicle", "thrusters", "vertical"): "vehicle.thrusters.layout (one entry per thruster)",
    ("vehicle", "thrusters", "horizontal_angle_deg"): "vehicle.thrusters.layout[].direction",
    ("vehicle", "thrusters", "max_thrust_n"): "vehicle.thrusters.curve_coefficients (the thrust curve)",
    ("motion", "margin"): "motion.margin_m",
    ("motion", "corner_radius"): "motion.corner_radius_m",
    ("motion", "max_clearance"): "motion.max_clearance_m",
    ("motion", "helix_max_expansion"): "motion.helix_max_expansion_m",
    ("mission", "targets", "*", "pattern", "radius"): "mission.targets[].pattern.radius_m",
    ("mission", "targets", "*", "pattern", "dz"): "mission.targets[].pattern.dz_m",
    ("mission", "targets", "*", "pattern", "start_angle"): "mission.targets[].pattern.start_angle_rad",
    ("assessment", "runs_per_plan"): "simulation.runs",
    ("assessment", "cvar_alpha"): "assessment.alpha",
    ("assessment", "entropy_bin_s"): "assessment.bin_width_s",
    ("assessment", "selection", "strategy"): "assessment.strategy",
}
REMOVED_V1 = [("assessment", "metrics"), ("assessment", "time_limit_s"), ("assessment", "selection", "order"),
              ("assessment", "selection", "tolerance"), ("environment", "perturbations", "*", "shape"),
              ("environment", "perturbations", "*", "radial")]

_EXPONENT = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+")


class _Where:
    """Where the data came from: the source's name and the YAML mark of each key path."""

    def __init__(self, source: str, marks: Optional[Dict[tuple, Any]]):
        self.path = source
        self.source = shorten(source)
        self.marks = marks or {}

    def position(self, path: tuple) -> Tuple[Optional[int], Optional[int]]:
        p = tuple(path)
        while True:
            m = self.marks.get(p)
            if m is not None:
                return m.line + 1, m.column + 1
            if not p:
                return None, None
            p = p[:-1]

    def error(self, path: tuple, problem: str, value: Any, expected: str, at: Optional[tuple] = None) -> ScenarioError:
        key = key_str(path)
        line, col = self.position(at if at is not None else path)
        where = self.source + (f":{line}:{col}" if line is not None else "")
        return ScenarioError(f"{where}: {shorten(key) or '(document)'}: {problem}", path=self.path, key=key,
                             line=line, column=col, value=value, expected=expected)

    def expected(self, path: tuple, value: Any, expected: str, hint: str = "") -> ScenarioError:
        problem = f"expected {expected}, got {show(value)}" + (f" ({hint})" if hint else "")
        return self.error(path, problem, value, expected)


# --- validation errors -> ScenarioError -----------------------------------------------------------


def _pick(errors: List[dict]) -> dict:
    """The error to report: the first, except that an unknown key beats a missing one in the
    same mapping (the unknown key is usually the missing one misspelt)."""
    first = errors[0]
    if first["type"] == "missing":
        for e in errors:
            if e["type"] == "extra_forbidden" and tuple(e["loc"][:-1]) == tuple(first["loc"][:-1]):
                return e
    return first




def _generic(path: tuple) -> tuple:
    return tuple("*" if isinstance(k, int) else k for k in path)


def _unknown_key(path: tuple, parent: Optional[dict], where: _Where) -> ScenarioError:
    name = path[-1]
    if len(path) == 1 and name in NOT_READ:
        return where.error(path, f"not read by this version of riskplan ({NOT_READ[name]}); remove the section",
                           name, "no such section")
    allowed = list((parent or {}).get("properties", {}))
    expected = "one of the keys " + ", ".join(allowed)
    problem = f"unknown key {show(name)}; expected {expected}"
    renamed = RENAMED_V1.get(_generic(path))
    if renamed is not None:
        problem += f" (schema 1's key, now {renamed})"
    else:
        close = difflib.get_close_matches(str(name), allowed, n=1)
        if close:
            problem += f" (did you mean {close[0]!r}?)"
    return where.error(path, problem, name, expected)


def _tagged(node: Optional[dict]) -> Optional[dict]:
    """The tagged union at ``node``: itself, or the alternative of a one-or-list union (a survey, or
    a list of surveys) that is one; None when there is none."""
    if not node:
        return None
    if "discriminator" in node:
        return node
    for alt in node.get("oneOf") or node.get("anyOf") or ():
        alt = reference.resolve(alt)
        if "discriminator" in alt:
            return alt
    return None


def _translate(exc: ValidationError, data: Any, where: _Where) -> ScenarioError:
    err = _pick(exc.errors(include_url=False))
    kind, ctx = err["type"], err.get("ctx") or {}
    path, node, parent = reference.locate(err["loc"], data)
    problem = ctx.get("error")
    if isinstance(problem, FieldProblem):
        full = path + problem.key
        if problem.problem:
            return where.error(full, problem.problem, problem.value, problem.expected)
        return where.expected(full, problem.value, problem.expected)
    if kind == "extra_forbidden":
        return _unknown_key(path, parent, where)
    if kind == "missing" and path and isinstance(path[-1], int):
        # A list one value short: the list is wrong, not a missing key.
        path = path[:-1]
        return where.expected(path, value_at(data, path), reference.describe(parent or {}))
    if kind == "missing":
        expected = reference.describe(node) if node is not None else "a value"
        return where.error(path, f"missing required key (expected {expected})", None, expected, at=path[:-1])
    if kind in ("union_tag_not_found", "union_tag_invalid"):
        node = _tagged(node)
        tag = node["discriminator"]["propertyName"] if node else "kind"
        expected = "one of " + ", ".join(repr(t) for t in reference.tags(node)) if node else "a known kind"
        if kind == "union_tag_not_found":
            return where.error(path + (tag,), f"missing required key (expected {expected})", None, expected, at=path)
        return where.expected(path + (tag,), value_at(data, path + (tag,)), expected)
    value = value_at(data, path)
    if path == ("schema_version",):
        return where.expected(path, value, f"{SCHEMA_VERSION} (the schema this riskplan reads)")
    expected = reference.describe(node) if node is not None else "a valid value"
    hint = ""
    if isinstance(value, str) and _EXPONENT.fullmatch(value.strip()) and expected.startswith(("a number", "an integer")):
        hint = ("YAML 1.1 reads a number with an exponent as a string unless it has a dot and a signed "
                "exponent: write e.g. 1.0e-3 or 1.0e+26")
    elif kind == "finite_number":
        hint = "not finite"
    return where.expected(path, value, expected, hint)


# --- schema versions ------------------------------------------------------------------------------


def _present(data: Any, pattern: tuple) -> List[tuple]:
    """The key paths of ``data`` that match ``pattern`` ("*" matches any list index)."""
    found = []

    def walk(node, i, path):
        if i == len(pattern):
            found.append(path)
            return
        k = pattern[i]
        if k == "*" and isinstance(node, list):
            for j, x in enumerate(node):
                walk(x, i + 1, path + (j,))
        elif isinstance(node, dict) and k in node:
            walk(node[k], i + 1, path + (k,))

    walk(data, 0, ())
    return found


def _pattern_str(pattern: tuple) -> str:
    return key_str(pattern).replace(".*", "[]")


def _check_version(data: dict, where: _Where) -> None:
    if data.get("schema_version") != 1 or isinstance(data.get("schema_version"), bool):
        return
    renamed = [f"{_pattern_str(pat)} -> {new}" for pat, new in RENAMED_V1.items() if _present(data, pat)]
    removed = [key_str(p) for pat in REMOVED_V1 for p in _present(data, pat)]
    targets = data.get("mission", {}).get("targets", []) if isinstance(data.get("mission"), dict) else []
    if isinstance(targets, list):
        removed += [f"mission.targets[{i}].pattern.speed_mps" for i, t in enumerate(targets)
                    if isinstance(t, dict) and isinstance(t.get("pattern"), dict)
                    and t["pattern"].get("kind") == "station" and "speed_mps" in t["pattern"]][:1]
    parts = [f"this file is schema 1; riskplan reads schema {SCHEMA_VERSION}, which renamed keys to the names "
             f"of the C++ settings"]
    if renamed:
        parts.append("renamed here: " + ", ".join(renamed))
    if removed:
        parts.append("not read any more (remove them): " + ", ".join(removed))
    parts.append(f"then set schema_version: {SCHEMA_VERSION} (scenarios/README.md lists every key)")
    raise where.error(("schema_version",), "; ".join(parts), 1, f"{SCHEMA_VERSION} (the schema this riskplan reads)")


# --- reading --------------------------------------------------------------------------------------


#: libyaml's parser where PyYAML has it (ten times faster); the same YAML 1.1 resolver and safe
#: constructor either way, so the data are the same.
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _compose(text: str, source: str) -> Tuple[Any, Dict[tuple, Any]]:
    shown = shorten(source)

    def fail(mark, what: str, expected: str) -> ScenarioError:
        line = mark.line + 1 if mark is not None else None
        col = mark.column + 1 if mark is not None else None
        where = f"{shown}:{line}:{col}" if line is not None else shown
        return ScenarioError(f"{where}: {what}", path=source, key="", line=line, column=col, value=None,
                             expected=expected)

    if len(text) > MAX_FILE_BYTES:
        raise _too_large(source, f"{len(text)} characters")
    bad = _SURROGATE.search(text)
    if bad is not None:  # libyaml reads UTF-8: a lone surrogate (from a str, never from a file) has none
        line = text.count("\n", 0, bad.start()) + 1
        col = bad.start() - text.rfind("\n", 0, bad.start())
        raise ScenarioError(f"{shown}:{line}:{col}: not valid text (the lone surrogate U+{ord(bad.group()):04X})",
                            path=source, line=line, column=col, expected="valid YAML")
    loader = _LOADER(text)
    try:
        try:
            node = loader.get_single_node()
            marks: Dict[tuple, Any] = {}
            if node is not None:
                _measure(node, fail)
                marks[()] = node.start_mark
                _walk(node, (), marks, source)
                data = loader.construct_document(node)
            else:
                data = None
        except yaml.MarkedYAMLError as e:
            if "maximum nesting depth" in (e.problem or ""):  # libyaml stops at 1000 levels
                raise fail(e.problem_mark, f"mappings and lists nest deeper than the {MAX_DEPTH} levels of a "
                                           f"scenario file (riskplan.scenario.yaml_io.MAX_DEPTH)",
                           f"at most {MAX_DEPTH} levels") from None
            what = " ".join(x for x in (e.context, e.problem) if x)
            raise fail(e.problem_mark or e.context_mark, f"YAML syntax error: {what}", "valid YAML") from None
        except yaml.reader.ReaderError as e:  # a NUL byte or another character YAML does not allow
            line = text.count("\n", 0, e.position) + 1
            col = e.position - text.rfind("\n", 0, e.position)
            char = e.character if isinstance(e.character, str) else chr(e.character)
            raise ScenarioError(f"{shown}:{line}:{col}: YAML error: the character U+{ord(char):04X} is not allowed in "
                                f"YAML ({e.reason}; remove it or write it as an escape in a double-quoted string)",
                                path=source, line=line, column=col, value=None, expected="valid YAML") from None
        except yaml.YAMLError as e:
            raise ScenarioError(f"{shown}: YAML error: {shorten(str(e))}", path=source,
                                expected="valid YAML") from None
    finally:
        loader.dispose()
    return data, marks


_SURROGATE = re.compile("[\ud800-\udfff]")


def _too_large(source: str, size: str) -> ScenarioError:
    return ScenarioError(f"{shorten(source)}: the file is larger than {MAX_FILE_BYTES} bytes ({size}), the limit "
                         f"of a scenario file (riskplan.scenario.yaml_io.MAX_FILE_BYTES)", path=source,
                         expected=f"a file of at most {MAX_FILE_BYTES} bytes")


def _children(node) -> list:
    if isinstance(node, yaml.MappingNode):
        return [x for kv in node.value for x in kv]
    return node.value


def _measure(root, fail) -> None:
    """Refuse a document that expands to more than MAX_NODES nodes, nests deeper than MAX_DEPTH or
    holds itself (an alias inside its anchor's value), before anything walks the expansion:
    composing shares an alias's node with its anchor, so this visits each node once."""
    if isinstance(root, yaml.ScalarNode):
        return
    scalar = yaml.ScalarNode
    size: Dict[int, Tuple[int, int]] = {}  # id of a collection node -> (nodes, depth) of its expansion
    ancestors = set()
    stack = [(root, False)]
    while stack:
        node, done = stack.pop()
        k = id(node)
        if done:
            n, d = 1, 0
            for c in _children(node):
                if type(c) is scalar:
                    n += 1
                else:
                    cn, cd = size[id(c)]
                    n += cn
                    d = cd if cd > d else d
            d += 1
            ancestors.discard(k)
            size[k] = (n, d)
            if n > MAX_NODES:
                raise fail(node.start_mark, f"this value expands to {n} YAML nodes (an alias counts as its anchor's "
                                            f"value at every use), more than the {MAX_NODES} of a scenario file "
                                            f"(riskplan.scenario.yaml_io.MAX_NODES)", f"at most {MAX_NODES} nodes")
            if d > MAX_DEPTH:
                raise fail(node.start_mark, f"mappings and lists nest {d} deep here (aliases expanded), deeper than "
                                            f"the {MAX_DEPTH} levels of a scenario file "
                                            f"(riskplan.scenario.yaml_io.MAX_DEPTH)", f"at most {MAX_DEPTH} levels")
            continue
        if k in size:
            continue
        ancestors.add(k)
        stack.append((node, True))
        for c in _children(node):
            if type(c) is not scalar:
                i = id(c)
                if i in ancestors:
                    raise fail(node.start_mark, "an alias here refers to a mapping or list that contains it (a "
                                                "recursive structure, which has no end)", "no recursive alias")
                if i not in size:
                    stack.append((c, False))


def _walk(node, path: tuple, marks: Dict[tuple, Any], source: str) -> None:
    if isinstance(node, yaml.MappingNode):
        seen: Dict[Any, Any] = {}
        for k, v in node.value:
            key = k.value if isinstance(k, yaml.ScalarNode) else None
            if key == "<<":
                continue
            if isinstance(k, yaml.ScalarNode) and k.tag != "tag:yaml.org,2002:str":
                # 1, 1.5, true, ~ as keys: YAML reads them as numbers, booleans and null, not names.
                line, col = k.start_mark.line + 1, k.start_mark.column + 1
                kind = k.tag.rsplit(":", 1)[-1]
                what = {"int": "an integer", "float": "a number", "bool": "a boolean", "null": "null",
                        "timestamp": "a date"}.get(kind, f"a {kind}")
                ks = key_str(path)
                raise ScenarioError(f"{shorten(source)}:{line}:{col}: {shorten(ks) or '(document)'}: expected a key that "
                                    f"is a name, got {shorten(repr(key), 80)}, which YAML reads as {what} (quote it "
                                    f"if it is meant)", path=source, key=ks, line=line, column=col, value=key,
                                    expected="a key that is a name")
            if key in seen:
                line = k.start_mark.line + 1
                ks = key_str(path + (key,))
                raise ScenarioError(f"{shorten(source)}:{line}:{k.start_mark.column + 1}: {shorten(ks)}: duplicate key "
                                    f"(first given on line {seen[key].line + 1})", path=source, key=ks,
                                    line=line, column=k.start_mark.column + 1, value=key,
                                    expected="each key once")
            seen[key] = k.start_mark
            marks[path + (key,)] = k.start_mark
            _walk(v, path + (key,), marks, source)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            marks[path + (i,)] = item.start_mark
            _walk(item, path + (i,), marks, source)


def _measure_data(data: Any, where: _Where) -> None:
    """MAX_NODES and MAX_DEPTH for plain data (a structure that holds itself exceeds MAX_NODES)."""
    stack = [(data, (), 0)]
    count = 0
    while stack:
        v, path, depth = stack.pop()
        count += 1
        if count > MAX_NODES:
            raise where.error(path, f"the data has more than {MAX_NODES} values, the limit of a scenario "
                                    f"(riskplan.scenario.yaml_io.MAX_NODES)", None, f"at most {MAX_NODES} values")
        if isinstance(v, dict):
            items = [(path + (k,), x) for k, x in v.items()]
        elif isinstance(v, (list, tuple)):
            items = [(path + (i,), x) for i, x in enumerate(v)]
        else:
            continue
        if depth >= MAX_DEPTH:
            raise where.error(path, f"mappings and lists nest deeper than the {MAX_DEPTH} levels of a scenario "
                                    f"(riskplan.scenario.yaml_io.MAX_DEPTH)", None, f"at most {MAX_DEPTH} levels")
        stack.extend((x, k, depth + 1) for k, x in items)


def from_dict(data: Any, *, source: Optional[str] = None, base_dir: Optional[str] = None,
              _marks: Optional[Dict[tuple, Any]] = None) -> Scenario:
    """Validate plain data (as read from YAML) into a :class:`Scenario`.

    ``base_dir`` is the folder relative mesh paths are resolved against (default: the current
    folder).

    Raises
    ------
    ScenarioError
        On the first violation of the schema, naming the key path, value and expectation.
    """
    where = _Where(source or "<dict>", _marks)
    base = base_dir if base_dir is not None else os.getcwd()
    if _marks is None:  # data not read by loads(): the limits of a file hold for it too
        _measure_data(data, where)
    if not isinstance(data, dict):
        what = " (the document is empty)" if data is None else ""
        raise where.expected((), data, "a mapping with the scenario's sections" + what)
    _check_version(data, where)
    for name in NOT_READ:
        if name in data:
            raise _unknown_key((name,), None, where)
    try:
        s = Scenario.model_validate(data, context={"base_dir": base})
    except ValidationError as e:
        raise _translate(e, data, where) from None
    s._source = source
    s._base_dir = base
    return s


def loads(text: str, *, source: str = "<string>", base_dir: Optional[str] = None) -> Scenario:
    """Read a scenario from YAML text (``source`` names it in error messages)."""
    data, marks = _compose(text, source)
    return from_dict(data, source=source, base_dir=base_dir, _marks=marks)


def load(path: Union[str, os.PathLike]) -> Scenario:
    """Read and validate the scenario file ``path``.

    Raises
    ------
    ScenarioError
        For a file that does not follow the schema, is not valid YAML or UTF-8, or is over a limit
        (MAX_FILE_BYTES, MAX_NODES, MAX_DEPTH) (also a ValueError).
    OSError
        When the file cannot be read.
    """
    p = os.fsdecode(os.fspath(path))
    shown = shorten(p)
    with open(p, "rb") as f:
        raw = f.read(MAX_FILE_BYTES + 1)  # no more: /dev/zero is a file too
        size = os.fstat(f.fileno()).st_size
    if len(raw) > MAX_FILE_BYTES:
        raise _too_large(p, f"{size} bytes" if size > MAX_FILE_BYTES else "reading stopped there")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        start = raw.rfind(b"\n", 0, e.start) + 1
        line = raw.count(b"\n", 0, e.start) + 1
        col = len(raw[start:e.start].decode("utf-8", "replace")) + 1
        raise ScenarioError(f"{shown}:{line}:{col}: not UTF-8 text (the byte 0x{raw[e.start]:02x}); a scenario file is "
                            "UTF-8", path=p, line=line, column=col, value=None,
                            expected="UTF-8 text") from None
    return loads(text, source=p, base_dir=os.path.dirname(os.path.abspath(p)))


# --- writing --------------------------------------------------------------------------------------


def dumps(scenario: Scenario) -> str:
    """The scenario as YAML text (what :func:`dump` writes)."""
    header = f"# riskplan scenario (schema {SCHEMA_VERSION}); keys and defaults: scenarios/README.md\n"
    return header + yaml.safe_dump(scenario.to_dict(), sort_keys=False, default_flow_style=None,
                                   allow_unicode=True, width=100)


def dump(scenario: Scenario, path: Union[str, os.PathLike]) -> None:
    """Write ``scenario`` to ``path`` as YAML, atomically (``riskplan._io.atomic_write_text``).
    ``load(path)`` gives back an equal scenario. Relative mesh paths are rewritten for the new
    folder when it differs from the scenario's own."""
    p = os.path.abspath(os.fspath(path))
    folder = os.path.dirname(p)
    s = scenario
    if scenario.base_dir and os.path.abspath(scenario.base_dir) != folder:
        s = _rebase_meshes(scenario, scenario.base_dir, folder)
    atomic_write_text(p, dumps(s))


def _rebase_meshes(s: Scenario, old: str, new: str) -> Scenario:
    def fix(o):
        if o.kind == "mesh" and not os.path.isabs(o.dimensions.path):
            rel = os.path.relpath(os.path.join(old, o.dimensions.path), new)
            return o.model_copy(update={"dimensions": o.dimensions.model_copy(update={"path": rel})})
        if o.kind == "composite":
            return o.model_copy(update={"parts": tuple(fix(c) for c in o.parts)})
        return o

    scene = s.scene.model_copy(update={"objects": tuple(fix(o) for o in s.scene.objects)})
    out = s.model_copy(update={"scene": scene})
    out._source = s.source
    out._base_dir = new
    return out
