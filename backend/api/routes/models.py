import dataclasses

from fastapi import APIRouter

from backend.jobs.catalog import available_models
from backend.jobs.hashing import normalised_options
from backend.schemas.info import ModelPublic
from engines.models import MODELS

router = APIRouter(prefix="/models", tags=["models"])


def _defaults(name: str) -> dict:
    options_class, _ = MODELS[name].load()
    try:
        return normalised_options(options_class(), {})
    except (TypeError, ValueError):  # an options class without defaults for every field
        return {f.name: None for f in dataclasses.fields(options_class)}


@router.get("", response_model=list[ModelPublic])
def list_models():
    """The models available now, with their options' defaults."""
    return [ModelPublic(name=n, description=d, options=_defaults(n)) for n, d in available_models().items()]
