"""Domain errors and request-validation errors become HTTP responses here, and only here."""

from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse


class DomainError(Exception):
    status_code = 400

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message


class NotFound(DomainError):
    status_code = 404


class Conflict(DomainError):
    status_code = 409


def _sentence(error: dict[str, Any], kinds: list[str], field: str) -> str:
    kind, msg, value = error.get("type", ""), error.get("msg", ""), error.get("input")
    if field == "kind" and kind == "literal_error":  # a union of one kind reports a literal mismatch
        return f"unknown task kind {value!r}; known kinds: {', '.join(kinds)}"
    if kind == "missing":
        return "this field is required"
    if kind == "extra_forbidden":
        return "is not a field of this spec"
    if kind == "finite_number":
        return "must be a finite number, not NaN or infinity"
    if kind == "union_tag_invalid":
        return f"unknown task kind {error.get('ctx', {}).get('tag')!r}; known kinds: {', '.join(kinds)}"
    if kind == "union_tag_not_found":
        return f"every spec needs a 'kind', one of: {', '.join(kinds)}"
    if kind == "json_invalid":
        where = error.get("ctx", {}).get("error", "")
        at = error.get("loc", ())[-1] if error.get("loc") else None
        at_text = f" at character {at}" if isinstance(at, int) else ""
        return f"the request body is not valid JSON{at_text}" + (f": {where}" if where else "")
    text = msg.removeprefix("Value error, ").replace("Input should be", "must be")
    if isinstance(value, int | float | str | bool) and kind not in ("value_error",):
        text += f" (got {value!r})"
    return text


def _field_path(loc: tuple[Any, ...], kinds: list[str]) -> list[str | int]:
    path = list(loc)
    if path and path[0] == "body":
        path = path[1:]
    if path and isinstance(path[0], int):  # a JSON syntax error is located by character, not field
        return []
    if path and path[0] in kinds:  # pydantic puts the union tag in the path; a person does not
        path = path[1:]
    return path


def install_error_handlers(app: FastAPI, kinds: list[str]) -> None:
    @app.exception_handler(DomainError)
    async def _domain(_: Request, err: DomainError) -> JSONResponse:
        return JSONResponse({"detail": err.message}, status_code=err.status_code)

    @app.exception_handler(RequestValidationError)
    async def _invalid(_: Request, err: RequestValidationError) -> JSONResponse:
        details = []
        for e in err.errors():
            path = _field_path(tuple(e.get("loc", ())), kinds)
            if not path and e.get("type") in ("union_tag_invalid", "union_tag_not_found"):
                path = ["kind"]  # with several kinds the discriminator's error sits on the body; it is kind's
            field = ".".join(str(p) for p in path)
            details.append({"loc": path, "field": field, "msg": _sentence(e, kinds, field), "type": e.get("type", "")})
        message = "; ".join(f"{d['field']}: {d['msg']}" if d["field"] else d["msg"] for d in details)
        return JSONResponse({"message": message, "detail": details}, status_code=422)
