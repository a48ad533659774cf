"""One client for every OpenAI-compatible Chat Completions server, over the official SDK.

    client = ChatClient(parse_model("ollama:qwen2.5vl:7b"), timeout=30, retries=3)
    reply = client.complete(messages, deadline=time.monotonic() + 60)
    reply.text, reply.usage

Retries: HTTP 429 waits what ``Retry-After`` (or ``retry-after-ms``) says, else backs off
exponentially; 5xx, connection errors and timeouts back off exponentially with jitter. No
wait or request runs past ``deadline`` (a ``time.monotonic()`` instant: the turn's overall
budget). Other 4xx end at once. Every failure raises VLMError with one sentence that never
contains the API key. A server that rejects ``response_format`` (structured outputs) is asked
again without it, and the client remembers that for the rest of its life.
"""

from __future__ import annotations

import email.utils
import random
import re
import time
from dataclasses import dataclass, field

from ambinav.errors import AmbinavError
from ambinav.vlm.models import Endpoint


class VLMError(AmbinavError):
    """The model could not be reached or gave no usable answer in time."""


@dataclass
class Completion:
    text: str
    finish_reason: str | None = None
    refusal: str | None = None
    usage: dict = field(default_factory=dict)  # server-reported prompt/completion tokens
    attempts: int = 1
    structured: bool = False  # whether response_format was honoured


class ChatClient:
    """Chat Completions over ``openai.OpenAI`` with our own retry and deadline policy."""

    def __init__(self, endpoint: Endpoint, *, timeout: float = 60.0, retries: int = 3,
                 backoff: float = 1.0, max_backoff: float = 20.0, temperature: float | None = 0.0):
        # the SDK is an edge dependency: imported only when a VLM is used
        from openai import OpenAI

        self.endpoint = endpoint
        self.timeout = float(timeout)
        self.retries = int(retries)
        self.backoff = float(backoff)
        self.max_backoff = float(max_backoff)
        self.temperature = temperature
        self.structured = endpoint.structured_outputs
        kwargs = {"api_key": endpoint.api_key, "max_retries": 0, "timeout": self.timeout}
        if endpoint.base_url:
            kwargs["base_url"] = endpoint.base_url
        self._sdk = OpenAI(**kwargs)

    def __repr__(self) -> str:
        return f"ChatClient({self.endpoint.label})"

    def complete(self, messages: list[dict], *, response_format: dict | None = None,
                 max_tokens: int = 400, deadline: float | None = None) -> Completion:
        """Send one request (retrying as the module docstring says) and return the answer."""
        import openai

        deadline = time.monotonic() + self.timeout * (self.retries + 1) if deadline is None else deadline
        use_format = response_format if self.structured else None
        attempt = 0
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0.05:
                raise VLMError(f"no answer from {self.endpoint.label} within the turn's deadline.")
            attempt += 1
            body = {"model": self.endpoint.model, "messages": messages, "max_tokens": max_tokens,
                    "timeout": min(self.timeout, remaining)}
            if self.temperature is not None:
                body["temperature"] = self.temperature
            if use_format is not None:
                body["response_format"] = use_format
            try:
                resp = self._sdk.chat.completions.create(**body)
                return _completion(resp, attempt, use_format is not None)
            except (openai.BadRequestError, openai.UnprocessableEntityError) as e:
                if use_format is not None:  # the server does not do structured outputs: plain text
                    self.structured, use_format = False, None
                    attempt -= 1
                    continue
                raise VLMError(f"{self.endpoint.label} rejected the request (HTTP {e.status_code}): "
                               f"{_brief(e, self.endpoint.api_key)}.") from None
            except openai.RateLimitError as e:
                wait = _retry_after(e.response) or self._backoff(attempt)
                why = f"rate-limited (HTTP 429, asked to wait {wait:.1f} s)"
            except openai.InternalServerError as e:
                wait, why = self._backoff(attempt), f"server error (HTTP {e.status_code})"
            except openai.APITimeoutError:
                wait, why = self._backoff(attempt), "timed out"
            except openai.APIConnectionError:
                wait, why = self._backoff(attempt), "connection failed"
            except openai.APIStatusError as e:
                if e.status_code >= 500:
                    wait, why = self._backoff(attempt), f"server error (HTTP {e.status_code})"
                else:
                    hint = " (check AMBINAV_VLM_API_KEY)" if e.status_code in (401, 403) else ""
                    raise VLMError(f"{self.endpoint.label} refused the request (HTTP "
                                   f"{e.status_code}){hint}: {_brief(e, self.endpoint.api_key)}.") from None
            except (openai.OpenAIError, ValueError, TypeError, AttributeError) as e:
                # a 200 whose body is not a chat completion (HTML, truncated JSON, wrong shape)
                wait, why = self._backoff(attempt), f"unreadable response ({type(e).__name__})"
            if attempt > self.retries:
                raise VLMError(f"{self.endpoint.label} {why}; gave up after {attempt} attempts.")
            if time.monotonic() + wait >= deadline:
                raise VLMError(f"{self.endpoint.label} {why}; the turn's deadline leaves no time to retry.")
            time.sleep(wait)

    def _backoff(self, attempt: int) -> float:
        return min(self.max_backoff, self.backoff * 2 ** (attempt - 1)) * random.uniform(0.75, 1.0)


def _completion(resp, attempt: int, structured: bool) -> Completion:
    """Pull the text out of an SDK response; raises ValueError when it is not a completion."""
    choices = getattr(resp, "choices", None)
    if not choices:
        raise ValueError("no choices")
    choice = choices[0]
    msg = choice.message
    usage = {}
    u = getattr(resp, "usage", None)
    if u is not None:
        usage = {"prompt_tokens": int(getattr(u, "prompt_tokens", 0) or 0),
                 "completion_tokens": int(getattr(u, "completion_tokens", 0) or 0)}
    return Completion(text=(msg.content or "") if msg is not None else "",
                      finish_reason=choice.finish_reason, refusal=getattr(msg, "refusal", None),
                      usage=usage, attempts=attempt, structured=structured)


def _retry_after(response) -> float | None:
    """Seconds a 429 asks us to wait: ``retry-after-ms``, ``Retry-After`` seconds or HTTP date."""
    headers = getattr(response, "headers", None) or {}
    try:
        if headers.get("retry-after-ms"):
            return max(0.0, float(headers["retry-after-ms"]) / 1000.0)
        value = headers.get("retry-after")
        if not value:
            return None
        try:
            return max(0.0, float(value))
        except ValueError:
            when = email.utils.parsedate_to_datetime(value)
            return max(0.0, when.timestamp() - time.time())
    except (TypeError, ValueError):
        return None


def _brief(e, key: str) -> str:
    """The server's error message, short, with anything key-like blanked (servers echo keys)."""
    msg = " ".join(str(getattr(e, "message", "") or e).split())
    if key and len(key) >= 4:
        msg = msg.replace(key, "***")
    msg = re.sub(r"\b(sk|key|api)[-_][A-Za-z0-9_\-*]{6,}", "***", msg)
    return msg[:200] or "no message"
