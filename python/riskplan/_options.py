"""Filling the C++ options structs from a scenario's settings, by name.

Every writable field of a ``riskplan._core`` options object is set from the scenario setting of
the same name in one of the given sections, unless the caller names it as *derived* (computed
here from other settings or arguments) or as left to the *library* (the C++ default stands). A
field that is none of these is an error: a new C++ field cannot be left out silently, and a stale
name in either list is an error too.
"""

from __future__ import annotations

import re
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Set, Union

__all__ = ["fill", "cpp_fields", "OptionsError", "scenario_keys"]

#: (C++ struct, field) -> the scenario key that filled it, or None for a derived options struct
#: (its own fields are named instead): how :func:`scenario_keys` words C++ messages.
_KEYS: Dict[tuple, Optional[str]] = {}
_FIELD = re.compile(r"\b([A-Z][A-Za-z0-9]*)\.([a-z_][a-z0-9_]*)\b(: )?")


def scenario_keys(message: str) -> str:
    """``message`` (of an error a C++ options struct raised) with each ``Struct.field`` that
    :func:`fill` filled from a scenario setting named as that setting's key
    (``RoadmapOptions.critical_clearance_m`` -> ``roadmap.critical_clearance_m``); the prefix of a
    derived struct field (``RefineOptions.timing: ``) is dropped, since its own field follows."""
    def sub(m: "re.Match") -> str:
        key = (m.group(1), m.group(2))
        if key not in _KEYS:
            return m.group(0)
        name = _KEYS[key]
        if name is None:
            return "" if m.group(3) else m.group(0)
        return name + (m.group(3) or "")
    return _FIELD.sub(sub, message)


class OptionsError(LookupError):
    """A C++ options field with no scenario setting, derived value or library default named."""


def cpp_fields(obj: Any) -> List[str]:
    """The writable fields of a pybind11 struct (its read-write properties), in definition order."""
    out = []
    for cls in reversed(type(obj).__mro__):
        for name, attr in vars(cls).items():
            if isinstance(attr, property) and attr.fset is not None and not name.startswith("_") and name not in out:
                out.append(name)
    return out


def _convert(current: Any, value: Any) -> Any:
    members = getattr(type(current), "__members__", None)
    if members is not None and isinstance(value, str):  # a pybind11 enum, named as in the scenario
        return members[value]
    if isinstance(value, tuple):
        return tuple(value)
    return value


def fill(target: Any, sections: Union[Mapping[str, Any], Sequence[Any]], *, derived: Mapping[str, Any] = None,
         library: Iterable[str] = (), validate: bool = True) -> Any:
    """Set every field of the C++ options object ``target`` and return it.

    Parameters
    ----------
    target : a ``riskplan._core`` options struct (default-constructed)
    sections : mapping of key -> pydantic model, or pydantic models
        The scenario sections whose settings fill the fields of the same name; a field found in
        more than one of them is an error (the name would be ambiguous). With their keys in the
        scenario (``{"roadmap": s.roadmap}``), an error of ``validate()`` and later ones passed
        through :func:`scenario_keys` name the scenario's key instead of the C++ field.
    derived : mapping
        Fields computed by the caller (they win over a setting of the same name).
    library : names
        Fields whose C++ default stands.
    validate : bool
        Call ``target.validate()`` at the end.

    Raises
    ------
    OptionsError
        For a field that is neither a setting, derived nor left to the library, or a derived or
        library name that is not a field.
    """
    what = type(target).__name__
    keys = list(sections.keys()) if isinstance(sections, Mapping) else [None] * len(sections)
    sections = list(sections.values()) if isinstance(sections, Mapping) else list(sections)
    derived = dict(derived or {})
    library: Set[str] = set(library)
    fields = cpp_fields(target)
    stale = sorted((set(derived) | library) - set(fields))
    if stale:
        raise OptionsError(f"{what}: no such field(s) {', '.join(stale)} (named as derived or library)")
    values: Dict[str, Any] = {}
    for name in fields:
        if name in derived:
            values[name] = derived[name]
            continue
        if name in library:
            continue
        holders = [s for s in sections if name in type(s).model_fields]
        if len(holders) != 1:
            where = " and ".join(type(s).__name__ for s in holders) if holders else \
                "none of " + ", ".join(type(s).__name__ for s in sections)
            raise OptionsError(f"{what}.{name}: {'in ' if holders else ''}{where}; a field must come from exactly "
                               f"one scenario setting of its name, or be named as derived or left to the library")
        values[name] = getattr(holders[0], name)
        key = keys[next(i for i, s in enumerate(sections) if s is holders[0])]
        if key is not None:
            _KEYS[(what, name)] = f"{key}.{name}"
    for name, value in derived.items():
        if hasattr(value, "validate") and cpp_fields(value):  # an options struct filled in turn
            _KEYS[(what, name)] = None
        else:  # a value computed from the setting of its name (a list of structs), if one section has it
            owners = [i for i, sec in enumerate(sections) if name in type(sec).model_fields]
            if len(owners) == 1 and keys[owners[0]] is not None:
                _KEYS[(what, name)] = f"{keys[owners[0]]}.{name}"
    for name, value in values.items():
        setattr(target, name, _convert(getattr(target, name), value))
    if validate:
        try:
            target.validate()
        except ValueError as e:
            raise ValueError(scenario_keys(str(e))) from None
    return target
