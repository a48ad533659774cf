"""Vision-language backends: marked views to any OpenAI-compatible Chat Completions model.

    ambinav bench run visdia-sim/dataset.json --resolver vlm:ollama:qwen2.5vl:7b --out runs/qwen
    ambinav bench tokens visdia-sim/dataset.json --json

``models`` (model strings), ``client`` (retries, deadline), ``prompts`` (versioned set-up and
mission instructions), ``parse`` (answers), ``views`` (image strategies), ``tokens`` (GPT-4o
accounting), ``resolver`` (the ``vlm`` and ``hybrid`` resolvers), ``bench_tokens``.
"""
