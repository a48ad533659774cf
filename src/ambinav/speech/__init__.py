"""Speech to text and text to speech: ``ambinav transcribe``, ``chat --voice``, the console's microphone.

    from ambinav.speech.service import transcribe_for_dialogue
    transcribe_for_dialogue(open("turn.wav", "rb").read(), omap)["text"]

audio (decode, checks), vocab + lm + pronounce (the domain model), stt + sphinx (backends),
tts (espeak-ng, remote), service (one call for callers), voice (chat's turns), wer (scoring).
"""
