"""The models the API offers: ``engines.models.available_models`` made safe against a broken model module.

Model modules are written concurrently with the app; one that fails to import for any reason
(not only ImportError) is left out and logged, instead of failing every request.
"""

import logging

from engines.models import MODELS

log = logging.getLogger("cranksim.jobs")


def available_models() -> dict[str, str]:
    """``{name: description}`` of the models whose module imports and defines what the registry names."""
    out = {}
    for name, entry in list(MODELS.items()):
        try:
            entry.load()
        except (ImportError, AttributeError):
            continue
        except Exception:
            log.exception("model %r is registered but its module %s fails to import", name, entry.module)
            continue
        out[name] = entry.description
    return out
