"""Model options: frozen dataclasses parsed from the ``options`` object of the CLI and the API."""

from dataclasses import fields

from engines.description.errors import SpecError


def parse_options(cls, data: dict | None):
    """An instance of the options dataclass ``cls`` from a mapping; SpecError names ``options.<key>``."""
    data = dict(data or {})
    names = [f.name for f in fields(cls)]
    unknown = sorted(set(data) - set(names))
    if unknown:
        raise SpecError(f"options.{unknown[0]}", f"unknown option; allowed: {', '.join(names) or 'none'}")
    try:
        return cls(**data)
    except SpecError as err:
        raise err.prefixed("options") from None
