"""Canonical JSON and the content hash of a request: same model, normalised description and options."""

import hashlib
import json


def canonical_json(value) -> str:
    """Sorted keys, no spaces, no NaN: equal values give equal text."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def content_hash(model: str, spec: dict, options: dict) -> str:
    """sha256 of the canonical JSON of ``{"model", "spec", "options"}``."""
    text = canonical_json({"model": model, "spec": spec, "options": options})
    return hashlib.sha256(text.encode()).hexdigest()
