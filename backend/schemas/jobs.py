"""Job schemas: what a client sends (``JobCreate``) and what it reads back."""

from datetime import datetime
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, JsonValue

from backend.schemas.description import CranktrainIn

JobStatus = Literal["queued", "running", "succeeded", "failed", "cancelled"]


class JobCreate(BaseModel):
    """A model run: the model's name (see ``GET /api/models``), the description and the model options."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    model: str = Field(max_length=100)
    spec: CranktrainIn
    options: dict[str, JsonValue] = {}


class JobLinks(BaseModel):
    self: str
    result: str


class JobCreated(BaseModel):
    id: str
    status: JobStatus
    links: JobLinks


class JobPublic(BaseModel):
    """State of a job. ``timings`` holds durations in seconds (queue_s, start_s, run_s, encode_s, total_s)."""

    id: str
    model: str
    status: JobStatus
    progress: float = Field(ge=0, le=1)
    message: str
    created_at: datetime
    started_at: datetime | None
    finished_at: datetime | None
    timings: dict[str, float]
    reused_from: str | None = Field(None, description="id of the job whose stored result this job reuses")
    worker_pid: int | None = Field(None, description="process that ran (or runs) the job")
    attempts: int = Field(0, description="times the job was started (2 after a restart interrupted it)")
    links: JobLinks


class JobsPublic(BaseModel):
    data: list[JobPublic]
    count: int


class ResultPublic(BaseModel):
    """A model result (the CLI's contract); series hold arrays on one grid, names carry their units."""

    model_config = ConfigDict(extra="allow")

    model: str
    status: Literal["succeeded", "failed", "cancelled"]
    message: str
    warnings: list[JsonValue]
    spec: dict[str, JsonValue]
    scalars: dict[str, JsonValue]
    series: dict[str, JsonValue]
