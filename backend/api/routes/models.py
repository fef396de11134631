from typing import Annotated, Any

from fastapi import APIRouter, Body

from backend.core.errors import ApiError, spec_error
from backend.schemas.errors import responses
from backend.schemas.info import ModelPublic, OptionsValidated
from engines.core.options import plain_options
from engines.description.errors import SpecError
from engines.models import available_models, model_options, option_defaults, options_schema

router = APIRouter(prefix="/models", tags=["models"])


def _known(name: str) -> None:
    models = available_models()
    if name not in models:
        raise ApiError(404, f"no model {name!r}; known: {', '.join(models)}")


@router.get("", response_model=list[ModelPublic])
def list_models():
    """The models available now, with their options' defaults and the JSON Schema of their options."""
    return [ModelPublic(name=n, description=d, options=option_defaults(n), options_schema=options_schema(n))
            for n, d in available_models().items()]


@router.post("/{name}/validate", response_model=OptionsValidated, responses=responses(404, 413, 422))
def validate_options(name: str, options: Annotated[dict[str, Any], Body()]):
    """The model's options with the defaults filled in, or 422 naming ``options.<key>`` and its range."""
    _known(name)
    try:
        parsed = model_options(name, options)
    except SpecError as err:
        raise spec_error(err) from None
    return OptionsValidated(model=name, options=plain_options(parsed))
