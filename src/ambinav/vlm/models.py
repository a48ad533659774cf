"""Model strings: which OpenAI-compatible Chat Completions endpoint and model to talk to.

    parse_model("openai:gpt-4o")
    parse_model("ollama:qwen2.5vl:7b")
    parse_model("vllm:http://gpu-box:8000/v1#Qwen/Qwen2.5-VL-7B-Instruct")

Grammar (the part before the first colon picks the provider; everything after it is the model,
so model names may contain colons)::

    openai:MODEL                  OpenAI; base URL from OPENAI_BASE_URL or the SDK's default
    ollama:MODEL                  Ollama's /v1 at OLLAMA_HOST or http://localhost:11434
    vllm:MODEL                    vLLM at http://localhost:8000/v1
    lmstudio:MODEL                LM Studio at http://localhost:1234/v1
    PROVIDER:http(s)://BASE#MODEL any of the above at another base URL
    http(s)://BASE#MODEL          any other OpenAI-compatible server

API keys come only from the environment: AMBINAV_VLM_API_KEY, else OPENAI_API_KEY (openai
only). Local servers that need no key get a placeholder, which they ignore. The key is kept
out of ``repr`` and out of every report.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from ambinav.errors import InputError

# provider -> (default base URL or None for the SDK default, structured outputs expected to work)
PROVIDERS: dict[str, tuple[str | None, bool]] = {
    "openai": (None, True),
    "ollama": ("http://localhost:11434/v1", True),
    "vllm": ("http://localhost:8000/v1", True),
    "lmstudio": ("http://localhost:1234/v1", True),
    "http": (None, True),  # a bare URL; structured outputs are tried and dropped on refusal
}

KEY_VARS = ("AMBINAV_VLM_API_KEY", "OPENAI_API_KEY")
NO_KEY = "not-needed"  # the SDK insists on a key; local servers ignore it


@dataclass(frozen=True)
class Endpoint:
    """A resolved model string. ``api_key`` never appears in repr, logs or reports."""

    provider: str
    model: str
    base_url: str | None
    structured_outputs: bool = True
    api_key: str = field(default=NO_KEY, repr=False)

    @property
    def label(self) -> str:
        """What reports may show: provider, model and base URL, never the key."""
        where = f" at {self.base_url}" if self.base_url else ""
        return f"{self.provider}:{self.model}{where}"


def parse_model(spec: str, env: dict | None = None) -> Endpoint:
    """Resolve a model string (grammar in the module docstring) against the environment."""
    env = os.environ if env is None else env
    spec = (spec or "").strip()
    if not spec:
        raise InputError("empty model string; give e.g. openai:gpt-4o or ollama:qwen2.5vl:7b.")
    if spec.startswith(("http://", "https://")):
        provider, rest = "http", spec
    else:
        provider, sep, rest = spec.partition(":")
        provider = provider.lower()
        if not sep or provider not in PROVIDERS or provider == "http":
            raise InputError(f"model string {spec!r}: start with one of "
                             f"{', '.join(p for p in PROVIDERS if p != 'http')}: or a http(s):// URL.")
    default_url, structured = PROVIDERS[provider]
    if rest.startswith(("http://", "https://")):
        base_url, sep, model = rest.partition("#")
        if not sep or not model.strip():
            raise InputError(f"model string {spec!r}: after a URL, name the model as URL#MODEL.")
        base_url = base_url.rstrip("/")
    else:
        base_url, model = default_url, rest
        if provider == "ollama" and env.get("OLLAMA_HOST"):
            host = env["OLLAMA_HOST"].rstrip("/")
            base_url = (host if host.startswith("http") else f"http://{host}") + "/v1"
        if provider == "openai" and env.get("OPENAI_BASE_URL"):
            base_url = env["OPENAI_BASE_URL"].rstrip("/")
    model = model.strip()
    if not model:
        raise InputError(f"model string {spec!r}: no model name.")
    key = env.get("AMBINAV_VLM_API_KEY") or (env.get("OPENAI_API_KEY") if provider == "openai" else None)
    if provider == "openai" and not key:
        raise InputError("openai models need an API key in AMBINAV_VLM_API_KEY or OPENAI_API_KEY.")
    return Endpoint(provider, model, base_url, structured, key or NO_KEY)
