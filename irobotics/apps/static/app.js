// The robot's touch-pad page: every text goes into the page with textContent, never as HTML.
"use strict";
(function () {
  const $ = (id) => document.getElementById(id);
  let mode = "chitchat";
  let info = null;
  let busy = false;
  let lastAsks = null;  // the robot's own questions already shown (null until the first state)

  async function request(path, opts) {
    for (let attempt = 0; ; attempt++) {
      const r = await fetch(path, {credentials: "same-origin", ...opts});
      let data = {};
      try { data = await r.json(); } catch (e) { data = {error: "the server answered " + r.status}; }
      if (!r.ok && !data.error) data.error = "the server answered " + r.status;
      if (r.status === 410 && data.expired && attempt === 0) {
        // the session expired: the server cleared its cookie; say so and send again in a new session
        addMessage("error", data.error);
        lastAsks = null;
        continue;
      }
      return data;
    }
  }

  function api(path, body) {
    const opts = body === undefined ? {} : {method: "POST", headers: {"Content-Type": "application/json"}, body: JSON.stringify(body)};
    return request(path, opts);
  }

  function el(tag, cls, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function addMessage(who, text, meta, extra) {
    const li = el("li", who, text);
    if (extra) extra(li);
    if (meta) li.appendChild(el("span", "meta", meta));
    $("log").appendChild(li);
    $("log").scrollTop = $("log").scrollHeight;
    return li;
  }

  function setMode(m) {
    mode = m;
    for (const b of document.querySelectorAll(".mode")) {
      const on = b.dataset.mode === m;
      b.classList.toggle("active", on);
      b.setAttribute("aria-selected", on ? "true" : "false");
    }
    $("chips").hidden = m !== "qa";
    $("text").placeholder = m === "qa" ? "Ask the robot a question" : "Say something to the robot";
    document.body.dataset.mode = m;
  }

  // sounds play one after the other (a reply, then the robot's own question)
  const sounds = [];
  let playing = false;
  function play(url, node) {
    if (!url) return;
    sounds.push([url, node]);
    if (!playing) next();
  }
  function next() {
    const item = sounds.shift();
    if (!item) { playing = false; return; }
    playing = true;
    const [url, node] = item;
    const a = new Audio(url);
    a.addEventListener("playing", () => { if (node) node.dataset.spoken = "1"; });
    a.addEventListener("ended", next);
    a.addEventListener("error", next);
    a.play().catch(next);
  }

  function ownQuestion(question, url) {
    const li = addMessage("robot asks", question, "the robot asks about what it sees");
    li.dataset.own = "1";
    li.dataset.shownAt = String(Date.now());
    if ($("speak").checked && url) play(url, li);
  }

  function showState(s) {
    if (!s || s.error) return;
    const mood = $("mood");
    mood.textContent = s.mood;
    mood.className = "mood " + s.mood;
    $("mood-value").textContent = "v = " + Number(s.mood_value).toFixed(3) + " (η = " + s.mood_threshold + ")";
    const box = $("drives");
    box.textContent = "";
    for (const [name, value] of Object.entries(s.drives)) {
      box.appendChild(el("span", "drive-name", name));
      const bar = el("div", "bar drive-bar");
      bar.dataset.drive = name;
      bar.setAttribute("role", "meter");
      bar.setAttribute("aria-valuenow", String(value));
      const fill = el("span");
      fill.style.width = Math.round(100 * Math.max(0, Math.min(1, value))) + "%";
      bar.appendChild(fill);
      box.appendChild(bar);
    }
    // the mood value v of eq. (4) on its range [-mu - epsilon, 1 + epsilon], with the threshold eta marked
    const lo = -0.3, hi = 1.1, eta = Number(s.mood_threshold || 0.44);
    box.appendChild(el("span", "drive-name mood-name", "mood value"));
    const mbar = el("div", "bar mood-bar");
    mbar.id = "mood-bar";
    mbar.setAttribute("role", "meter");
    mbar.setAttribute("aria-valuenow", String(s.mood_value));
    const mfill = el("span");
    mfill.style.width = Math.round(100 * Math.max(0, Math.min(1, (s.mood_value - lo) / (hi - lo)))) + "%";
    const mark = el("i");
    mark.style.left = Math.round(100 * (eta - lo) / (hi - lo)) + "%";
    mbar.appendChild(mfill);
    mbar.appendChild(mark);
    box.appendChild(mbar);
    if (s.scene) $("scene").src = s.scene;
    if (s.question) $("question").textContent = s.question;
    if (typeof s.policy_on === "boolean") $("policy").checked = s.policy_on;
    $("policy").disabled = s.policy_available === false;
    if (s.acted && s.acted.length) $("acted").textContent = "acted: " + s.acted.join(", ");
    if (typeof s.asks === "number") {
      if (lastAsks !== null && s.asks > lastAsks && s.question) ownQuestion(s.question, s.question_speech);
      lastAsks = s.asks;
    }
  }

  function showTurn(t) {
    if (t.error) { addMessage("error", t.error); return; }
    const meta = t.mode === "qa" ? ("QA · " + t.category.replace(/_/g, " ") + (t.offline ? " · offline" : "") +
      (t.keywords && t.keywords.length ? " · keywords: " + t.keywords.join(", ") : "")) : ("chit-chat · " + t.style + " style · mood " + t.mood);
    const li = addMessage("robot" + (t.offline ? " offline" : ""), t.reply, meta, (node) => {
      if (t.image) { const img = el("img"); img.src = t.image; img.alt = "the robot's photo"; node.appendChild(img); }
      if (t.audio) { const au = el("audio"); au.controls = true; au.src = t.audio; node.appendChild(au); }
      if (t.speech) {
        const b = el("button", "voice", "Play voice");
        b.type = "button";
        b.addEventListener("click", () => play(t.speech));
        node.appendChild(b);
      }
    });
    li.dataset.mode = t.mode;
    if (t.category) li.dataset.category = t.category;
    if (t.style) li.dataset.style = t.style;
    const asks = lastAsks;
    showState(Object.assign({}, t, {mood_threshold: (info && info.mood_threshold) || 0.44, acted: t.actions, question: null}));
    if (t.audio) play(t.audio, li);
    else if ($("speak").checked && t.speech) play(t.speech, li);
    if (t.question) ownQuestion(t.question, t.question_speech);
    lastAsks = typeof t.asks === "number" ? t.asks : asks;
  }

  async function send(text) {
    text = (text || "").trim();
    if (busy) return;
    if (!text) { $("notice").textContent = "Type something first."; return; }
    busy = true;
    $("send").disabled = true;
    addMessage("you", text);
    $("text").value = "";
    const t = await api("/api/say", {text: text, mode: mode});
    busy = false;
    $("send").disabled = false;
    showTurn(t);
  }

  // ---- speech in: the microphone through an AudioWorklet, 16 kHz mono 16-bit WAV, POST /api/listen ----
  const TARGET_RATE = 16000;
  let rec = null;

  function lowpassDecimate(x, rate) {
    // windowed-sinc low-pass below 7.2 kHz (63 taps, Blackman), then linear interpolation at 16 kHz
    if (rate === TARGET_RATE) return x;
    const taps = 63, fc = 7200 / rate, h = new Float32Array(taps);
    let sum = 0;
    for (let i = 0; i < taps; i++) {
      const m = i - (taps - 1) / 2;
      const sinc = m === 0 ? 2 * fc : Math.sin(2 * Math.PI * fc * m) / (Math.PI * m);
      const w = 0.42 - 0.5 * Math.cos(2 * Math.PI * i / (taps - 1)) + 0.08 * Math.cos(4 * Math.PI * i / (taps - 1));
      h[i] = sinc * w;
      sum += h[i];
    }
    for (let i = 0; i < taps; i++) h[i] /= sum;
    const y = new Float32Array(x.length);
    const half = (taps - 1) / 2;
    for (let n = 0; n < x.length; n++) {
      let acc = 0;
      for (let k = 0; k < taps; k++) {
        const j = n + k - half;
        if (j >= 0 && j < x.length) acc += h[k] * x[j];
      }
      y[n] = acc;
    }
    const ratio = rate / TARGET_RATE, out = new Float32Array(Math.floor(x.length / ratio));
    for (let i = 0; i < out.length; i++) {
      const p = i * ratio, j = Math.floor(p), f = p - j;
      out[i] = y[j] * (1 - f) + (j + 1 < y.length ? y[j + 1] : 0) * f;
    }
    return out;
  }

  function wavBytes(samples) {
    const buf = new ArrayBuffer(44 + 2 * samples.length), v = new DataView(buf);
    const str = (o, s) => { for (let i = 0; i < s.length; i++) v.setUint8(o + i, s.charCodeAt(i)); };
    str(0, "RIFF"); v.setUint32(4, 36 + 2 * samples.length, true); str(8, "WAVE");
    str(12, "fmt "); v.setUint32(16, 16, true); v.setUint16(20, 1, true); v.setUint16(22, 1, true);
    v.setUint32(24, TARGET_RATE, true); v.setUint32(28, 2 * TARGET_RATE, true); v.setUint16(32, 2, true); v.setUint16(34, 16, true);
    str(36, "data"); v.setUint32(40, 2 * samples.length, true);
    for (let i = 0; i < samples.length; i++) v.setInt16(44 + 2 * i, Math.max(-1, Math.min(1, samples[i])) * 32767, true);
    return new Blob([buf], {type: "audio/wav"});
  }

  async function startListening() {
    if (busy) return;
    let stream;
    try {
      stream = await navigator.mediaDevices.getUserMedia({audio: {channelCount: 1, echoCancellation: true,
        noiseSuppression: false, autoGainControl: false}});
    } catch (e) {
      $("notice").textContent = "The microphone is not available (" + e.name + "); please use the text box.";
      return;
    }
    const ctx = new AudioContext();
    await ctx.audioWorklet.addModule("/static/recorder.js");
    const src = ctx.createMediaStreamSource(stream);
    const node = new AudioWorkletNode(ctx, "recorder");
    const mute = ctx.createGain();
    mute.gain.value = 0;
    src.connect(node);
    node.connect(mute);
    mute.connect(ctx.destination);
    // end of speech: 1 s of quiet after speech was heard, 10 s in all, or a second tap on the button
    rec = {stream, ctx, node, chunks: [], total: 0, heard: false, quiet: 0, floor: null};
    node.port.onmessage = (e) => {
      if (!rec) return;
      const x = e.data;
      rec.chunks.push(x);
      rec.total += x.length;
      let s = 0;
      for (let i = 0; i < x.length; i++) s += x[i] * x[i];
      const rms = Math.sqrt(s / x.length);
      rec.floor = Math.max(1e-4, Math.min(rec.floor === null ? 0.003 : rec.floor, rms));  // the quietest block so far
      const loud = rms > Math.max(0.01, 4 * rec.floor);
      if (loud) { rec.heard = true; rec.quiet = 0; } else if (rec.heard) rec.quiet += x.length;
      const rate = ctx.sampleRate;
      if ((rec.heard && rec.quiet > rate) || rec.total > 10 * rate || (!rec.heard && rec.total > 6 * rate)) stopListening();
    };
    $("mic").classList.add("listening");
    $("mic").setAttribute("aria-pressed", "true");
    $("notice").textContent = "Listening… tap the microphone again to stop.";
  }

  async function stopListening() {
    const r = rec;
    if (!r) return;
    rec = null;
    $("mic").classList.remove("listening");
    $("mic").setAttribute("aria-pressed", "false");
    for (const t of r.stream.getTracks()) t.stop();
    const rate = r.ctx.sampleRate;
    r.ctx.close();
    if (!r.heard) { $("notice").textContent = "I heard nothing; please speak, or use the text box."; return; }
    const all = new Float32Array(r.total);
    let o = 0;
    for (const c of r.chunks) { all.set(c, o); o += c.length; }
    const wav = wavBytes(lowpassDecimate(all, rate));
    $("notice").textContent = "";
    busy = true;
    $("send").disabled = true;
    $("mic").disabled = true;
    const mine = addMessage("you heard", "…", "heard by the robot");
    const t = await request("/api/listen?mode=" + encodeURIComponent(mode), {method: "POST", headers: {"Content-Type": "audio/wav"}, body: wav});
    busy = false;
    $("send").disabled = false;
    $("mic").disabled = !info.stt;
    mine.firstChild.textContent = t.heard || "(nothing recognized)";
    showTurn(t);
  }

  async function refresh() {
    const s = await api("/api/state");
    showState(s);
    if (info === null) return;
    info.mood_threshold = s.mood_threshold;
  }

  async function start() {
    info = await api("/api/info");
    for (const b of document.querySelectorAll(".mode")) b.addEventListener("click", () => setMode(b.dataset.mode));
    for (const c of document.querySelectorAll(".chip")) c.addEventListener("click", () => send(c.dataset.text));
    $("say-form").addEventListener("submit", (e) => { e.preventDefault(); send($("text").value); });
    $("policy").addEventListener("change", async () => {
      const r = await api("/api/policy", {on: $("policy").checked});
      if (r.error) { addMessage("error", r.error); $("policy").checked = false; }
    });
    $("look").addEventListener("click", async () => showState(await api("/api/scene", {})));
    const canRecord = !!(navigator.mediaDevices && window.AudioWorkletNode);
    $("mic").disabled = !info.stt || !canRecord;
    $("mic").addEventListener("click", () => (rec ? stopListening() : startListening()));
    const notes = [];
    if (!info.stt) notes.push("Speech input is off: " + info.stt_reason + "; please use the text box.");
    else if (!canRecord) notes.push("Speech input needs a browser with microphone access; please use the text box.");
    if (!info.tts) { notes.push("Speech output is off (espeak-ng is not installed)."); $("speak").checked = false; $("speak").disabled = true; }
    notes.push("Chit-chat: " + info.chitchat_model + ".");
    $("notice").textContent = notes.join(" ");
    setMode("chitchat");
    await refresh();
    setInterval(refresh, 1000);
    document.body.dataset.ready = "1";
  }
  start();
})();
