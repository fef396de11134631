"""Canonical JSON and the content hash of a request: same model, normalised description and options."""

import dataclasses
import hashlib
import json


def canonical_json(value) -> str:
    """Sorted keys, no spaces, no NaN: equal values give equal text."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def _plain(value):
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, bool | int | float | str) or value is None:
        return value
    return repr(value)


def normalised_options(parsed, raw: dict) -> dict:
    """The options with their defaults filled in (from the parsed options dataclass), else as sent."""
    if dataclasses.is_dataclass(parsed) and not isinstance(parsed, type):
        return _plain(parsed)
    return dict(raw)


def content_hash(model: str, spec: dict, options: dict) -> str:
    """sha256 of the canonical JSON of ``{"model", "spec", "options"}``."""
    text = canonical_json({"model": model, "spec": spec, "options": options})
    return hashlib.sha256(text.encode()).hexdigest()
