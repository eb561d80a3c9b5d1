// The robot's touch-pad page: every text goes into the page with textContent, never as HTML.
"use strict";
(function () {
  const $ = (id) => document.getElementById(id);
  let mode = "chitchat";
  let info = null;
  let busy = false;

  async function api(path, body) {
    const opts = body === undefined ? {} : {method: "POST", headers: {"Content-Type": "application/json"}, body: JSON.stringify(body)};
    const r = await fetch(path, {credentials: "same-origin", ...opts});
    let data = {};
    try { data = await r.json(); } catch (e) { data = {error: "the server answered " + r.status}; }
    if (!r.ok && !data.error) data.error = "the server answered " + r.status;
    return data;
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
  }

  function play(url) {
    if (!url) return;
    const a = new Audio(url);
    a.play().catch(() => {});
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
    showState(Object.assign({}, t, {mood_threshold: (info && info.mood_threshold) || 0.44, acted: t.actions}));
    if (t.question) addMessage("robot", t.question, "the robot asks about what it sees");
    if (t.audio) play(t.audio);
    else if ($("speak").checked && t.speech) play(t.speech);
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
    $("mic").disabled = !info.stt;
    const notes = [];
    if (!info.stt) notes.push("Speech input: " + info.stt_reason + ".");
    if (!info.tts) { notes.push("Speech output is off (espeak-ng is not installed)."); $("speak").checked = false; $("speak").disabled = true; }
    notes.push("Chit-chat: " + info.chitchat_model + ".");
    $("notice").textContent = notes.join(" ");
    setMode("chitchat");
    await refresh();
    setInterval(refresh, 2000);
    document.body.dataset.ready = "1";
  }
  start();
})();
