"""The console's HTTP side: the page at ``/``, the JSON API under ``/api`` (``/openapi.json``).

    app = create_app(ConsoleConfig(data=Path("out/console")), token="...")
    uvicorn.run(app, host="127.0.0.1", port=8000)

Security: every POST and DELETE needs ``Authorization: Bearer <token>``; reads are open when
the console is bound to loopback (and then only for a loopback Host name, against DNS
rebinding) and need the token too when it is exposed. Bodies are capped
at ``MAX_BODY`` bytes (413 beyond), a turn at ``MAX_TEXT`` characters. No route turns a
request string into a file path: views are looked up by the current map's sweep ids, and
the page's files come from a fixed table. Errors are ``{"error": "one sentence"}``.
"""

from __future__ import annotations

import math
import secrets
from contextlib import asynccontextmanager
from importlib import resources
from typing import Literal

import cv2
import numpy as np
from fastapi import FastAPI, Query, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from pydantic import BaseModel, Field

from ambinav.errors import AmbinavError, NotFoundError
from ambinav.web.console import ConflictError, Console, ConsoleConfig, is_loopback

MAX_BODY = 16 * 1024  # bytes of a request body
MAX_SPEECH_BODY = 4 * 1024 * 1024  # a recorded turn (/api/speech): about two minutes of 16 kHz WAV
MAX_TEXT = 500  # characters of one turn
MUTATING = ("POST", "PUT", "PATCH", "DELETE")
STATIC = {"index.html": "text/html; charset=utf-8", "app.js": "text/javascript; charset=utf-8",
          "style.css": "text/css; charset=utf-8", "speech.js": "text/javascript; charset=utf-8"}
SECURITY_HEADERS = {
    "X-Content-Type-Options": "nosniff", "X-Frame-Options": "DENY", "Referrer-Policy": "no-referrer",
    "Content-Security-Policy": "default-src 'self'; img-src 'self' blob: data:; object-src 'none'; "
                               "base-uri 'none'; frame-ancestors 'none'",
}


class FiniteJSON(JSONResponse):
    """JSON with NaN and infinities as null (a navigator may report an infinite clearance)."""

    def render(self, content) -> bytes:
        import json

        return json.dumps(_finite(content), ensure_ascii=False, allow_nan=False, separators=(",", ":")).encode()


def _finite(x):
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_finite(v) for v in x]
    return x


class Turn(BaseModel):
    text: str = Field(min_length=1, max_length=MAX_TEXT, description="What the user says.")


class NewMission(BaseModel):
    target: str = Field(min_length=1, max_length=100, description="Object id of the current map.")
    action: Literal["go_to", "find", "take", "bring", "look_at", "wait_at"] = "go_to"
    time: str | None = Field(None, max_length=100, description="When: 'in 10 minutes', '15:00', ISO 8601; none = now.")
    priority: int = Field(0, ge=-100, le=100)


class BodyLimit:
    """ASGI middleware: 413 for bodies over ``limit`` bytes, announced or streamed (chunked).

    Bodies are small here, so the whole body is read first (never more than ``limit`` + one
    chunk) and handed on in one piece."""

    def __init__(self, app, limit: int = MAX_BODY):
        self.app, self.limit = app, limit

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http" or scope["method"] not in MUTATING:
            return await self.app(scope, receive, send)
        limit = MAX_SPEECH_BODY if scope.get("path") == "/api/speech" else self.limit
        for k, v in scope.get("headers", []):
            if k == b"content-length" and (not v.isdigit() or int(v) > limit):
                return await _send_json(send, 413, f"the request body is larger than {limit} bytes.")
        body, more = b"", True
        while more:
            msg = await receive()
            if msg["type"] != "http.request":
                return  # the client went away
            body += msg.get("body", b"")
            more = msg.get("more_body", False)
            if len(body) > limit:
                return await _send_json(send, 413, f"the request body is larger than {limit} bytes.")
        done = False

        async def replay():
            nonlocal done
            if not done:
                done = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        await self.app(scope, replay, send)


async def _send_json(send, status: int, error: str) -> None:
    import json

    body = json.dumps({"error": error}).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]})
    await send({"type": "http.response.body", "body": body})


def create_app(cfg: ConsoleConfig, token: str, *, console: Console | None = None, start: bool = True) -> FastAPI:
    """The FastAPI app over a Console (made from ``cfg`` unless given); starts it with the app."""
    if not token or len(token) < 8:
        raise ValueError("the API token must have at least 8 characters")
    con = console or Console(cfg)
    open_reads = is_loopback(cfg.host)

    @asynccontextmanager
    async def lifespan(app: FastAPI):
        if start:
            con.start()
        yield
        con.stop()

    app = FastAPI(title="ambinav console", version="1", lifespan=lifespan, docs_url=None, redoc_url=None,
                  default_response_class=FiniteJSON,
                  description="Talk to the robot, watch its map and views, queue and cancel missions. "
                              "POST and DELETE need 'Authorization: Bearer TOKEN'.")
    app.state.console = con

    @app.middleware("http")
    async def guard(request: Request, call_next):
        path = request.url.path
        needs = request.method in MUTATING or (not open_reads and (path.startswith("/api") or path == "/openapi.json"))
        if needs and not _authorised(request, token):
            return JSONResponse({"error": "this request needs the console's token: "
                                          "'Authorization: Bearer TOKEN'."}, 401,
                                headers={"WWW-Authenticate": "Bearer"})
        response = await call_next(request)
        for k, v in SECURITY_HEADERS.items():
            response.headers.setdefault(k, v)
        if path.startswith("/api"):
            response.headers.setdefault("Cache-Control", "no-store")
        return response

    app.add_middleware(BodyLimit)
    if open_reads:  # open reads on loopback: refuse other Host names (DNS rebinding)
        from starlette.middleware.trustedhost import TrustedHostMiddleware

        app.add_middleware(TrustedHostMiddleware, allowed_hosts=["127.0.0.1", "localhost", "::1", "[::1]"])

    @app.exception_handler(AmbinavError)
    async def ambinav_error(request: Request, e: AmbinavError):
        code = 404 if isinstance(e, NotFoundError) else 409 if isinstance(e, ConflictError) else 400
        return JSONResponse({"error": str(e)}, code)

    @app.exception_handler(RequestValidationError)
    async def bad_request(request: Request, e: RequestValidationError):
        errs = e.errors()
        if not errs:
            return JSONResponse({"error": "the request is not valid."}, 422)
        first = errs[0]
        where = ".".join(str(x) for x in first.get("loc", ()) if x != "body") or "body"
        return JSONResponse({"error": f"{where}: {str(first.get('msg') or 'invalid').rstrip(' .')}."}, 422)

    # -- the page ------------------------------------------------------------------------------

    @app.get("/", include_in_schema=False)
    def index():
        return _static("index.html")

    @app.get("/static/{name}", include_in_schema=False)
    def static(name: str):
        if name not in STATIC:  # a fixed table: nothing from the request reaches the file system
            raise NotFoundError(f"no such file {name!r}.")
        return _static(name)

    # -- reads -------------------------------------------------------------------------------

    @app.get("/api/state", summary="Robot, map, running job and missions, for polling")
    def state():
        return con.state()

    @app.get("/api/map", summary="The current object map with footprints, colours and the grid's geometry")
    def get_map():
        return con.map_json()

    @app.get("/api/map/grid.png", summary="The occupancy map, one pixel per cell, north up")
    def grid_png():
        from ambinav.mapping.occupancy import FREE, OCCUPIED

        g = con.grid()
        img = np.full(g.shape, 205, np.uint8)
        img[g.data == FREE] = 255
        img[g.data == OCCUPIED] = 60
        return _png(img[::-1])

    @app.get("/api/views", summary="Views of the current map's sweeps and the objects seen in each")
    def views():
        return con.views()

    @app.get("/api/views/{sweep}/{index}.jpg", summary="One view with the objects marked; candidates highlighted")
    def view_image(sweep: str, index: int, highlight: str = Query("", max_length=4000),
                   width: int = Query(640, ge=64, le=2048),
                   shown: int | None = Query(None, ge=32, le=4096, description="CSS pixels it is shown at: tags stay readable"),
                   every: bool = Query(False, alias="all", description="Draw every object, the highlighted ones emphasised")):
        ids = [h for h in highlight.split(",") if h][:200]
        img = con.marked_view(sweep, index, ids, width=width, shown=shown, only=not every)
        ok, buf = cv2.imencode(".jpg", cv2.cvtColor(img, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, 85])
        return Response(buf.tobytes(), media_type="image/jpeg")

    @app.get("/api/missions", summary="Missions in queue order, finished last")
    def missions():
        return con.missions()

    @app.get("/api/missions/{mission_id}", summary="One mission and its history")
    def mission(mission_id: str):
        m = con.sched.get(mission_id).to_dict()
        m.pop("map", None)
        m.pop("grid", None)
        return {**m, "events": con.sched.events(mission_id)}

    @app.get("/api/dialogues", summary="Recent dialogues, newest first")
    def dialogues():
        return [con.dialogue(d.id) for d in con.store.list_dialogues()]

    @app.get("/api/dialogues/{dialogue_id}", summary="One dialogue: its turns, transcript, target, mission")
    def dialogue(dialogue_id: str):
        return con.dialogue(dialogue_id)

    @app.get("/api/jobs/{job_id}", summary="A mapping or sweep job and its progress")
    def job(job_id: str):
        j = con.jobs.get(job_id)
        if j is None:
            raise NotFoundError(f"there is no job {job_id!r}.")
        return j.to_dict()

    # -- writes ------------------------------------------------------------------------------

    @app.post("/api/dialogues", status_code=201, summary="Start a new request")
    def new_dialogue():
        return con.dialogue(con.new_dialogue())

    @app.post("/api/dialogues/{dialogue_id}/turns", summary="Say one turn; a single target queues the mission")
    def say(dialogue_id: str, turn: Turn):
        return con.say(dialogue_id, turn.text)

    @app.post("/api/missions", status_code=201, summary="Queue a mission to an object")
    def add_mission(m: NewMission):
        out = con.add_mission(m.target, action=m.action, when=m.time, priority=m.priority).to_dict()
        out.pop("map", None)
        out.pop("grid", None)
        return out

    @app.delete("/api/missions/{mission_id}", summary="Cancel a mission (an active one stops driving)")
    def cancel(mission_id: str):
        return con.cancel(mission_id).to_dict()

    @app.post("/api/speech", summary="Transcribe a recorded turn (WAV/Ogg body); the page shows it to edit and send")
    async def speech(request: Request):
        from starlette.concurrency import run_in_threadpool

        from ambinav.speech.service import stt_from_env, transcribe_for_dialogue

        body = await request.body()
        omap = con._need_map().omap
        ctx = con.speech_context(request.query_params.get("dialogue"))  # ?dialogue=ID: expect its answers
        return await run_in_threadpool(transcribe_for_dialogue, body, omap, stt_from_env(), "the recording", ctx)

    @app.post("/api/sweeps", status_code=202, summary="Take a new sweep where the robot stands and re-map")
    def sweep():
        return con.start_sweep().to_dict()

    return app


def _authorised(request: Request, token: str) -> bool:
    got = request.headers.get("authorization", "")
    scheme, _, value = got.partition(" ")
    return scheme.lower() == "bearer" and secrets.compare_digest(value.strip().encode(), token.encode())


def _static(name: str) -> Response:
    data = resources.files("ambinav.web").joinpath("static", name).read_bytes()
    return Response(data, media_type=STATIC[name])


def _png(img: np.ndarray) -> Response:
    ok, buf = cv2.imencode(".png", img)
    return Response(buf.tobytes(), media_type="image/png")
