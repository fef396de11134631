"""Dependencies of the routes: settings, the job store and runner, the optional bearer token.

All are ``async def``: none blocks, and FastAPI runs a plain ``def`` dependency in its thread pool, a thread
hop per dependency and request (a millisecond or more while the dispatcher thread holds the GIL)."""

import secrets
from typing import Annotated

from fastapi import Depends, Request
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer

from backend.core.config import Settings
from backend.core.errors import ApiError
from backend.jobs.runner import JobRunner
from backend.jobs.store import JobStore

bearer = HTTPBearer(auto_error=False, description="required when CRANKSIM_API_TOKEN is set")


async def get_settings(request: Request) -> Settings:
    return request.app.state.settings


async def get_store(request: Request) -> JobStore:
    store = getattr(request.app.state, "store", None)
    if store is None:
        raise ApiError(503, "the job store is not running (the app was started without its lifespan)")
    return store


async def get_runner(request: Request) -> JobRunner:
    runner = getattr(request.app.state, "runner", None)
    if runner is None:
        raise ApiError(503, "the job runner is not running (the app was started without its lifespan)")
    return runner


async def require_token(
    request: Request, credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(bearer)]
) -> None:
    """401 unless the bearer token matches CRANKSIM_API_TOKEN (no check when it is unset)."""
    token = request.app.state.settings.API_TOKEN
    if not token:
        return
    given = credentials.credentials if credentials is not None else ""
    if not secrets.compare_digest(given.encode(), token.encode()):
        raise ApiError(401, "missing or invalid bearer token" if given else "missing bearer token",
                       headers={"WWW-Authenticate": "Bearer"})


SettingsDep = Annotated[Settings, Depends(get_settings)]
StoreDep = Annotated[JobStore, Depends(get_store)]
RunnerDep = Annotated[JobRunner, Depends(get_runner)]
