"""The error shape every failing request answers with."""

from pydantic import BaseModel


class FieldErrorPublic(BaseModel):
    path: str
    message: str


class ErrorPublic(BaseModel):
    """``{"error": code, "detail": text, "fields": [{"path", "message"}]}``."""

    error: str
    detail: str
    fields: list[FieldErrorPublic] = []


def responses(*statuses: int) -> dict:
    """OpenAPI ``responses`` entries with the error shape for these status codes."""
    return {s: {"model": ErrorPublic} for s in statuses}
