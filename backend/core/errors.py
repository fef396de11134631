"""One error shape for every failure: ``{"error": code, "detail": text, "fields": [{"path", "message"}]}``.

Pydantic validation errors become dotted paths (``geometry.rod_length_m``, ``cylinders[0].tdc_deg``),
engine :class:`~engines.description.errors.SpecError` keeps its ``.field``. A catch-all handler logs anything
unexpected and answers with the same shape (status 500) as a last resort.
"""

import dataclasses
import logging

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from engines.description import fields as fd
from engines.description.cranktrain import Cranktrain
from engines.description.errors import SpecError

log = logging.getLogger("cranksim.api")

CODES = {  # Error code of each HTTP status we answer with.
    400: "bad_request",
    401: "unauthorized",
    404: "not_found",
    405: "method_not_allowed",
    409: "not_ready",
    413: "payload_too_large",
    422: "invalid_input",
    429: "too_many_requests",
    500: "internal_error",
    503: "unavailable",
}
UNION_TAGS = {"float", "int", "str", "bool", "list", "dict", "none"}  # loc parts pydantic adds for unions.


class ApiError(Exception):
    """An error answered with the common shape."""

    def __init__(self, status: int, detail: str, fields: list[dict] | None = None, code: str | None = None,
                 headers: dict | None = None):
        super().__init__(detail)
        self.status = status
        self.code = code or CODES.get(status, "error")
        self.detail = detail
        self.fields = fields or []
        self.headers = headers


def spec_error(err: SpecError, prefix: str = "") -> ApiError:
    """422 for an engine SpecError (every field of a SpecErrors), its field paths put under ``prefix``."""
    fields = []
    for one in err.errors:
        path = one.prefixed(prefix).field if prefix and one.field else (one.field or prefix)
        fields.append({"path": path, "message": one.message})
    first = fields[0]
    return ApiError(422, f"{first['path']}: {first['message']}" if first["path"] else first["message"], fields)


def loc_path(loc) -> str:
    """``("body", "cylinders", 0, "tdc_deg")`` -> ``"cylinders[0].tdc_deg"`` (body/query/path prefix dropped)."""
    parts = list(loc)
    if parts and parts[0] in ("body", "query", "path", "header"):
        parts = parts[1:]
    out = ""
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in UNION_TAGS or "[" in str(part) or "(" in str(part):
            continue
        else:
            out += f".{part}" if out else str(part)
    return out


def _declared_field(loc) -> fd.FieldInfo | None:
    """The description field a pydantic ``loc`` ends at (its tail below ``spec``, or the body itself), or None."""
    parts = [p for p in loc if isinstance(p, str) and p not in UNION_TAGS]
    for start in range(len(parts)):
        cls, found = Cranktrain, None
        for name in parts[start:]:
            field = next((f for f in dataclasses.fields(cls) if f.name == name), None) if cls else None
            found = fd.info(field) if field is not None else None
            if found is None:
                break
            cls = found.cls
        if found is not None:
            return found
    return None


def _missing_message(loc) -> str:
    """'required' with the allowed range of the missing field, when it is a declared number."""
    found = _declared_field(loc)
    if found is not None and found.kind in ("number", "numbers"):
        return f"required: a value in {found.interval()}"
    return "required"


def _validation_fields(errors) -> list[dict]:
    fields, seen = [], set()
    for e in errors:
        path = loc_path(e.get("loc", ())) or "body"  # an error of the whole body (missing, not an object)
        message = str(e.get("msg", "invalid"))
        if e.get("type") == "missing":
            message = _missing_message(e.get("loc", ()))
        if e.get("type") == "json_invalid":
            path, message = "body", f"invalid JSON: {e.get('ctx', {}).get('error', message)}"
        if path in seen:
            continue
        seen.add(path)
        fields.append({"path": path, "message": message})
    return fields


def error_body(code: str, detail: str, fields: list[dict] | None = None) -> dict:
    return {"error": code, "detail": detail, "fields": fields or []}


def error_response(status: int, detail: str, fields: list[dict] | None = None, code: str | None = None,
                   headers: dict | None = None) -> JSONResponse:
    return JSONResponse(error_body(code or CODES.get(status, "error"), detail, fields), status_code=status,
                        headers=headers)


async def _api_error(request: Request, exc: ApiError):
    return error_response(exc.status, exc.detail, exc.fields, exc.code, exc.headers)


async def _validation_error(request: Request, exc: RequestValidationError):
    fields = _validation_fields(exc.errors())
    first = fields[0] if fields else {"path": "", "message": "invalid input"}
    detail = f"{first['path']}: {first['message']}" if first["path"] else first["message"]
    return error_response(422, detail, fields)


async def _spec_error(request: Request, exc: SpecError):
    err = spec_error(exc)
    return error_response(422, err.detail, err.fields)


async def _http_error(request: Request, exc: StarletteHTTPException):
    detail = exc.detail if isinstance(exc.detail, str) else str(exc.detail)
    return error_response(exc.status_code, detail, headers=getattr(exc, "headers", None))


async def _unexpected(request: Request, exc: Exception):
    log.exception("unexpected error on %s %s", request.method, request.url.path)
    return error_response(500, f"internal error ({type(exc).__name__}); the server log has the details")


def install_error_handlers(app: FastAPI) -> None:
    app.add_exception_handler(ApiError, _api_error)
    app.add_exception_handler(RequestValidationError, _validation_error)
    app.add_exception_handler(SpecError, _spec_error)
    app.add_exception_handler(StarletteHTTPException, _http_error)
    app.add_exception_handler(Exception, _unexpected)
