"""The schema as documents: the JSON Schema of the scenario file (``scenarios/scenario.schema.json``),
what a key expects in words (for error messages and the key reference), and the key reference
table of ``scenarios/README.md``. All of it is generated from the pydantic models."""

from __future__ import annotations

import copy
import functools
import json
from typing import Any, Dict, List, Optional, Sequence, Tuple

import yaml
from pydantic.json_schema import GenerateJsonSchema

from riskplan.scenario.base import NAME_PATTERN
from riskplan.scenario.document import Scenario

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"


class _Generator(GenerateJsonSchema):
    """pydantic's JSON Schema without the titles it makes up from field names."""

    def generate(self, schema, mode="validation"):
        out = super().generate(schema, mode=mode)
        _drop_titles(out)
        return {"$schema": SCHEMA_DIALECT, "title": "riskplan scenario", **out}


def _drop_titles(node: Any) -> None:
    if isinstance(node, dict):
        node.pop("title", None)
        for k, v in node.items():
            if k in ("properties", "$defs"):
                for x in v.values():
                    _drop_titles(x)
            elif k != "default":
                _drop_titles(v)
    elif isinstance(node, list):
        for x in node:
            _drop_titles(x)


@functools.lru_cache(maxsize=1)
def _schema() -> Dict[str, Any]:
    return Scenario.model_json_schema(schema_generator=_Generator)


def json_schema() -> Dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a scenario file."""
    return copy.deepcopy(_schema())


def json_schema_text() -> str:
    """:func:`json_schema` as the text of ``scenarios/scenario.schema.json``."""
    return json.dumps(_schema(), indent=2, ensure_ascii=False) + "\n"


def resolve(node: Dict[str, Any]) -> Dict[str, Any]:
    """``node`` with a ``$ref`` to ``#/$defs/...`` followed."""
    while "$ref" in node:
        node = _schema()["$defs"][node["$ref"].rsplit("/", 1)[-1]]
    return node


def _num(x: float) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


def describe(node: Dict[str, Any]) -> str:
    """What a value of this (sub)schema must be, in words: ``a number > 0``, ``one of 'x', 'y'``."""
    node = resolve(node)
    if "const" in node:
        c = node["const"]
        return repr(c) if isinstance(c, str) else str(c)
    if "enum" in node:
        return "one of " + ", ".join(repr(c) if isinstance(c, str) else str(c) for c in node["enum"])
    alts = node.get("oneOf") or node.get("anyOf")
    if alts is not None:
        if "discriminator" in node:
            tag = node["discriminator"]["propertyName"]
            return f"a mapping with {tag!r} one of " + ", ".join(repr(k) for k in tags(node))
        rest = [a for a in alts if a.get("type") != "null"]
        if len(rest) < len(alts):
            return " or ".join(describe(a) for a in rest) + " or null"
        if len(rest) == 2 and resolve(rest[1]).get("type") == "array":
            return f"{describe(rest[0])}, or a non-empty list of such mappings"
        return " or ".join(describe(a) for a in rest)
    t = node.get("type")
    if t in ("number", "integer"):
        what = "an integer" if t == "integer" else "a number"
        lo, lo_open = (node["exclusiveMinimum"], True) if "exclusiveMinimum" in node else (node.get("minimum"), False)
        hi, hi_open = (node["exclusiveMaximum"], True) if "exclusiveMaximum" in node else (node.get("maximum"), False)
        if lo is not None and hi is not None:
            return f"{what} in {'(' if lo_open else '['}{_num(lo)}, {_num(hi)}{')' if hi_open else ']'}"
        if lo is not None:
            return f"{what} {'>' if lo_open else '>='} {_num(lo)}"
        if hi is not None:
            return f"{what} {'<' if hi_open else '<='} {_num(hi)}"
        return what
    if t == "boolean":
        return "true or false"
    if t == "string":
        if node.get("pattern") == NAME_PATTERN:
            return "a name of letters, digits, '_' and '-' starting with a letter"
        return "a non-empty string" if "pattern" in node else "a string"
    if t == "array":
        if "prefixItems" in node:
            items = [describe(x) for x in node["prefixItems"]]
            n = len(items)
            if all(x == "a number" for x in items):
                return f"a list of {n} numbers"
            if len(set(items)) == 1:
                return f"a list of {n} values, each {items[0]}"
            return f"a list of {n} values: " + ", ".join(items)
        lo, hi = node.get("minItems", 0), node.get("maxItems")
        n = f" of {lo} to {hi}" if lo and hi else f" of at least {lo}" if lo else ""
        return f"a list{n} (each {describe(node['items'])})"
    if t == "object":
        return "a mapping with keys " + ", ".join(node.get("properties", {}))
    return "a value"


def tags(node: Dict[str, Any]) -> List[str]:
    """The tags of a discriminated union in the order of its alternatives."""
    by_ref = {v: k for k, v in node["discriminator"]["mapping"].items()}
    return [by_ref[a["$ref"]] for a in node["oneOf"]]


def locate(loc: Sequence[Any], data: Any) -> Tuple[Tuple[Any, ...], Optional[Dict[str, Any]], Optional[Dict[str, Any]]]:
    """Follow a pydantic error location through the schema and the data.

    Returns the key path of the file (union tags dropped: a pattern's kind, a survey's
    one-or-list), the schema of the value there (None past the schema, e.g. an unknown key) and
    the schema of the mapping or list that holds it."""
    node: Optional[Dict[str, Any]] = _schema()
    parent: Optional[Dict[str, Any]] = None
    raw = data
    path: List[Any] = []
    i = 0
    while node is not None and i < len(loc):
        node = resolve(node)
        alts = node.get("oneOf") or node.get("anyOf")
        if alts is not None:
            if "discriminator" in node:  # a tagged union: pydantic's location names the tag
                mapping = node["discriminator"]["mapping"]
                if loc[i] not in mapping:
                    break
                node, i = {"$ref": mapping[loc[i]]}, i + 1
                continue
            rest = [a for a in alts if a.get("type") != "null"]
            if len(rest) == 1:  # an optional value: its own schema
                node = rest[0]
                continue
            if loc[i] in ("one", "list"):  # a survey, or a list of them
                i += 1
                if i == len(loc):  # the value itself is wrong: say what either form must be
                    break
                node = rest[0] if loc[i - 1] == "one" else rest[1]
                continue
            break
        key = loc[i]
        i += 1
        path.append(key)
        parent = node
        if node.get("type") == "object" or "properties" in node:
            node = node.get("properties", {}).get(key)
            raw = raw.get(key) if isinstance(raw, dict) else None
        elif node.get("type") == "array" and isinstance(key, int):
            pre = node.get("prefixItems")
            node = (pre[key] if key < len(pre) else None) if pre is not None else node.get("items")
            raw = raw[key] if isinstance(raw, list) and 0 <= key < len(raw) else None
        else:
            node = None
    path.extend(loc[i:])
    return tuple(path), (resolve(node) if node is not None else None), parent


def _default_text(prop: Dict[str, Any], required: bool) -> str:
    if required:
        return "required"
    if "default" not in prop:
        return "null"
    v = prop["default"]
    if v is None:
        return "null"
    if isinstance(v, dict):
        return "see below"
    return "`" + yaml.safe_dump(v, default_flow_style=True, width=10_000).strip().replace("\n...", "").strip() + "`"


def _cell(text: str) -> str:
    return text.replace("|", "/")


class _Rows:
    """The rows of the key reference, each mapping or union documented once."""

    def __init__(self):
        self.rows: List[Tuple[str, str, str, str]] = []
        self.seen: Dict[Any, str] = {}

    def add(self, key: str, expected: str, default: str, meaning: str) -> None:
        self.rows.append((key, expected, default, meaning))

    def value(self, key: str, prop: Dict[str, Any], required: bool) -> None:
        """One key and, below it, the keys of the mapping(s) it holds."""
        node = resolve(prop)
        meaning = prop.get("description", "")
        default = _default_text(prop, required)
        alts = node.get("oneOf") or node.get("anyOf")
        if alts is not None and "discriminator" not in node:
            rest = [a for a in alts if a.get("type") != "null"]
            if len(rest) == 2 and resolve(rest[1]).get("type") == "array":  # one mapping or a list of them
                self.add(key, describe(prop), default, meaning)
                self.union(key, resolve(rest[0]))
                return
        if node.get("type") == "array" and "items" in node and "prefixItems" not in node:
            item = resolve(node["items"])
            if item.get("type") == "object" or "discriminator" in item:
                lo = node.get("minItems", 0)
                self.add(key + "[]", f"a list of at least {lo}" if lo else "a list", default, meaning)
                self.nested(key + "[]", item)
                return
        if node.get("type") == "object" or "discriminator" in node:
            self.add(key, "a mapping" if "discriminator" not in node else describe(node), default, meaning)
            self.nested(key, node)
            return
        self.add(key, describe(prop), default, meaning)

    def nested(self, key: str, node: Dict[str, Any]) -> None:
        ident = json.dumps(node, sort_keys=True)
        if ident in self.seen:
            self.add(key + ".*", "the keys of " + f"`{self.seen[ident]}`", "", "as there")
            return
        self.seen[ident] = key
        if "discriminator" in node:
            self.union(key, node)
        else:
            self.mapping(key, node)

    def mapping(self, key: str, node: Dict[str, Any], skip: Sequence[str] = ()) -> None:
        req = set(node.get("required", ()))
        for name, prop in node.get("properties", {}).items():
            if name not in skip:
                self.value(f"{key}.{name}" if key else name, prop, name in req)

    def union(self, key: str, node: Dict[str, Any]) -> None:
        """A tagged union: its tag, the keys all variants share, then each variant's own keys."""
        tag = node["discriminator"]["propertyName"]
        variants = [(t, resolve({"$ref": node["discriminator"]["mapping"][t]})) for t in tags(node)]
        first = variants[0][1]
        shared = [k for k in first.get("properties", {}) if k != tag and all(
            v.get("properties", {}).get(k) == first["properties"][k]
            and (k in v.get("required", ())) == (k in first.get("required", ())) for _, v in variants)]
        self.add(f"{key}.{tag}", "one of " + ", ".join(repr(t) for t, _ in variants), "required",
                 "selects the variant: " + ", ".join(t for t, _ in variants))
        req = set(first.get("required", ()))
        for k in shared:
            self.value(f"{key}.{k}", first["properties"][k], k in req)
        for t, v in variants:
            self.mapping(f"{key}({t})", v, skip=[tag, *shared])


def schema_reference() -> str:
    """Markdown table of every key: path, expectation, default and meaning (generated from the
    models, as ``scenarios/README.md`` shows it)."""
    rows = _Rows()
    rows.mapping("", _schema())
    out = ["| key | expected | default | meaning |", "|---|---|---|---|"]
    for k, e, d, m in rows.rows:
        out.append(f"| `{k}` | {_cell(e)} | {_cell(d)} | {_cell(m)} |")
    return "\n".join(out) + "\n"
