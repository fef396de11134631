"""The cranktrain description JSON as pydantic models, generated from the engines' field definitions.

Nothing here is written by hand: every class is made by :func:`edge_model` from a dataclass of
:mod:`engines.description` and its :class:`~engines.description.fields.FieldInfo` declarations.
The models give FastAPI the structure (nested objects, lists, unknown fields refused) and put each
field's schema from :func:`engines.description.schema.field_schema` (ranges, enums, units,
defaults, help) into ``/openapi.json``. The values themselves are checked by the engines
(``from_dict``), so the API, the CLI and the page give the same message for the same mistake.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, create_model

from engines.description import fields as fd
from engines.description.cranktrain import Cranktrain
from engines.description.schema import field_schema

_MODELS: dict[type, type[BaseModel]] = {}


class _Edge(BaseModel):
    """Structure only: unknown fields refused, values passed to the engines as sent."""

    model_config = ConfigDict(extra="forbid")

    def engine_dict(self) -> dict:
        """What the client sent, for ``engines.description.from_dict`` (the engines' defaults apply)."""
        return self.model_dump(exclude_unset=True)


def _replace_schema(schema_of_field: dict):
    def apply(schema: dict) -> None:
        schema.clear()
        schema.update(schema_of_field)
    return apply


def _jsonable(value):
    if isinstance(value, tuple):
        return [_jsonable(v) for v in value]
    return value


def _field(f: dataclasses.Field, info: fd.FieldInfo):
    """(annotation, FieldInfo) of one pydantic field for the dataclass field ``f``."""
    default = fd.default_of(f)
    if info.kind == "object":
        model = edge_model(info.cls)
        extra = {"title": info.label} if info.label else {}
        if info.nullable:
            return model | None, Field(None, json_schema_extra=extra)
        if default is dataclasses.MISSING:
            return model, Field(..., json_schema_extra=extra)
        if info.nullable:
            return model | None, Field(None, json_schema_extra=extra)
        return model, Field(default_factory=model, json_schema_extra=extra)
    if info.kind == "objects":
        model = edge_model(info.cls)
        extra = {"title": info.label, **({"maxItems": info.max_length} if info.max_length else {})}
        if default is dataclasses.MISSING:
            return list[model], Field(..., json_schema_extra=extra)
        return list[model], Field(default_factory=lambda d=default: list(d), json_schema_extra=extra)
    extra = _replace_schema(field_schema(info, default))
    if default is dataclasses.MISSING:
        return Any, Field(..., json_schema_extra=extra)
    return Any, Field(_jsonable(default), json_schema_extra=extra)


def edge_model(cls) -> type[BaseModel]:
    """The pydantic model of a declared dataclass (cached; nested dataclasses get their own)."""
    if cls not in _MODELS:
        definitions = {f.name: _field(f, info) for f, info in fd.declared(cls)}
        doc = (cls.__doc__ or "").strip().split("\n\n")[0].replace("\n", " ")
        _MODELS[cls] = create_model(f"{cls.__name__}In", __base__=_Edge, __doc__=doc, **definitions)
    return _MODELS[cls]


CranktrainIn = edge_model(Cranktrain)
MIRRORS = {model: cls for cls, model in _MODELS.items()}  # Edge model -> the dataclass it is made from.
