"""The ``scene`` section: named structures built from primitives, meshes and composites, and the
flat seafloor. An object's (or part's) ``kind`` selects its model: the primitive kinds carry
``dimensions``, a composite carries ``parts`` whose poses are relative to it."""

from __future__ import annotations

import os
import struct
from typing import Annotated, Literal, Optional, Tuple, Union

from pydantic import Field, ValidationInfo, model_validator

from riskplan.scenario.base import ORIGIN, Bool, Name, Number, Pose, Section, Text
from riskplan.scenario.errors import FieldProblem
from riskplan.scenario.geometry import mesh_vertices

Axis = Literal["x", "y", "z"]
KINDS = ("cylinder", "box", "sphere", "capsule", "mesh", "composite")


class Cylinder(Section):
    """A solid cylinder centred on its pose: ``radius``, ``height`` (m) along local ``axis``."""

    radius: Number = Field(gt=0, description="radius (m)")
    height: Number = Field(gt=0, description="length along the axis (m)")
    axis: Axis = Field("z", description="axis in the object's frame: x, y (horizontal) or z (vertical)")


class Box(Section):
    """A box centred on its pose with full edge lengths ``size`` = [lx, ly, lz] (m)."""

    size: Tuple[Annotated[Number, Field(gt=0)], Annotated[Number, Field(gt=0)], Annotated[Number, Field(gt=0)]] = Field(
        description="full edge lengths [lx, ly, lz] along the local axes (m)")


class Sphere(Section):
    """A sphere centred on its pose."""

    radius: Number = Field(gt=0, description="radius (m)")


class Capsule(Section):
    """A capsule: the segment of ``length`` (m) along local ``axis`` through its pose, swept by a
    sphere of ``radius``; total extent along the axis is ``length + 2 radius``."""

    radius: Number = Field(gt=0, description="radius (m)")
    length: Number = Field(ge=0, description="distance between the two hemisphere centres (m)")
    axis: Axis = Field("z", description="axis in the object's frame: x, y or z")


class Mesh(Section):
    """A triangle mesh from an OBJ or STL file (path relative to the scenario file's folder),
    scaled uniformly, then placed at its pose (as ``Scene::add_mesh`` does)."""

    path: Annotated[Text, Field(pattern=r"\S")] = Field(
        description="OBJ or STL file, relative to the scenario file's folder; must exist")
    scale: Number = Field(1.0, gt=0, description="uniform scale of the file's coordinates")

    @model_validator(mode="after")
    def _readable(self, info: ValidationInfo) -> "Mesh":
        if not self.path.lower().endswith((".obj", ".stl")):
            raise FieldProblem(("path",), self.path, "a file name ending in .obj or .stl")
        base = (info.context or {}).get("base_dir") or os.getcwd()
        full = self.path if os.path.isabs(self.path) else os.path.join(base, self.path)
        if not os.path.isfile(full):
            raise FieldProblem(("path",), self.path, f"an existing mesh file (looked for {full})")
        try:
            mesh_vertices(full)
        except (OSError, ValueError, struct.error) as e:
            raise FieldProblem(("path",), self.path, f"a readable OBJ or STL mesh ({e})") from None
        return self


# --- parts of composites: pose relative to the parent, name optional ----------------------------


class Part(Section):
    """A child of a composite: a primitive, a mesh or a composite, posed relative to its parent."""

    name: Optional[Name] = Field(None, description="label of the part (reports, debugging)")
    kind: str
    pose: Pose = Field(ORIGIN, description="pose relative to the parent [x, y, z, yaw] (m, rad)")


class CylinderPart(Part):
    kind: Literal["cylinder"] = Field(description="'cylinder'")
    dimensions: Cylinder = Field(description="the cylinder's radius, height and axis")


class BoxPart(Part):
    kind: Literal["box"] = Field(description="'box'")
    dimensions: Box = Field(description="the box's size")


class SpherePart(Part):
    kind: Literal["sphere"] = Field(description="'sphere'")
    dimensions: Sphere = Field(description="the sphere's radius")


class CapsulePart(Part):
    kind: Literal["capsule"] = Field(description="'capsule'")
    dimensions: Capsule = Field(description="the capsule's radius, length and axis")


class MeshPart(Part):
    kind: Literal["mesh"] = Field(description="'mesh'")
    dimensions: Mesh = Field(description="the mesh file and its scale")


class CompositePart(Part):
    kind: Literal["composite"] = Field(description="'composite'")
    parts: Tuple["AnyPart", ...] = Field(min_length=1, description="children posed relative to this part")


AnyPart = Annotated[Union[CylinderPart, BoxPart, SpherePart, CapsulePart, MeshPart, CompositePart],
                    Field(discriminator="kind")]


# --- top-level objects: named, posed in the world ------------------------------------------------


class SceneObject(Section):
    """A named structure: one primitive, a mesh, or a composite of parts."""

    name: Name = Field(description="unique name (case-insensitive), used by targets and reports")
    kind: str
    pose: Pose = Field(description="world pose [x, y, z, yaw] (m, rad)")
    inspectable: Bool = Field(False, description="whether mission targets may inspect it")
    note: Optional[Text] = Field(None, description="free text kept through load/dump (e.g. the chosen sizes)")


class CylinderObject(SceneObject):
    kind: Literal["cylinder"] = Field(description="'cylinder'")
    dimensions: Cylinder = Field(description="the cylinder's radius, height and axis")


class BoxObject(SceneObject):
    kind: Literal["box"] = Field(description="'box'")
    dimensions: Box = Field(description="the box's size")


class SphereObject(SceneObject):
    kind: Literal["sphere"] = Field(description="'sphere'")
    dimensions: Sphere = Field(description="the sphere's radius")


class CapsuleObject(SceneObject):
    kind: Literal["capsule"] = Field(description="'capsule'")
    dimensions: Capsule = Field(description="the capsule's radius, length and axis")


class MeshObject(SceneObject):
    kind: Literal["mesh"] = Field(description="'mesh'")
    dimensions: Mesh = Field(description="the mesh file and its scale")


class CompositeObject(SceneObject):
    kind: Literal["composite"] = Field(description="'composite'")
    parts: Tuple[AnyPart, ...] = Field(min_length=1, description="children posed relative to the object")


AnyObject = Annotated[Union[CylinderObject, BoxObject, SphereObject, CapsuleObject, MeshObject, CompositeObject],
                      Field(discriminator="kind")]


class Scene(Section):
    """The true geometry: named objects and a flat seafloor."""

    objects: Tuple[AnyObject, ...] = Field(min_length=1, description="the structures")
    seafloor_z: Number = Field(lt=0, description="height of the flat seafloor (m, z up; the sea surface is z = 0)")

    @model_validator(mode="after")
    def _unique_names(self) -> "Scene":
        seen = {}
        for i, o in enumerate(self.objects):
            k = o.name.lower()
            if k in seen:
                raise FieldProblem(("objects", i, "name"), o.name,
                                   f"a name not used before (scene.objects[{seen[k]}] is {self.objects[seen[k]].name!r})")
            seen[k] = i
        return self

    def object(self, name: str) -> SceneObject:
        """The object called ``name`` (case-insensitive); KeyError otherwise."""
        for o in self.objects:
            if o.name.lower() == name.lower():
                return o
        raise KeyError(name)
