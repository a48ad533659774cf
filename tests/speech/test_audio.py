"""Audio in: rates, channels, formats, and the recordings that hold no usable speech."""

from __future__ import annotations

import io

import numpy as np
import pytest
import soundfile as sf
from tests.speech.conftest import needs_espeak

from ambinav.speech.audio import MAX_SECONDS, SpeechError, add_noise, check_speech, decode_audio


def _wav(samples: np.ndarray, rate: int, subtype: str = "PCM_16", fmt: str = "WAV") -> bytes:
    buf = io.BytesIO()
    sf.write(buf, samples, rate, format=fmt, subtype=subtype)
    return buf.getvalue()


@needs_espeak
@pytest.mark.parametrize("rate,channels,subtype", [(8000, 1, "PCM_16"), (44100, 2, "PCM_24"),
                                                   (48000, 2, "FLOAT"), (16000, 1, "PCM_U8")])
def test_any_rate_and_channels_become_16k_mono(spoken, rate, channels, subtype):
    ref = decode_audio(spoken("go to the chair"))
    x = ref.samples
    from scipy.signal import resample_poly

    y = resample_poly(x, rate, 16000).astype(np.float32)
    if channels == 2:
        y = np.stack([y, 0.5 * y], axis=1)
    fmt = "WAV"
    a = decode_audio(_wav(y, rate, subtype, fmt))
    assert a.rate == 16000 and a.samples.ndim == 1
    assert abs(a.seconds - ref.seconds) < 0.01
    check_speech(a)  # still speech after the round trip


@needs_espeak
def test_ogg_opus_is_read(spoken):
    a = decode_audio(spoken("the red one"))
    b = decode_audio(_wav(a.samples, 16000, "OPUS", "OGG"))
    assert abs(b.seconds - a.seconds) < 0.1
    check_speech(b)


def _message(data: bytes) -> str:
    with pytest.raises(SpeechError) as e:
        check_speech(decode_audio(data, "turn.wav"))
    assert str(e.value).startswith("I did not catch that")
    return str(e.value)


def test_empty_upload():
    assert "empty" in _message(b"")


def test_not_audio():
    msg = _message(b"this is a text file, not a recording\n" * 10)
    assert "not audio I can read" in msg
    assert msg.endswith(").") and ".)" not in msg and ".." not in msg  # libsndfile's own full stop dropped


def test_raw_pcm_without_header():
    assert "not audio I can read" in _message((np.zeros(16000, "<i2") + 300).tobytes())


def test_silence():
    assert "silent" in _message(_wav(np.zeros(32000, np.float32), 16000))


def test_noise_only():
    rng = np.random.default_rng(0)
    assert "noise" in _message(_wav(0.2 * rng.standard_normal(48000).astype(np.float32), 16000))


@needs_espeak
def test_clipping(spoken):
    a = decode_audio(spoken("go to the chair"))
    assert "clipped" in _message(_wav(np.clip(a.samples * 30, -1, 1), 16000))


def test_too_short():
    assert "quarter" in _message(_wav(0.5 * np.ones(1000, np.float32), 16000))


def test_ten_minute_file_is_refused_before_decoding(tmp_path):
    n = 8000 * 600  # ten minutes at 8 kHz
    data = _wav(np.zeros(n, np.int16), 8000)
    msg = _message(data)
    assert "600 s" in msg and f"{MAX_SECONDS:.0f} s" in msg


def _webm(samples: np.ndarray) -> bytes:
    """WebM/Opus at 48 kHz, as Chrome's MediaRecorder sends it (encoded with PyAV)."""
    import av
    from scipy.signal import resample_poly

    buf = io.BytesIO()
    with av.open(buf, "w", format="webm") as box:
        st = box.add_stream("libopus", rate=48000)
        st.layout = "mono"
        frame = av.AudioFrame.from_ndarray(resample_poly(samples, 3, 1).astype(np.float32).reshape(1, -1),
                                           format="flt", layout="mono")
        frame.sample_rate = 48000
        for packet in [*st.encode(frame), *st.encode(None)]:
            box.mux(packet)
    return buf.getvalue()


@needs_espeak
def test_webm_opus_from_the_browser(spoken):
    pytest.importorskip("av")
    a = decode_audio(spoken("go to the red chair"))
    b = decode_audio(_webm(a.samples))
    assert b.rate == 16000 and abs(b.seconds - a.seconds) < 0.05
    check_speech(b)


def test_broken_webm():
    pytest.importorskip("av")
    with pytest.raises(SpeechError, match="I did not catch that: .*WebM"):
        decode_audio(b"\x1a\x45\xdf\xa3" + b"\x00" * 100)


@needs_espeak
def test_noise_at_snr(spoken):
    a = decode_audio(spoken("the one by the door"))
    b = add_noise(a, 10.0)
    speech = a.samples[np.abs(a.samples) > 0]
    noise = b.samples - a.samples
    assert b.samples.shape == a.samples.shape
    assert 0.3 < np.mean(noise ** 2) / np.mean(speech ** 2) * 10 < 3.0  # about -10 dB against speech
