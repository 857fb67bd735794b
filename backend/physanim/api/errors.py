"""Domain errors and request-validation errors become HTTP responses here, and only here."""

import logging
import re
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exception_handlers import http_exception_handler
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from redis.exceptions import RedisError
from sqlalchemy.exc import SQLAlchemyError
from starlette.exceptions import HTTPException

log = logging.getLogger("physanim.api")
# FastAPI's 400s for a body it cannot decode
UNREADABLE_BODY = ("There was an error parsing the body", "Invalid multipart data.")


class DomainError(Exception):
    status_code = 400

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message


class NotFound(DomainError):
    status_code = 404


class Conflict(DomainError):
    status_code = 409


class TooLarge(DomainError):
    status_code = 413


class Unauthorized(DomainError):
    status_code = 401


class TooManyRequests(DomainError):
    status_code = 429

    def __init__(self, message: str, retry_after_s: int):
        super().__init__(message)
        self.retry_after_s = max(1, int(retry_after_s))


class InvalidField(DomainError):
    """A spec that passed validation but names something the server cannot use (e.g. an unknown job):
    a 422 shaped like a validation error, at the field."""

    status_code = 422

    def __init__(self, loc: tuple[str | int, ...], message: str):
        super().__init__(message)
        self.loc = loc


ECHO_CHARS = 80  # of a bad value repeated in an error


def _sentence(error: dict[str, Any], kinds: list[str], field: str) -> str:
    kind, msg, value = error.get("type", ""), error.get("msg", ""), error.get("input")
    ctx = error.get("ctx", {}) or {}
    top = field == "kind"  # the spec's own kind; nested tagged unions (commands, objects) have their own tags
    if top and kind == "literal_error":  # a union of one kind reports a literal mismatch
        return f"unknown task kind {value!r}; known kinds: {', '.join(kinds)}"
    if kind == "missing":
        return "this field is required"
    if kind == "extra_forbidden":
        return "is not a field of this spec"
    if kind == "finite_number":
        return "must be a finite number, not NaN or infinity"
    if kind == "union_tag_invalid":
        if top:
            return f"unknown task kind {ctx.get('tag')!r}; known kinds: {', '.join(kinds)}"
        tag, expected = ctx.get('tag'), ctx.get('expected_tags')
        return f"unknown {ctx.get('discriminator', 'tag')} {tag!r}; expected one of {expected}"
    if kind == "union_tag_not_found":
        if top:
            return f"every spec needs a 'kind', one of: {', '.join(kinds)}"
        return f"needs the field {ctx.get('discriminator', 'tag')}"
    if kind == "json_invalid":
        where = ctx.get("error", "")
        at = error.get("loc", ())[-1] if error.get("loc") else None
        at_text = f" at character {at}" if isinstance(at, int) else ""
        return f"the request body is not valid JSON{at_text}" + (f": {where}" if where else "")
    text = msg.removeprefix("Value error, ").replace("Input should be", "must be")
    if isinstance(value, int | float | str | bool) and kind not in ("value_error",):
        text += f" (got {_quoted(value)})"
    return text


def _quoted(value: int | float | str | bool) -> str:
    """The value a field got, as the error repeats it: a long one shortened (a 20 MB string came back twice)."""
    text = repr(value)
    if len(text) <= ECHO_CHARS:
        return text
    size = f"{len(value)} characters" if isinstance(value, str) else f"{len(text)} digits"
    return f"{text[:ECHO_CHARS]}... ({size})"


def _field_path(loc: tuple[Any, ...], body: Any) -> list[str | int]:
    """The location as a person reads it: the path into the body they sent.

    pydantic puts the tag of a tagged union into the location ('objects', 0, 'particle', 'mass');
    walking the body alongside it tells such tags (not keys of the object there) from fields.
    """
    path = list(loc)
    if path and path[0] == "body":
        path = path[1:]
    if path and isinstance(path[0], int) and not isinstance(body, list):  # a JSON syntax error: a character
        return []
    out: list[str | int] = []
    node = body
    for k, key in enumerate(path):
        if isinstance(node, dict):
            is_tag = isinstance(key, str) and key in {v for v in node.values() if isinstance(v, str)}
            following = path[k + 1] if k + 1 < len(path) else None
            if is_tag and (key not in node or following in node):
                continue  # the union's tag (the value of "kind" or "type" here), not a field
            if key in node:
                node = node[key]
            else:
                node = None  # a missing field; the rest of the path is below it
        elif isinstance(node, list) and isinstance(key, int) and 0 <= key < len(node):
            node = node[key]
        else:
            node = None
        out.append(key)
    return out


def contract_methods(app: FastAPI, path: str) -> list[str]:
    """The methods the app's OpenAPI contract lists for a request path (HEAD with GET, as Starlette serves it); of
    the templates that match it, the most specific (the fewest parameters), as the router takes them."""
    table = getattr(app.state, "contract_methods", None)
    if table is None:
        table = [(re.compile("^" + re.sub(r"\\{[^/]+?\\}", "[^/]+", re.escape(template)) + "$"),
                  template.count("{"), {m.upper() for m in operations if m in HTTP_METHODS})
                 for template, operations in app.openapi().get("paths", {}).items()]
        app.state.contract_methods = table
    matched = [(params, listed) for pattern, params, listed in table if pattern.match(path)]
    fewest = min((params for params, _ in matched), default=0)  # /api/models/file, not /api/models/{name}
    methods = {m for params, listed in matched if params == fewest for m in listed}
    return sorted(methods | ({"HEAD"} if "GET" in methods else set()))


HTTP_METHODS = ("get", "put", "post", "delete", "options", "head", "patch", "trace")


def install_error_handlers(app: FastAPI, kinds: list[str]) -> None:
    @app.exception_handler(DomainError)
    async def _domain(_: Request, err: DomainError) -> JSONResponse:
        if isinstance(err, InvalidField):
            field = ".".join(str(p) for p in err.loc)
            detail = [{"loc": list(err.loc), "field": field, "msg": err.message, "type": "value_error"}]
            return JSONResponse({"message": f"{field}: {err.message}", "detail": detail}, status_code=422)
        headers = {"Retry-After": str(err.retry_after_s)} if isinstance(err, TooManyRequests) else \
            {"WWW-Authenticate": "Bearer"} if isinstance(err, Unauthorized) else None
        return JSONResponse({"detail": err.message}, status_code=err.status_code, headers=headers)

    @app.exception_handler(SQLAlchemyError)
    async def _store_away(_: Request, err: SQLAlchemyError) -> JSONResponse:
        # the database went away (or refused): say so, keep the connection, let the client retry
        log.warning("job store error: %s", err)
        return JSONResponse({"detail": "the job store is unavailable; try again shortly"}, status_code=503,
                            headers={"Retry-After": "5"})

    @app.exception_handler(RedisError)
    async def _queue_away(_: Request, err: RedisError) -> JSONResponse:
        log.warning("job queue error: %s", err)
        return JSONResponse({"detail": "the job queue (Redis) is unavailable; try again shortly"}, status_code=503,
                            headers={"Retry-After": "5"})

    @app.exception_handler(HTTPException)
    async def _http(request: Request, err: HTTPException) -> Response:
        if err.status_code == 405:
            # Starlette's Allow names the methods of the first route whose path matched (or the studio's static
            # files', which take every path): a path the contract serves by several methods (GET and POST
            # /api/models) is answered with all of them, as the contract lists them
            allowed = contract_methods(request.app, request.url.path)
            if allowed:
                return JSONResponse({"detail": f"{request.method} is not a method of this path; it takes "
                                               f"{', '.join(allowed)}"}, status_code=405,
                                    headers={"Allow": ", ".join(allowed)})
        if err.status_code == 400 and err.detail in UNREADABLE_BODY:
            # FastAPI's words for a body it cannot decode (not UTF-8 JSON, a broken form): a 422 at the body, as
            # every other bad input is
            detail = [{"loc": ["body"], "field": "", "msg": "the body cannot be read: it is not JSON text in UTF-8 "
                                                            "(or not the form this route takes)",
                       "type": "body_unreadable"}]
            return JSONResponse({"message": detail[0]["msg"], "detail": detail}, status_code=422)
        return await http_exception_handler(request, err)

    @app.exception_handler(RequestValidationError)
    async def _invalid(_: Request, err: RequestValidationError) -> JSONResponse:
        details = []
        for e in err.errors():
            path = _field_path(tuple(e.get("loc", ())), err.body)
            if not path and e.get("type") in ("union_tag_invalid", "union_tag_not_found"):
                path = ["kind"]  # with several kinds the discriminator's error sits on the body; it is kind's
            field = ".".join(str(p) for p in path)
            details.append({"loc": path, "field": field, "msg": _sentence(e, kinds, field), "type": e.get("type", "")})
        message = "; ".join(f"{d['field']}: {d['msg']}" if d["field"] else d["msg"] for d in details)
        return JSONResponse({"message": message, "detail": details}, status_code=422)
