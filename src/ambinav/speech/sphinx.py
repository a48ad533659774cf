"""PocketSphinx backends: ``sphinx`` (domain model of the map) and ``sphinx-general`` (the baseline).

    stt = SphinxSTT(omap)                  # builds the domain model on first use (~1 s)
    stt.transcribe(load_audio("go.wav"))   # Transcript(text='go to the red chair', ...)
    stt.transcribe(audio, session.ctx)     # expecting the answers to the robot's last question
    stt.set_map(new_map)                   # the model is rebuilt only if ids/categories/colours changed

Each utterance is decoded PASSES (4) times from the model's initial cepstral mean: the first
passes only adapt the live mean normalisation to this speaker and microphone, the last one is
kept. On short commands this lowers the word error rate a lot (a first pass starts from a mean
fitted to other recordings; PocketSphinx's batch mean over the utterance did no better than two
passes), and it makes the result independent of earlier utterances.
Audio goes in 4096-byte chunks with 0.3 s of silence around it: one ``full_utt`` buffer came
back truncated ("go" for "go to the chair").

Before decoding, a noise floor 35 dB below the speech is added (``noise_floor``). A microphone
never records digital zeros, but synthesised or gated audio does (espeak-ng pads and separates
words with them), and PocketSphinx's log-energy features of an all-zero frame are extreme values
that throw the live mean normalisation and the first and last phones: on a development set of
our own (simulated-user dialogues in generated rooms) this alone took the word error rate from
23.5 % to 10.9 %. A real recording's own floor is usually louder, so there it changes little.

With a DialogueContext (``transcribe(audio, ctx)``) the utterance is decoded with the model of
that dialogue state: the map's corpus plus answers to the robot's last question (its choices as
offered and shortened, the candidates' ids; ``vocab.answer_sentences``), built once per question
(~0.5 s) and kept as a second search of the same decoder. A real robot knows what it asked.
"""

from __future__ import annotations

import tempfile
import threading
import time
from collections import OrderedDict
from pathlib import Path

from ambinav.mapping.objectmap import ObjectMap
from ambinav.speech.audio import Audio, add_noise, check_speech, pad
from ambinav.speech.lm import context_model, domain_model, model_key
from ambinav.speech.stt import Transcript, _nothing, clean_text, expected_answers, register_stt
from ambinav.speech.vocab import answer_sentences

CHUNK = 4096
FLOOR_DB = 35.0  # the added noise floor, below the speech power (swept 30-50 dB on the dev set)
PASSES = 4  # decoding passes, the last one kept (dev set WER 8.6 % with 2, 6.4 % with 3, 5.9 % with 4)
MAX_DECODERS = 8  # each holds the acoustic model (tens of MB); older maps are reloaded on use
MAX_SEARCHES = 8  # context models loaded per decoder (a few MB each)
# (lm, dict) -> (decoder, initial cmn, lock, {context lm path: search name})
_DECODERS: OrderedDict[tuple, tuple] = OrderedDict()
_GLOBAL_LOCK = threading.Lock()


def model_dir() -> Path:
    from pocketsphinx import get_model_path

    return Path(get_model_path())


def default_cache() -> Path:
    return Path(tempfile.gettempdir()) / "ambinav-speech"


def _decoder(lm: str | None, dic: str | None):
    """One PocketSphinx decoder per model, shared by all callers (loading takes up to seconds)."""
    import pocketsphinx

    key = (lm, dic)
    with _GLOBAL_LOCK:
        if key in _DECODERS:
            _DECODERS.move_to_end(key)
        else:
            while len(_DECODERS) >= MAX_DECODERS:
                _DECODERS.popitem(last=False)  # a caller still holding it keeps it alive
            pocketsphinx.set_loglevel("FATAL")
            kw = {"loglevel": "FATAL"}
            if lm is not None:
                kw.update(hmm=str(model_dir() / "en-us" / "en-us"), lm=lm, dict=dic)
            dec = pocketsphinx.Decoder(**kw)
            _DECODERS[key] = (dec, dec.get_cmn(False), threading.Lock(), OrderedDict())
        return _DECODERS[key]


def use_search(dec, searches: OrderedDict, lm: Path | None) -> str:
    """Activate the context model ``lm`` (loading it once) or, for None, the map's own model.

    Call with the decoder's lock held. Words of the context the dictionary lacks are added.
    """
    import pocketsphinx

    if lm is None:
        dec.activate_search("_default")
        return "_default"
    key = str(lm)
    if key in searches:
        searches.move_to_end(key)
    else:
        while len(searches) >= MAX_SEARCHES:
            dec.remove_search(searches.popitem(last=False)[1])
        name = f"context{abs(hash(key)) % 10**12}"
        model = pocketsphinx.NGramModel(dec.config, dec.logmath, key)
        dec.add_lm(name, model)
        searches[key] = name
    dec.activate_search(searches[key])
    return searches[key]


def decode_pcm(dec, cmn0: str, pcm: bytes, passes: int = 2) -> str:
    """The hypothesis for 16 kHz 16-bit mono PCM; every pass starts from ``cmn0``."""
    dec.set_cmn(cmn0)
    for _ in range(passes):
        dec.start_utt()
        for i in range(0, len(pcm), CHUNK):
            dec.process_raw(pcm[i:i + CHUNK], False, False)
        dec.end_utt()
    hyp = dec.hyp()
    return hyp.hypstr if hyp is not None else ""


def noise_floor(audio: Audio, below_db: float = FLOOR_DB) -> Audio:
    """``audio`` (padded with its silence) plus white noise ``below_db`` under its speech power.

    Seeded by the length, so one recording always decodes the same way.
    """
    return add_noise(audio, below_db, seed=len(audio.samples))


@register_stt("sphinx")
class SphinxSTT:
    """PocketSphinx with a trigram model and dictionary of what can be said about this map."""

    name = "sphinx"

    def __init__(self, arg: str | None = None, omap: ObjectMap | None = None, general: bool = False,
                 cache_dir: str | Path | None = None, passes: int = PASSES):
        self.omap = omap
        self.general = general
        self.cache_dir = Path(cache_dir) if cache_dir else default_cache()
        self.passes = passes
        if general:
            self.name = "sphinx-general"

    def set_map(self, omap: ObjectMap | None) -> None:
        self.omap = omap

    @property
    def model(self) -> str:
        """``general`` or the key of the domain model in use (changes with the map's words)."""
        return "general" if self.general else model_key(self.omap)

    def decoder(self):
        if self.general:
            return _decoder(None, None)
        lm, dic = domain_model(self.omap, self.cache_dir)
        return _decoder(str(lm), str(dic))

    def context_model(self, context) -> Path | None:
        """The model of this dialogue state: the map's, plus the answers to the robot's last question."""
        labels, ids = expected_answers(context)
        if self.general or not (labels or ids):
            return None
        return context_model(self.omap, answer_sentences(labels, ids), self.cache_dir)

    def transcribe(self, audio: Audio, context=None) -> Transcript:
        """``context``: the DialogueContext the answer belongs to (None: any turn of this map)."""
        stats = check_speech(audio)
        dec, cmn0, lock, searches = self.decoder()
        t0 = time.perf_counter()
        lm = self.context_model(context)
        with lock:
            use_search(dec, searches, lm)
            raw = decode_pcm(dec, cmn0, noise_floor(pad(audio)).pcm16(), self.passes)
            prob = dec.get_prob() if raw else 0.0
        text = clean_text(raw, self.omap)
        if not text:
            raise _nothing(self.name)
        return Transcript(text, raw, self.name, time.perf_counter() - t0, stats, confidence=round(float(prob), 4),
                          context=lm is not None)


@register_stt("sphinx-general")
def _general(arg: str | None = None, omap: ObjectMap | None = None) -> SphinxSTT:
    return SphinxSTT(omap=omap, general=True)
