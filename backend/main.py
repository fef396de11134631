"""The FastAPI app: ``create_app()`` wires settings, the job store and runner, the API and the frontend.

The API lives under ``/api`` (OpenAPI at ``/docs`` and ``/openapi.json``); the static frontend
(``CRANKSIM_FRONTEND_DIR``, by default the repository's ``frontend/``) is served at ``/``, or a
placeholder page while ``frontend/index.html`` does not exist yet.
"""

import logging
from contextlib import asynccontextmanager

from fastapi import FastAPI
from fastapi.middleware.cors import CORSMiddleware
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles
from starlette.routing import Match, Mount

from backend import __version__
from backend.api.main import api_router
from backend.core.config import Settings
from backend.core.errors import install_error_handlers
from backend.jobs.runner import JobRunner
from backend.jobs.store import JobStore
from backend.middleware import BodyLimitMiddleware, JsonGuardMiddleware

log = logging.getLogger("cranksim")

PLACEHOLDER = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>cranksim</title></head>
<body><h1>cranksim</h1>
<p>The design page is not installed yet (no <code>frontend/index.html</code>).
The REST API is running: see <a href="/docs">/docs</a>.</p></body></html>
"""


class FrontendMount(Mount):
    """The static files at ``/`` for every path outside ``/api``, so that an API path with a wrong method
    is 405 (the router's partial match) and an unknown API path 404, both in the common error shape."""

    def matches(self, scope):
        path = scope.get("path", "")
        if path == "/api" or path.startswith("/api/"):
            return Match.NONE, {}
        return super().matches(scope)


def create_app(workers: int | None = None, settings: Settings | None = None) -> FastAPI:
    """The app; ``workers`` overrides CRANKSIM_WORKERS. The job runner starts with the app's lifespan."""
    settings = settings or Settings()
    if workers:
        settings = settings.model_copy(update={"WORKERS": workers})
    if settings.TEST_MODELS:
        from backend.jobs.testing import register

        register()

    @asynccontextmanager
    async def lifespan(app: FastAPI):
        if getattr(app.state, "runner", None) is not None:  # already running (a nested test client): share it
            yield
            return
        store = JobStore(settings.database_path)
        runner = JobRunner(store, settings)
        runner.start()
        app.state.store, app.state.runner = store, runner
        log.info("cranksim %s: %d workers, jobs in %s", __version__, runner.workers, settings.database_path)
        try:
            yield
        finally:
            runner.stop()
            store.close()
            app.state.store = app.state.runner = None

    app = FastAPI(title="cranksim", version=__version__, lifespan=lifespan,
                  description="Conceptual design of engine cranktrains: run models as jobs, read their results.")
    app.state.settings = settings
    install_error_handlers(app)
    app.include_router(api_router, prefix="/api")
    app.add_middleware(JsonGuardMiddleware)  # inside the body limit: sees bounded bodies only
    app.add_middleware(BodyLimitMiddleware, max_bytes=settings.MAX_BODY_BYTES)
    if settings.cors_origins:
        app.add_middleware(CORSMiddleware, allow_origins=settings.cors_origins, allow_methods=["*"],
                           allow_headers=["*"])
    frontend = settings.FRONTEND_DIR
    if (frontend / "index.html").is_file():
        app.router.routes.append(FrontendMount("/", StaticFiles(directory=frontend, html=True), name="frontend"))
    else:

        @app.get("/", include_in_schema=False, response_class=HTMLResponse)
        def placeholder():
            return PLACEHOLDER

    return app
