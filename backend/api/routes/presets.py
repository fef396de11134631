from fastapi import APIRouter

from backend.core.errors import ApiError
from backend.schemas.description import CranktrainIn
from backend.schemas.errors import responses
from backend.schemas.info import PresetPublic
from engines.description.cranktrain import to_dict
from engines.presets import describe_presets, preset

router = APIRouter(prefix="/presets", tags=["presets"])


@router.get("", response_model=list[PresetPublic])
def list_presets():
    """The thesis' case studies, by name."""
    return describe_presets()


@router.get("/{name}", response_model=CranktrainIn, responses=responses(404))
def get_preset(name: str):
    """One preset's description JSON."""
    try:
        spec = preset(name)
    except KeyError as err:
        raise ApiError(404, err.args[0]) from None
    return to_dict(spec)
