"""The one settings object of the web app, read from ``CRANKSIM_*`` environment variables.

=========================  ==============================  ==============================================
variable                   default                         meaning
=========================  ==============================  ==============================================
``CRANKSIM_DATA_DIR``      ``./data`` (working directory)  job database ``jobs.sqlite`` (WAL) and results
``CRANKSIM_WORKERS``       number of cores                 jobs running at once (one process each)
``CRANKSIM_API_TOKEN``     unset                           bearer token every ``/api`` route but health needs
``CRANKSIM_MAX_STEPS``     5000000                         largest estimated integrator steps of one job
``CRANKSIM_JOB_TIMEOUT_S`` 600                             wall time after which a running job is stopped
``CRANKSIM_CORS_ORIGINS``  empty (CORS off)                comma-separated allowed origins, ``*`` for any
``CRANKSIM_RETENTION_DAYS``  30                            finished jobs older than this are pruned (0: keep)
``CRANKSIM_RETENTION_COUNT`` 10000                         at most this many finished jobs kept (0: no limit)
``CRANKSIM_MAX_BODY_BYTES``  2000000                       larger request bodies get 413
``CRANKSIM_MAX_QUEUED``    1000                            queued jobs at most; a submit beyond gets 429
``CRANKSIM_MAX_DATA_MB``   10000                           data quota: oldest finished results dropped first (0: none)
``CRANKSIM_MAX_JOB_MEMORY_MB`` 4096                        memory limit of each worker process (0: none): the OS
                                                           limit, and the estimate of a job is checked against it
``CRANKSIM_MAX_SWEEP_POINTS``  20000                       points of one sweep at most (422 above)
``CRANKSIM_CANCEL_GRACE_S``  1.0                           time a cancelled job may take to stop by itself
``CRANKSIM_FRONTEND_DIR``  the installed ``frontend``      static files served at ``/`` (must hold index.html)
``CRANKSIM_TEST_MODELS``   false                           TEST ONLY: registers the ``test-sleep`` model
=========================  ==============================  ==============================================
"""

import os
from pathlib import Path

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict


def _cores() -> int:
    return os.cpu_count() or 1


class Settings(BaseSettings):
    """Settings of the app; every field is read from ``CRANKSIM_<NAME>``."""

    model_config = SettingsConfigDict(env_prefix="CRANKSIM_", extra="ignore")

    DATA_DIR: Path = Path("data")
    WORKERS: int = Field(default_factory=_cores, ge=1, le=256)
    API_TOKEN: str | None = None
    MAX_STEPS: int = Field(default=5_000_000, ge=1)
    JOB_TIMEOUT_S: float = Field(default=600.0, gt=0)
    CORS_ORIGINS: str = ""
    RETENTION_DAYS: float = Field(default=30.0, ge=0)
    RETENTION_COUNT: int = Field(default=10_000, ge=0)
    MAX_BODY_BYTES: int = Field(default=2_000_000, ge=1024)
    MAX_QUEUED: int = Field(default=1000, ge=1)
    MAX_DATA_MB: float = Field(default=10_000.0, ge=0)
    MAX_JOB_MEMORY_MB: float = Field(default=4096.0, ge=0)
    MAX_SWEEP_POINTS: int = Field(default=20_000, ge=1)
    CANCEL_GRACE_S: float = Field(default=1.0, ge=0)
    FRONTEND_DIR: Path | None = None  # None: the design page installed with the package (frontend.directory())
    TEST_MODELS: bool = False

    @property
    def limits(self):
        """What a job's estimated cost is held to at submit (:mod:`backend.jobs.limits`)."""
        from backend.jobs.limits import Limits

        return Limits(self.MAX_STEPS, self.MAX_JOB_MEMORY_MB, self.MAX_SWEEP_POINTS)

    @property
    def cors_origins(self) -> list[str]:
        return [o.strip() for o in self.CORS_ORIGINS.split(",") if o.strip()]

    @property
    def database_path(self) -> Path:
        return self.DATA_DIR / "jobs.sqlite"
