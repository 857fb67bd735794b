"""Request bodies over a size are refused before they are read whole: 413 with a sentence.

A pure ASGI middleware: a declared Content-Length over the limit is answered at once (nothing is read);
a body without one (chunked) is read here as it arrives, refused at the first chunk past the limit,
and handed to the route whole (which would read it whole anyway). The limit is the settings'
`max_body_bytes` (PHYSANIM_MAX_BODY_BYTES): large enough for a spec carrying a long inline reference (a
20 s humanoid motion at 1 kHz is 13 MB of JSON), small enough that one request cannot hold the server's
memory. A body under the limit is parsed and validated off the event loop (routes/jobs.py), and uvicorn
reads HTTP with httptools (C), not h11.
"""

from __future__ import annotations

import json
from typing import Any

Scope = dict[str, Any]
Message = dict[str, Any]


def _sentence(limit: int) -> bytes:
    return json.dumps({"detail": f"the request body is over {limit:,} bytes, the server's limit "
                                 "(PHYSANIM_MAX_BODY_BYTES); send a smaller spec, or name a job or a stored "
                                 "model instead of carrying its data inline"}).encode()


class BodyLimit:
    def __init__(self, app: Any, limit: int):
        self.app, self.limit = app, limit

    async def __call__(self, scope: Scope, receive: Any, send: Any) -> None:
        if scope["type"] != "http" or scope["method"] in ("GET", "HEAD", "OPTIONS", "DELETE"):
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.limit:
            await self._refuse(send)
            return
        if declared is not None:
            await self.app(scope, receive, send)  # within the limit, and the server reads no more than declared
            return
        # chunked: read it here, up to the limit (the route would read it whole anyway), then hand it over
        parts, seen = [], 0
        while True:
            message = await receive()
            if message["type"] != "http.request":
                return  # the client went away
            parts.append(message.get("body", b""))
            seen += len(parts[-1])
            if seen > self.limit:
                await self._refuse(send)
                return
            if not message.get("more_body", False):
                break
        handed = False

        async def replay() -> Message:
            nonlocal handed
            if handed:
                return await receive()
            handed = True
            return {"type": "http.request", "body": b"".join(parts), "more_body": False}

        await self.app(scope, replay, send)

    async def _refuse(self, send: Any) -> None:
        body = _sentence(self.limit)
        await send({"type": "http.response.start", "status": 413,
                    "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode()),
                                (b"connection", b"close")]})
        await send({"type": "http.response.body", "body": body})
