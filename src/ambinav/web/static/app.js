// The ambinav operator console: chat, views, map and missions over the JSON API under /api.
// Plain DOM, no build step; all text from the server goes in through textContent.
"use strict";

const $ = (id) => document.getElementById(id);
const S = {
  token: null, map: null, views: [], dialogue: null, candidates: [], target: null,
  mapImg: null, robot: null, missions: [], mapId: null, busy: false, xform: null, jobId: null,
};

// -- token: from the address fragment (#token=...) once, then this tab's sessionStorage --------
(function initToken() {
  const m = location.hash.match(/token=([^&]+)/);
  if (m) {
    sessionStorage.setItem("ambinav-token", decodeURIComponent(m[1]));
    history.replaceState(null, "", location.pathname + location.search);
  }
  S.token = sessionStorage.getItem("ambinav-token");
  updateTokenButton();
})();

function updateTokenButton() {
  $("token-btn").textContent = S.token ? "Token set" : "Set token";
}

let tokenAsked = null;
function askToken() {
  if (tokenAsked) return tokenAsked;  // one dialog for all the requests that need it
  const dlg = $("token-dialog");
  $("token-input").value = "";
  dlg.showModal();
  tokenAsked = new Promise((resolve) => {
    dlg.addEventListener("close", () => {
      const v = $("token-input").value.trim();
      if (dlg.returnValue === "ok" && v) {
        S.token = v;
        sessionStorage.setItem("ambinav-token", v);
        updateTokenButton();
        S.declined = false;
        resolve(true);
      } else {
        S.declined = true;  // polling stops asking; "Set token" asks again
        resolve(false);
      }
      tokenAsked = null;
    }, { once: true });
  });
  return tokenAsked;
}
$("token-btn").addEventListener("click", askToken);

// -- HTTP -------------------------------------------------------------------------------------
async function api(method, path, body, retry = true) {
  const headers = {};
  if (S.token) headers["Authorization"] = "Bearer " + S.token;
  if (body !== undefined) headers["Content-Type"] = "application/json";
  const r = await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  if (r.status === 401 && retry && (method !== "GET" || !S.declined)) {
    if (await askToken()) return api(method, path, body, false);
  }
  const isJson = (r.headers.get("content-type") || "").includes("json");
  const data = isJson ? await r.json() : await r.blob();
  if (!r.ok) throw new Error((data && data.error) || `${r.status} ${r.statusText}`);
  return data;
}

async function loadImage(url) {
  const blob = await api("GET", url);
  const img = new Image();
  img.src = URL.createObjectURL(blob);
  await img.decode();
  return img;
}

let toastTimer = null;
function toast(text) {
  const t = $("toast");
  t.textContent = text;
  t.hidden = false;
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => { t.hidden = true; }, 6000);
}

function el(tag, cls, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined && text !== null) e.textContent = text;
  return e;
}

// -- chat ---------------------------------------------------------------------------------------
function addMsg(who, text, extra = {}) {
  const log = $("log");
  const hint = log.querySelector(".hint");
  if (hint) hint.remove();
  const m = el("div", "msg " + who + (extra.failed ? " failed" : ""));
  m.appendChild(el("span", "who", who === "user" ? "you" : "robot"));
  if (text.length > 260) {  // a long list of candidates: the gist, the rest on a click
    const cut = text.lastIndexOf(". ", 200);
    const det = el("details");
    det.appendChild(el("summary", null, text.slice(0, cut > 60 ? cut + 1 : 200) + " …"));
    det.appendChild(document.createTextNode(text.slice(cut > 60 ? cut + 2 : 200)));
    m.appendChild(det);
  } else {
    m.appendChild(document.createTextNode(text));
  }
  if (extra.question) m.appendChild(el("span", "q", extra.question));
  if (extra.mission) m.appendChild(el("span", "mission", extra.mission));
  log.appendChild(m);
  log.scrollTop = log.scrollHeight;
}

function splitReply(res) {
  // The reply ends with the question and, once resolved, the mission; shown apart.
  let text = res.reply || "";
  let mission = null;
  const mi = text.search(/\s(Mission\s|I cannot go there)/);
  if (mi >= 0) { mission = text.slice(mi + 1).trim(); text = text.slice(0, mi); }
  if (res.question) text = text.replace(res.question, "");
  return { text: text.trim(), question: res.question || null, mission };
}

function showChoices(choices) {
  const box = $("choices");
  box.replaceChildren();
  (choices || []).forEach((c) => {
    const b = el("button", null, c.label);
    b.dataset.testid = "choice";
    b.setAttribute("data-testid", "choice");
    b.addEventListener("click", () => say(capital(c.label) + "."));
    box.appendChild(b);
  });
}

function capital(s) { return s ? s[0].toUpperCase() + s.slice(1) : s; }

function showCandidates() {
  const box = $("cands");
  box.replaceChildren();
  if (!S.candidates.length) return;
  box.appendChild(el("span", null, S.target ? "target:" : `${S.candidates.length} candidates:`));
  const byId = Object.fromEntries((S.map ? S.map.objects : []).map((o) => [o.id, o]));
  S.candidates.slice(0, 40).forEach((id) => {
    const c = el("span", "chip" + (S.target === id ? " target" : ""));
    c.setAttribute("data-testid", "candidate");
    c.dataset.id = id;
    const sw = el("i");
    sw.style.background = byId[id] ? byId[id].rgb : "#999";
    c.append(sw, document.createTextNode(id));
    c.addEventListener("click", () => { $("m-target").value = id; });
    box.appendChild(c);
  });
  if (S.candidates.length > 40) box.appendChild(el("span", null, `+${S.candidates.length - 40} more`));
}

async function ensureDialogue() {
  if (!S.dialogue) {
    const d = await api("POST", "/api/dialogues");
    S.dialogue = d.id;
    sessionStorage.setItem("ambinav-dialogue", d.id);
  }
  return S.dialogue;
}

async function say(text) {
  text = text.trim();
  if (!text || S.busy) return;
  S.busy = true;
  $("send").disabled = true;
  try {
    const did = await ensureDialogue();
    addMsg("user", text);
    $("say").value = "";
    const out = await api("POST", `/api/dialogues/${encodeURIComponent(did)}/turns`, { text });
    const res = out.resolution;
    const parts = splitReply(res);
    addMsg("robot", parts.text, { question: parts.question, mission: parts.mission, failed: res.failed });
    S.candidates = res.candidates || [];
    S.target = out.target;
    showChoices(res.choices);
    showCandidates();
    renderViews();
    drawMap();
    if (out.mission) {
      if (!(out.mission in seenStatus)) seenStatus[out.mission] = "queued";  // report how it ends
      refreshState();
    }
  } catch (e) {
    toast(e.message);
  } finally {
    S.busy = false;
    $("send").disabled = false;
    $("say").focus();
  }
}

$("say-form").addEventListener("submit", (ev) => { ev.preventDefault(); say($("say").value); });
$("new-request").addEventListener("click", () => {
  S.dialogue = null; S.candidates = []; S.target = null;
  sessionStorage.removeItem("ambinav-dialogue");
  $("log").replaceChildren(el("div", "hint", "New request. Say what the robot should do."));
  showChoices([]); showCandidates(); renderViews(); drawMap();
  $("say").focus();
});

async function restoreDialogue() {
  const did = sessionStorage.getItem("ambinav-dialogue");
  if (!did) return;
  try {
    const d = await api("GET", `/api/dialogues/${encodeURIComponent(did)}`);
    if (S.map && d.map !== S.map.id) { sessionStorage.removeItem("ambinav-dialogue"); return; }
    S.dialogue = d.id;
    (d.transcript.turns || []).forEach((t) => {
      addMsg("user", t.text);
      const p = splitReply(t);
      addMsg("robot", p.text, { question: p.question, mission: p.mission, failed: t.failed });
    });
    const last = (d.transcript.turns || []).slice(-1)[0];
    S.candidates = last ? last.candidates : [];
    S.target = d.target;
    showChoices(last && !d.target ? last.choices : []);
    showCandidates();
  } catch (e) {
    sessionStorage.removeItem("ambinav-dialogue");
  }
}

// -- views --------------------------------------------------------------------------------------
function renderViews() {
  const box = $("views");
  const cands = new Set(S.candidates);
  box.classList.toggle("narrowing", cands.size > 0);
  const hl = S.candidates.slice(0, 200).join(",");
  let withCand = 0;
  S.views.forEach((v) => {
    const n = v.objects.filter((id) => cands.has(id)).length;
    if (n) withCand++;
    v.card.classList.toggle("has-cand", n > 0);
    v.badge.textContent = n === 1 ? "1 candidate" : `${n} candidates`;
    const shown = Math.max(120, Math.round(v.card.clientWidth || 240));
    const url = `/api/views/${encodeURIComponent(v.sweep)}/${v.view}.jpg?width=480&shown=${shown}` + (hl ? `&highlight=${encodeURIComponent(hl)}` : "");
    v.card.dataset.highlight = hl;
    if (v.url !== url) {
      v.url = url;
      loadImage(url).then((img) => { if (v.url === url) v.img.src = img.src; }).catch(() => {});
    }
  });
  if (!S.views.length && !box.querySelector(".hint")) {
    box.appendChild(el("div", "hint", "No camera views with this map. Start the console with the sweep "
      + "directories the map was made from (--sweeps DIR), or take a new sweep."));
  }
  $("views-sub").textContent = S.views.length
    ? (cands.size ? `${withCand} of ${S.views.length} views show a candidate` : `${S.views.length} views`) : "";
}

async function loadViews() {
  const list = await api("GET", "/api/views");
  const box = $("views");
  box.replaceChildren();
  S.views = list.map((v) => {
    const card = el("figure", "view");
    card.setAttribute("data-testid", "view");
    const img = el("img");
    img.alt = `${v.sweep} view ${v.view + 1}`;
    const badge = el("span", "n");
    card.append(img, badge, el("figcaption", null, `${v.sweep} · view ${v.view + 1} · ${v.objects.length} objects`));
    card.addEventListener("click", () => openViewer(v));
    box.appendChild(card);
    return { ...v, card, img, badge, url: null };
  });
  renderViews();
}

async function openViewer(v) {
  const hl = S.candidates.join(",");
  try {
    const shown = Math.min(window.innerWidth * 0.94, 1280);
    const img = await loadImage(`/api/views/${encodeURIComponent(v.sweep)}/${v.view}.jpg?width=1280&all=1&shown=${Math.round(shown)}` + (hl ? `&highlight=${encodeURIComponent(hl)}` : ""));
    $("viewer-img").src = img.src;
    $("viewer-cap").textContent = `${v.sweep} view ${v.view + 1}: ${v.objects.join(", ") || "no objects"}`;
    $("viewer").hidden = false;
  } catch (e) { toast(e.message); }
}
$("viewer").addEventListener("click", () => { $("viewer").hidden = true; });
document.addEventListener("keydown", (e) => { if (e.key === "Escape") $("viewer").hidden = true; });

// -- map ----------------------------------------------------------------------------------------
async function loadMap() {
  S.map = await api("GET", "/api/map");
  S.mapId = S.map.id;
  S.mapImg = S.map.grid ? await loadImage("/api/map/grid.png") : null;
  const sel = $("m-target");
  const keep = sel.value;
  sel.replaceChildren();
  S.map.objects.forEach((o) => {
    const opt = el("option", null, `${o.id} (${o.category})`);
    opt.value = o.id;
    sel.appendChild(opt);
  });
  if (keep) sel.value = keep;
  $("map-label").textContent = `map ${S.map.id}: ${S.map.objects.length} objects`;
  $("map-label").title = [S.map.label, ...(S.map.notes || [])].join("\n");
  $("map-info").textContent = (S.map.notes || []).join(" ");
  drawMap();
}

function worldBounds() {
  const g = S.map.grid;
  if (g) return [g.origin[0], g.origin[1], g.origin[0] + g.width * g.resolution, g.origin[1] + g.height * g.resolution];
  const xs = [], ys = [];
  S.map.objects.forEach((o) => o.footprint.forEach((p) => { xs.push(p[0]); ys.push(p[1]); }));
  if (!xs.length) return [0, 0, 1, 1];
  return [Math.min(...xs) - 1, Math.min(...ys) - 1, Math.max(...xs) + 1, Math.max(...ys) + 1];
}

function drawMap() {
  const cv = $("map");
  const ctx = cv.getContext("2d");
  const dpr = window.devicePixelRatio || 1;
  const W = Math.max(50, cv.clientWidth), H = Math.max(50, cv.clientHeight);
  if (cv.width !== Math.round(W * dpr) || cv.height !== Math.round(H * dpr)) {
    cv.width = Math.round(W * dpr); cv.height = Math.round(H * dpr);
  }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, W, H);
  if (!S.map) return;
  const [x0, y0, x1, y1] = worldBounds();
  const s = Math.min(W / (x1 - x0), H / (y1 - y0));
  const ox = (W - s * (x1 - x0)) / 2, oy = (H - s * (y1 - y0)) / 2;
  const P = (x, y) => [ox + (x - x0) * s, oy + (y1 - y) * s];
  S.xform = { P, s, x0, y1, ox, oy };
  if (S.mapImg) {
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(S.mapImg, ox, oy, s * (x1 - x0), s * (y1 - y0));
  }
  const cands = new Set(S.candidates);
  const narrowing = cands.size > 0;
  S.map.objects.forEach((o) => {
    const hit = cands.has(o.id);
    ctx.beginPath();
    o.footprint.forEach((p, i) => { const [u, v] = P(p[0], p[1]); i ? ctx.lineTo(u, v) : ctx.moveTo(u, v); });
    ctx.closePath();
    ctx.globalAlpha = narrowing ? (hit ? 0.85 : 0.18) : 0.55;
    ctx.fillStyle = o.rgb;
    ctx.fill();
    ctx.globalAlpha = 1;
    ctx.lineWidth = hit ? 3 : 1;
    ctx.strokeStyle = hit ? (S.target === o.id ? "#1a7f37" : "#f08c00") : "#0005";
    ctx.stroke();
  });
  ctx.font = "11px system-ui, sans-serif";
  ctx.textAlign = "center"; ctx.textBaseline = "middle";
  S.map.objects.forEach((o) => {
    const hit = cands.has(o.id);
    if (narrowing && !hit) return;
    const [u, v] = P(o.center[0], o.center[1]);
    const w = ctx.measureText(o.id).width + 6;
    ctx.fillStyle = hit ? "#fff" : "#ffffffc0";
    ctx.fillRect(u - w / 2, v - 7, w, 14);
    ctx.fillStyle = "#111";
    ctx.fillText(o.id, u, v);
  });
  const r = S.robot;
  if (r) {
    const path = (pts, color, dash, width) => {
      if (!pts || pts.length < 2) return;
      ctx.beginPath();
      pts.forEach((p, i) => { const [u, v] = P(p[0], p[1]); i ? ctx.lineTo(u, v) : ctx.moveTo(u, v); });
      ctx.setLineDash(dash); ctx.lineWidth = width; ctx.strokeStyle = color; ctx.stroke(); ctx.setLineDash([]);
    };
    path(r.driven, "#1a7f37", [], 3.5);
    path(r.planned, "#1f6feb", [7, 5], 2);
    if (r.goal) pose(ctx, P, r.goal, "#e67700", s, true);
    if (r.pose) pose(ctx, P, r.pose, "#d32f2f", s, false);
  }
}

function pose(ctx, P, p, color, s, ring) {
  const [u, v] = P(p[0], p[1]);
  const rad = Math.max(6, 0.25 * s);
  ctx.beginPath(); ctx.arc(u, v, rad, 0, 2 * Math.PI);
  ctx.lineWidth = 2.5; ctx.strokeStyle = color;
  if (ring) ctx.stroke(); else { ctx.fillStyle = color; ctx.fill(); ctx.strokeStyle = "#fff"; ctx.stroke(); }
  ctx.beginPath(); ctx.moveTo(u, v);
  ctx.lineTo(u + 1.9 * rad * Math.cos(p[2]), v - 1.9 * rad * Math.sin(p[2]));
  ctx.strokeStyle = color; ctx.lineWidth = 3; ctx.stroke();
}

$("map").addEventListener("click", (ev) => {
  if (!S.map || !S.xform) return;
  const rect = ev.target.getBoundingClientRect();
  const { s, x0, y1, ox, oy } = S.xform;
  const x = x0 + (ev.clientX - rect.left - ox) / s, y = y1 - (ev.clientY - rect.top - oy) / s;
  let best = null, bd = Infinity;
  S.map.objects.forEach((o) => {
    const d = Math.hypot(o.center[0] - x, o.center[1] - y);
    if (d < bd) { bd = d; best = o; }
  });
  if (best && bd < 0.8) {
    $("m-target").value = best.id;
    $("map-info").textContent = `${best.id}: ${best.color ? best.color + " " : ""}${best.category} at (${best.center[0].toFixed(2)}, ${best.center[1].toFixed(2)}) — selected as mission target`;
  }
});
window.addEventListener("resize", drawMap);

// -- missions -----------------------------------------------------------------------------------
const seenStatus = {};
function reportMissions(list) {
  // The robot tells the chat how the missions of the open dialogue ended.
  list.forEach((m) => {
    const before = seenStatus[m.id];
    seenStatus[m.id] = m.status;
    if (before === undefined || before === m.status || !m.extra || m.extra.dialogue !== S.dialogue) return;
    if (m.status === "active") addMsg("robot", `On my way to ${m.target} (${m.id}).`);
    else if (m.status === "succeeded") addMsg("robot", `I am at ${m.target}: ${m.reason || "arrived"}.`);
    else if (m.status === "failed") addMsg("robot", `I could not get to ${m.target}: ${m.reason || "no reason given"}.`, { failed: true });
  });
}

function renderMissions(list) {
  reportMissions(list);
  const ended = (m) => ["succeeded", "failed", "cancelled"].includes(m.status);
  list = list.filter((m) => !ended(m)).concat(list.filter(ended).reverse());  // queue, then newest first
  const body = $("missions");
  body.replaceChildren();
  const fmt = (t) => t ? new Date(t).toLocaleTimeString([], { hour: "2-digit", minute: "2-digit" }) : "now";
  list.slice(0, 100).forEach((m) => {
    const tr = el("tr");
    tr.dataset.id = m.id;
    tr.dataset.status = m.status;
    tr.setAttribute("data-testid", "mission");
    tr.appendChild(el("td", null, m.id));
    tr.appendChild(el("td", null, m.target));
    const st = el("td");
    st.appendChild(el("span", "st " + m.status, m.status));
    tr.appendChild(st);
    const info = el("td");
    if (m.status === "active") {
      info.appendChild(el("div", null, m.remaining != null ? `${m.remaining.toFixed(1)} m from the goal` : "driving…"));
      const bar = el("div", "mprog"); const fill = el("div");
      const r = S.robot;  // the share of the planned path driven so far
      const done = r && r.planned && r.driven ? pathLen(r.driven) / Math.max(pathLen(r.planned), 0.01) : 0.05;
      fill.style.width = `${Math.round(100 * Math.min(0.98, Math.max(0.05, done)))}%`;
      bar.appendChild(fill); info.appendChild(bar);
    } else if (m.status === "scheduled" || m.status === "pending") {
      info.appendChild(el("div", null, m.time ? `at ${fmt(m.time)}` : "next"));
    }
    if (m.reason) info.appendChild(el("div", "reason", m.reason));
    tr.appendChild(info);
    const act = el("td");
    if (["pending", "scheduled", "active"].includes(m.status)) {
      const b = el("button", null, m.status === "active" ? "Stop" : "Cancel");
      b.setAttribute("data-testid", "cancel");
      b.addEventListener("click", async () => {
        try { await api("DELETE", `/api/missions/${encodeURIComponent(m.id)}`); refreshState(); } catch (e) { toast(e.message); }
      });
      act.appendChild(b);
    }
    tr.appendChild(act);
    body.appendChild(tr);
  });
  const open = list.filter((m) => !["succeeded", "failed", "cancelled"].includes(m.status)).length;
  $("mission-count").textContent = `${open} waiting or active, ${list.length} in all`;
}

function pathLen(pts) {
  let L = 0;
  for (let i = 1; i < pts.length; i++) L += Math.hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]);
  return L;
}

$("mission-form").addEventListener("submit", async (ev) => {
  ev.preventDefault();
  const target = $("m-target").value;
  const time = $("m-time").value.trim();
  if (!target) return;
  try {
    await api("POST", "/api/missions", { target, time: time || null });
    $("m-time").value = "";
    refreshState();
  } catch (e) { toast(e.message); }
});

// -- sweeps and jobs ---------------------------------------------------------------------------
$("sweep-btn").addEventListener("click", async () => {
  try { const j = await api("POST", "/api/sweeps"); S.jobId = j.id; refreshState(); } catch (e) { toast(e.message); }
});

function renderJob(job) {
  const box = $("job");
  const running = job && job.state === "running";
  const recent = job && job.finished && Date.now() / 1000 - job.finished < 8;
  box.hidden = !(running || recent);
  $("sweep-btn").disabled = !!running;
  if (!job) return;
  $("job-text").textContent = job.state === "failed" ? `${job.kind} failed: ${job.error}` :
    `${job.kind}: ${job.message || ""}${running ? ` (${Math.round(100 * job.progress)}%)` : ""}`;
  $("job-bar").style.width = `${Math.round(100 * job.progress)}%`;
  if (job.state === "failed" && S.jobId === job.id) { toast(`${job.kind} failed: ${job.error}`); S.jobId = null; }
}

// -- polling ------------------------------------------------------------------------------------
let polling = false;
async function refreshState() {
  if (polling) return;
  polling = true;
  try {
    const st = await api("GET", "/api/state");
    $("backend").textContent = st.backend;
    $("sweep-btn").hidden = !st.sweeps;  // sim renders a sweep; a ROS robot turns and records one
    renderJob(st.job);
    S.robot = st.robot;
    const rs = $("robot-status");
    rs.replaceChildren();
    if (st.robot && st.robot.pose) {
      const p = st.robot.pose;
      rs.appendChild(el("span", "dot " + (st.robot.moving ? "moving" : "idle")));
      rs.appendChild(document.createTextNode(`${st.robot.moving ? "driving" + (st.robot.mission ? " (" + st.robot.mission + ")" : "") : "idle"} at (${p[0].toFixed(2)}, ${p[1].toFixed(2)}) ${Math.round(p[2] * 180 / Math.PI)}°`));
    } else {
      rs.appendChild(el("span", "dot"));
      rs.appendChild(document.createTextNode(st.ready ? "robot pose unknown" : "starting up…"));
    }
    if (!S.busy) $("send").disabled = !st.ready;  // nothing to talk about before the first map
    if (st.map && st.map.id !== S.mapId) {
      if (S.mapId !== null && S.dialogue) {  // a new sweep: the old candidates name old ids
        S.dialogue = null; S.candidates = []; S.target = null;
        sessionStorage.removeItem("ambinav-dialogue");
        showChoices([]);
        $("log").appendChild(el("div", "hint", `The robot has a new map (${st.map.objects} objects); ask again.`));
      }
      await loadMap();
      await loadViews();
      if (!S.dialogue) await restoreDialogue();
      showCandidates(); renderViews();
    }
    renderMissions(st.missions || []);
    drawMap();
  } catch (e) {
    $("robot-status").textContent = "console unreachable: " + e.message;
  } finally {
    polling = false;
  }
}

refreshState();
setInterval(refreshState, 700);
