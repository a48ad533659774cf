"""The domain language model: a trigram ARPA model and a dictionary built from one object map.

    lm, dic = domain_model(omap, cache_dir)     # folder named by the map's words; reused while they hold
    lm = context_model(omap, answer_sentences(["a black one", "the one on the left"]), cache_dir)

The ARPA file comes from PocketSphinx's own builder (``pocketsphinx.lm.ArpaBoLM``, what
``pocketsphinx_lm`` runs) with a small discount: the sentences are sampled from what the robot can
be told, so unseen word sequences should stay unlikely rather than get half of the mass.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import threading
from pathlib import Path

from ambinav.mapping.objectmap import ObjectMap
from ambinav.speech.pronounce import write_dictionary
from ambinav.speech.vocab import domain_corpus

DISCOUNT = 0.005
MAX_CONTEXT_MODELS = 32  # per map folder; the oldest go first
MODEL_VERSION = 13  # bump when the corpus or the dictionary rules change


def write_arpa(sentences: list[str], path: str | Path, discount: float = DISCOUNT) -> Path:
    """A back-off trigram model of ``sentences`` (lowercase words) in ARPA format."""
    from pocketsphinx.lm import ArpaBoLM

    text = "\n".join(sentences) + "\n"
    lm = ArpaBoLM(text=text, add_start=True, discount_mass=discount)
    lm.compute()
    buf = io.StringIO()
    lm.write(buf)
    path = Path(path)
    path.write_text(buf.getvalue(), encoding="utf-8")
    return path


def map_words(omap: ObjectMap | None) -> dict:
    """What the domain model depends on: ids, categories and colours (not positions)."""
    objs = omap.objects if omap else []
    return {"v": MODEL_VERSION, "objects": sorted([o.id, o.category, o.color or ""] for o in objs)}


def model_key(omap: ObjectMap | None) -> str:
    return hashlib.sha1(json.dumps(map_words(omap)).encode()).hexdigest()[:16]


def domain_model(omap: ObjectMap | None, cache_dir: str | Path) -> tuple[Path, Path]:
    """``(domain.lm, domain.dict)`` for this map, built once per set of map words (~1 s)."""
    folder = Path(cache_dir) / model_key(omap)
    lm, dic = folder / "domain.lm", folder / "domain.dict"
    if lm.is_file() and dic.is_file():
        return lm, dic
    folder.mkdir(parents=True, exist_ok=True)
    corpus = domain_corpus(omap)
    tmp_lm, tmp_dic = folder / f"domain.lm.{_tag()}", folder / f"domain.dict.{_tag()}"
    write_dictionary(sorted({w for s in corpus for w in s.split()}), tmp_dic)
    write_arpa(corpus, tmp_lm)
    tmp_dic.replace(dic)  # rename last, so a half-written model is never picked up
    tmp_lm.replace(lm)
    return lm, dic


def _tag() -> str:
    """A temporary file suffix of this process and thread: two builders of one model never collide."""
    return f"tmp{os.getpid()}-{threading.get_ident()}"


_CORPORA: dict[str, list[str]] = {}  # model key -> the map's domain corpus (~0.2 s to sample)


def _corpus(key: str, omap: ObjectMap | None) -> list[str]:
    if key not in _CORPORA:
        if len(_CORPORA) >= 8:
            _CORPORA.pop(next(iter(_CORPORA)))
        _CORPORA[key] = domain_corpus(omap)
    return _CORPORA[key]


def context_model(omap: ObjectMap | None, sentences: list[str], cache_dir: str | Path) -> Path:
    """The domain model with ``sentences`` (the answers one question expects) added, ~0.5 s once.

    Cached next to the map's model by the sentences' hash; at most MAX_CONTEXT_MODELS are kept.
    """
    key = model_key(omap)
    folder = Path(cache_dir) / key
    name = hashlib.sha1("\n".join(sentences).encode()).hexdigest()[:16]
    path = folder / f"context-{name}.lm"
    if path.is_file():
        return path
    folder.mkdir(parents=True, exist_ok=True)
    tmp = folder / f"context-{name}.lm.{_tag()}"
    write_arpa(_corpus(key, omap) + list(sentences), tmp)
    tmp.replace(path)
    old = sorted(folder.glob("context-*.lm"), key=lambda p: p.stat().st_mtime)
    for p in old[:-MAX_CONTEXT_MODELS]:
        p.unlink(missing_ok=True)
    return path
