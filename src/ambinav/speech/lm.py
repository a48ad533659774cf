"""The domain language model: a trigram ARPA model and a dictionary built from one object map.

    lm, dic = domain_model(omap, cache_dir)     # folder named by the map's words; reused while they hold

The ARPA file comes from PocketSphinx's own builder (``pocketsphinx.lm.ArpaBoLM``, what
``pocketsphinx_lm`` runs) with a small discount: the sentences are sampled from what the robot can
be told, so unseen word sequences should stay unlikely rather than get half of the mass.
"""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path

from ambinav.mapping.objectmap import ObjectMap
from ambinav.speech.pronounce import write_dictionary
from ambinav.speech.vocab import domain_corpus

DISCOUNT = 0.005
MODEL_VERSION = 10  # bump when the corpus or the dictionary rules change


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
    tmp_lm, tmp_dic = folder / "domain.lm.tmp", folder / "domain.dict.tmp"
    write_dictionary(sorted({w for s in corpus for w in s.split()}), tmp_dic)
    write_arpa(corpus, tmp_lm)
    tmp_dic.replace(dic)  # rename last, so a half-written model is never picked up
    tmp_lm.replace(lm)
    return lm, dic
