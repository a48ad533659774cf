"""Reading speech audio: WAV/FLAC/OGG (Vorbis, Opus) at any rate, mono or stereo -> 16 kHz mono float32.

    audio = load_audio("command.wav")      # Audio(samples (n,) float32 in [-1, 1], rate 16000)
    check_speech(audio)                     # raises SpeechError("I did not catch that: ...")

Browser recordings: Firefox's Ogg/Opus is read by libsndfile; Chrome's WebM/Opus needs PyAV
(``pip install 'ambinav[webm]'``, the ``av`` wheel bundles FFmpeg's decoders). Without it the
console records 16-bit PCM WAV itself.
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass
from math import gcd
from pathlib import Path

import numpy as np

from ambinav.errors import InputError

TARGET_RATE = 16000
MAX_SECONDS = 60.0  # a command is a sentence or two; longer input is refused, not silently cut
_WEBM_MAGIC = b"\x1a\x45\xdf\xa3"


class SpeechError(InputError):
    """The audio holds no usable speech; the message starts with "I did not catch that"."""


@dataclass
class Audio:
    samples: np.ndarray  # (n,) float32, mono, [-1, 1]
    rate: int

    @property
    def seconds(self) -> float:
        return len(self.samples) / float(self.rate)

    def pcm16(self) -> bytes:
        """Little-endian 16-bit PCM bytes, as PocketSphinx reads them."""
        return (np.clip(self.samples, -1.0, 1.0) * 32767.0).astype("<i2").tobytes()

    def wav_bytes(self) -> bytes:
        import soundfile as sf

        buf = io.BytesIO()
        sf.write(buf, self.samples, self.rate, format="WAV", subtype="PCM_16")
        return buf.getvalue()


def decode_audio(data: bytes, name: str = "the recording") -> Audio:
    """Decode an in-memory audio file to 16 kHz mono; length is checked before samples are read."""
    import soundfile as sf

    if not data:
        raise SpeechError(f"I did not catch that: {name} is empty.")
    if data[:4] == _WEBM_MAGIC:
        return _decode_webm(data, name)
    try:
        with sf.SoundFile(io.BytesIO(data)) as f:
            if f.samplerate <= 0 or f.channels <= 0:
                raise SpeechError(f"I did not catch that: {name} has no audio channels.")
            _check_length(f.frames / f.samplerate, name)
            samples = f.read(dtype="float32", always_2d=True)
            rate = f.samplerate
    except SpeechError:
        raise
    except (RuntimeError, sf.LibsndfileError, TypeError, ValueError) as e:
        raise SpeechError(f"I did not catch that: {name} is not audio I can read "
                          f"(WAV, FLAC or Ogg expected; {_first_line(e)}).") from None
    return to_mono_16k(samples, rate, name)


def load_audio(path: str | Path) -> Audio:
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such audio file.")
    return decode_audio(path.read_bytes(), str(path))


def to_mono_16k(samples: np.ndarray, rate: int, name: str = "the recording") -> Audio:
    """``(n,)`` or ``(n, channels)`` samples at any rate -> 16 kHz mono (polyphase resampling)."""
    from scipy.signal import resample_poly

    samples = np.asarray(samples, dtype=np.float32)
    if samples.ndim == 2:
        samples = samples.mean(axis=1)
    if rate <= 0:
        raise SpeechError(f"I did not catch that: {name} has an invalid sample rate ({rate}).")
    _check_length(len(samples) / rate, name)
    samples = np.nan_to_num(samples, nan=0.0, posinf=0.0, neginf=0.0)
    if rate != TARGET_RATE and len(samples):
        g = gcd(int(rate), TARGET_RATE)
        samples = resample_poly(samples, TARGET_RATE // g, int(rate) // g).astype(np.float32)
    return Audio(samples, TARGET_RATE)


def _check_length(seconds: float, name: str) -> None:
    if seconds > MAX_SECONDS:
        raise SpeechError(f"I did not catch that: {name} is {seconds:.0f} s long; "
                          f"say one request of at most {MAX_SECONDS:.0f} s.")


def _decode_webm(data: bytes, name: str) -> Audio:
    try:
        import av
    except ImportError:
        raise SpeechError(f"I did not catch that: {name} is WebM, which needs the optional PyAV "
                          "decoder (pip install av); send WAV instead.") from None
    try:
        with av.open(io.BytesIO(data)) as box:
            stream = box.streams.audio[0]
            resampler = av.AudioResampler(format="flt", layout="mono", rate=TARGET_RATE)
            chunks, total = [], 0
            for frame in box.decode(stream):
                for out in resampler.resample(frame):
                    chunks.append(out.to_ndarray().reshape(-1))
                    total += chunks[-1].size
                _check_length(total / TARGET_RATE, name)
    except SpeechError:
        raise
    except (av.error.FFmpegError, IndexError, ValueError) as e:
        raise SpeechError(f"I did not catch that: {name} is not WebM audio I can read ({_first_line(e)}).") from None
    samples = np.concatenate(chunks).astype(np.float32) if chunks else np.zeros(0, np.float32)
    return to_mono_16k(samples, TARGET_RATE, name)


def check_speech(audio: Audio) -> dict:
    """Reject audio with no usable speech; return level statistics for the record.

    Too short, silent (peak below -50 dBFS), heavily clipped, or steady noise only (the loud
    frames barely louder than the quiet ones) each get a message starting "I did not catch that".
    """
    x = audio.samples
    if audio.seconds < 0.25:
        raise SpeechError("I did not catch that: the recording is shorter than a quarter of a second.")
    peak = float(np.max(np.abs(x)))
    if peak < 10 ** (-50 / 20):
        raise SpeechError("I did not catch that: the recording is silent.")
    frame = int(0.02 * audio.rate)
    n = len(x) // frame
    energy = np.sqrt(np.mean(x[: n * frame].reshape(n, frame) ** 2, axis=1) + 1e-12)
    db = 20 * np.log10(energy)
    dynamic = float(np.percentile(db, 95) - np.percentile(db, 10))
    clipped = float(np.mean(np.abs(x) > 0.99))
    stats = {"seconds": round(audio.seconds, 2), "peak_dbfs": round(float(20 * np.log10(peak)), 1),
             "dynamic_db": round(dynamic, 1), "clipped": round(clipped, 4)}
    if clipped > 0.02:
        raise SpeechError(f"I did not catch that: {clipped:.0%} of the recording is clipped; "
                          "speak a little further from the microphone.")
    if dynamic < 6.0:
        raise SpeechError("I did not catch that: I hear only steady noise, no speech.")
    return stats


def pad(audio: Audio, seconds: float = 0.3) -> Audio:
    """Silence before and after: the recogniser needs a little lead-in to settle."""
    z = np.zeros(int(seconds * audio.rate), np.float32)
    return Audio(np.concatenate([z, audio.samples, z]), audio.rate)


def add_noise(audio: Audio, snr_db: float, seed: int = 0) -> Audio:
    """White noise at ``snr_db`` relative to the speech power (frames above -40 dB of the peak)."""
    x = audio.samples
    rng = np.random.default_rng(seed)
    frame = int(0.02 * audio.rate)
    n = max(len(x) // frame, 1)
    p = np.mean(x[: n * frame].reshape(n, -1) ** 2, axis=1) if len(x) >= frame else np.array([np.mean(x ** 2)])
    speech = float(np.mean(p[p > p.max() * 1e-4])) if p.max() > 0 else 0.0
    noise = rng.standard_normal(len(x)).astype(np.float32) * np.float32(np.sqrt(speech / 10 ** (snr_db / 10)))
    return Audio(np.clip(x + noise, -1.0, 1.0).astype(np.float32), audio.rate)


def _first_line(e: Exception) -> str:
    text = re.sub(r"<[^>]*>:?\s*", "", str(e)).strip()  # drop reprs such as <_io.BytesIO object ...>
    text = re.sub(r"^Error opening\s*", "", text).strip()
    # no closing full stop: the message goes inside "(...)." of a sentence of ours
    text = text.splitlines()[0][:160].rstrip(" .") if text else ""
    return text or e.__class__.__name__
