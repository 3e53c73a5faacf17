"""The value types every section is built from, and the base of the section models.

Numbers are strict: a number is an int or a float, never a bool or a string, and always finite;
an integer is an int (``512.0`` is not one). Integers that reach C++ carry the range of their C++
type (``UINT64_MAX`` for a ``std::uint64_t`` seed, ``SIZE_MAX`` for a ``std::size_t`` count,
``INT_MAX`` for an ``int``), so that a value the schema accepts always converts.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, NamedTuple, Sequence, Tuple

from pydantic import BaseModel, ConfigDict, Field, Strict, StringConstraints

#: Ranges of the C++ integer types settings end in (64-bit Linux, as the extension is built).
UINT64_MAX = 2**64 - 1
SIZE_MAX = 2**64 - 1
INT_MAX = 2**31 - 1

#: A finite number (an int is accepted and becomes a float).
Number = Annotated[float, Strict(), Field(allow_inf_nan=False)]
#: An integer (not a bool, not a float).
Integer = Annotated[int, Strict()]
#: true or false (not 0 or 1).
Bool = Annotated[bool, Strict()]
#: Free text.
Text = Annotated[str, Strict()]
#: A non-blank label.
Label = Annotated[str, Strict(), StringConstraints(pattern=r"\S")]
#: Names of objects, targets and waypoints: PPDDL names (riskplan::mapping's ppddl_name).
NAME_PATTERN = r"^[A-Za-z][A-Za-z0-9_-]*$"
Name = Annotated[str, Strict(), StringConstraints(pattern=NAME_PATTERN)]
#: A point or vector [x, y, z].
Vec3 = Tuple[Number, Number, Number]


def seed_field(doc: str, default: int = 1) -> Any:
    """A seed that C++ reads as ``std::uint64_t``."""
    return Field(default, ge=0, le=UINT64_MAX, description=doc)


class Pose(NamedTuple):
    """A position (m) and a yaw (rad, about +z); written ``[x, y, z, yaw]``."""

    x: Number
    y: Number
    z: Number
    yaw: Number

    @property
    def position(self) -> Tuple[float, float, float]:
        return (self.x, self.y, self.z)

    def compose(self, child: "Pose") -> "Pose":
        """The world pose of ``child`` given relative to this pose."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose(self.x + c * child.x - s * child.y, self.y + s * child.x + c * child.y,
                    self.z + child.z, self.yaw + child.yaw)

    def apply(self, p: Sequence[float]) -> Tuple[float, float, float]:
        """A point given in this pose's frame, in the parent frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1], self.z + p[2])

    def rotate(self, v: Sequence[float]) -> Tuple[float, float, float]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


ORIGIN = Pose(0.0, 0.0, 0.0, 0.0)


class Section(BaseModel):
    """A mapping of the scenario file: unknown keys are errors, instances are frozen.

    Validators are built when first used (``defer_build``), not at import: a process that
    reads a scenario builds the document's once, and the section defaults are made with
    ``model_construct`` (the declared defaults, not validated again) for the same reason."""

    model_config = ConfigDict(extra="forbid", frozen=True, defer_build=True)
