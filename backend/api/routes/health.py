from fastapi import APIRouter

from backend import __version__
from backend.schemas.info import HealthPublic

router = APIRouter(tags=["health"])


@router.get("/health", response_model=HealthPublic)
def health() -> HealthPublic:
    """Liveness: always ``{"status": "ok", "version"}``, no token needed."""
    return HealthPublic(status="ok", version=__version__)
