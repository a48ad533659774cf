// Microphone button of the console (ambinav.speech): record PCM in the browser, POST it as WAV to
// /api/speech, and put the transcript into the turn box to be checked, edited and sent by the user.
// Nothing is sent to the dialogue from here.
"use strict";
(function () {
  const form = document.getElementById("say-form");
  const input = document.getElementById("say");
  if (!form || !input) return;
  const btn = document.createElement("button");
  btn.type = "button";
  btn.id = "mic";
  btn.className = "ghost";
  btn.dataset.testid = "mic";
  btn.title = "Say a turn: click, speak, click again; check the words, then Send";
  btn.textContent = "🎤";
  form.insertBefore(btn, document.getElementById("send"));
  const note = document.createElement("div");
  note.className = "hint";
  note.id = "mic-note";
  note.dataset.testid = "mic-note";
  form.parentNode.insertBefore(note, form.nextSibling);
  if (!(navigator.mediaDevices && window.AudioContext)) {
    btn.disabled = true;
    btn.title = "This browser cannot record here (a secure page is needed for the microphone)";
  }

  let rec = null;

  function wav(chunks, rate) {
    const n = chunks.reduce((a, c) => a + c.length, 0);
    const buf = new ArrayBuffer(44 + 2 * n);
    const v = new DataView(buf);
    const str = (o, s) => { for (let i = 0; i < s.length; i++) v.setUint8(o + i, s.charCodeAt(i)); };
    str(0, "RIFF"); v.setUint32(4, 36 + 2 * n, true); str(8, "WAVE"); str(12, "fmt ");
    v.setUint32(16, 16, true); v.setUint16(20, 1, true); v.setUint16(22, 1, true);
    v.setUint32(24, rate, true); v.setUint32(28, 2 * rate, true); v.setUint16(32, 2, true);
    v.setUint16(34, 16, true); str(36, "data"); v.setUint32(40, 2 * n, true);
    let o = 44;
    for (const c of chunks) for (let i = 0; i < c.length; i++, o += 2) {
      v.setInt16(o, Math.max(-1, Math.min(1, c[i])) * 32767, true);
    }
    return new Blob([buf], { type: "audio/wav" });
  }

  async function start() {
    const stream = await navigator.mediaDevices.getUserMedia({ audio: { channelCount: 1 } });
    const ctx = new AudioContext();
    const src = ctx.createMediaStreamSource(stream);
    const proc = ctx.createScriptProcessor(4096, 1, 1);
    const chunks = [];
    proc.onaudioprocess = (e) => chunks.push(new Float32Array(e.inputBuffer.getChannelData(0)));
    src.connect(proc);
    proc.connect(ctx.destination);
    rec = { stream, ctx, proc, chunks, rate: ctx.sampleRate };
    btn.classList.add("recording");
    btn.textContent = "■";
    note.textContent = "Listening… click 🎤 again when you are done.";
  }

  async function stop() {
    const r = rec;
    rec = null;
    btn.classList.remove("recording");
    btn.textContent = "🎤";
    r.proc.disconnect();
    r.stream.getTracks().forEach((t) => t.stop());
    await r.ctx.close();
    note.textContent = "Transcribing…";
    await send(wav(r.chunks, r.rate));
  }

  async function send(blob) {
    const headers = { "Content-Type": "audio/wav" };
    const token = sessionStorage.getItem("ambinav-token");
    if (token) headers["Authorization"] = "Bearer " + token;
    let out;
    try {
      const did = sessionStorage.getItem("ambinav-dialogue");  // the recogniser expects answers to its question
      const url = "/api/speech" + (did ? "?dialogue=" + encodeURIComponent(did) : "");
      const resp = await fetch(url, { method: "POST", headers, body: blob });
      out = await resp.json();
      if (!resp.ok) { note.textContent = out.error || "The speech service failed."; return; }
    } catch (e) {
      note.textContent = "The console did not answer.";
      return;
    }
    if (!out.ok) { note.textContent = out.message; return; }
    input.value = out.text;
    input.focus();
    const unknown = (out.unknown || []).length ? ` (not understood: ${out.unknown.join(", ")})` : "";
    const doubt = out.unsure && !unknown ? " I am not sure I heard that right." : "";
    note.textContent = `Heard: “${out.text}”${unknown}.${doubt} Check or edit it, then Send.`;
  }

  btn.addEventListener("click", () => {
    (rec ? stop() : start()).catch((e) => {
      rec = null;
      btn.classList.remove("recording");
      btn.textContent = "🎤";
      note.textContent = "I could not use the microphone: " + (e && e.message ? e.message : e);
    });
  });
  window.ambinavSpeech = { send };  // tests and scripts post a recording without a microphone
})();
