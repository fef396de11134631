from fastapi import APIRouter

from backend.core.errors import spec_error
from backend.schemas.description import CranktrainIn
from backend.schemas.errors import responses
from backend.schemas.info import ValidatePublic
from engines.derived import derived_quantities
from engines.description.cranktrain import from_dict, to_dict
from engines.description.errors import SpecError

router = APIRouter(tags=["validate"])


@router.post("/validate", response_model=ValidatePublic, response_model_exclude_none=True,
             responses=responses(413, 422))
def validate(body: CranktrainIn):
    """The normalised description and derived quantities, or 422 naming the first invalid field."""
    try:
        spec = from_dict(body.engine_dict())
        derived = derived_quantities(spec)
    except SpecError as err:
        raise spec_error(err) from None
    return {"spec": to_dict(spec), "derived": derived}
