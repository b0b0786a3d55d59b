// The study pages. Plain JavaScript, no build step.
// Every write goes through one queue so sequence numbers reach the server in order.
"use strict";

// A browser session's writes carry its CSRF token (the server also checks Origin).
function csrfHeaders(extra) {
  const meta = document.querySelector('meta[name="csrf-token"]');
  return Object.assign(meta ? { "X-CSRF-Token": meta.content } : {}, extra || {});
}

const Study = {
  seq: 0,
  queue: [],
  sending: false,

  nonce() {
    if (window.crypto && crypto.randomUUID) return crypto.randomUUID().replace(/-/g, "");
    const a = new Uint8Array(16);
    crypto.getRandomValues(a);
    return Array.from(a, (b) => b.toString(16).padStart(2, "0")).join("");
  },

  async state() {
    const r = await fetch("/api/me/state", { credentials: "same-origin" });
    if (!r.ok) throw new Error("state " + r.status);
    return r.json();
  },

  async init() {
    const s = await this.state();
    this.seq = s.next_seq - 1;
    return s;
  },

  // Queue a sequenced POST; resolves with the parsed response (or rejects with its detail).
  post(url, body) {
    return new Promise((resolve, reject) => {
      this.queue.push({ url, body, resolve, reject });
      this.pump();
    });
  },

  async pump() {
    if (this.sending) return;
    this.sending = true;
    while (this.queue.length) {
      const item = this.queue.shift();
      const body = Object.assign({ nonce: this.nonce(), client_t: performance.now() }, item.body);
      try {
        for (let attempt = 0; ; attempt++) {
          this.seq += 1;
          body.seq = this.seq;
          const r = await fetch(item.url, {
            method: "POST", credentials: "same-origin",
            headers: csrfHeaders({ "Content-Type": "application/json" }), body: JSON.stringify(body),
          });
          const data = await r.json().catch(() => ({}));
          if (r.ok) { item.resolve(data); break; }
          // Another page of this participant took the number (a tab closing as the next
          // opened): resync and resend with the same nonce, so it still counts once.
          if (r.status === 409 && data.reason === "seq" && attempt < 3) {
            this.seq = (await this.state()).next_seq - 1;
            continue;
          }
          item.reject(new Error(data.detail || ("HTTP " + r.status)));
          break;
        }
      } catch (e) {
        item.reject(e);
      }
    }
    this.sending = false;
  },

  event(type, data) {
    return this.post("/api/me/events", { type, data: data || {} }).catch((e) => console.warn(type, e.message));
  },
};

// ---- the email task ------------------------------------------------------------------------
const Task = {
  prompt: null,
  paused: false,
  onBreak: false,
  finished: false,
  shown: new Set(),

  $(id) { return document.getElementById(id); },

  async loadPrompt(index) {
    const r = await fetch("/api/me/prompt?index=" + index, { credentials: "same-origin" });
    this.prompt = await r.json();
    for (const k of ["topic", "description", "recipient", "department", "sender"]) {
      this.$("prompt-" + k).textContent = this.prompt[k];
    }
    Study.event("prompt_shown", { prompt_id: this.prompt.prompt_id });
  },

  setEnabled() {
    const off = this.paused || this.onBreak || this.finished;
    for (const id of ["subject", "body", "send"]) this.$(id).disabled = off;
  },

  async send() {
    const subject = this.$("subject").value.trim();
    const body = this.$("body").value.trim();
    if (!subject || !body) { this.$("status").textContent = "Please fill in the subject and the body."; return; }
    try {
      await Study.post("/api/me/events", { type: "email_sent", data: { prompt_id: this.prompt.prompt_id, subject, body } });
    } catch (e) { this.$("status").textContent = "Not sent: " + e.message; return; }
    this.$("subject").value = "";
    this.$("body").value = "";
    const n = Number(this.$("sent-count").textContent) + 1;
    this.$("sent-count").textContent = String(n);
    this.$("status").textContent = "Email sent.";
    await this.loadPrompt(n);
  },

  renderInterruptions(list) {
    const box = this.$("interruptions");
    const live = new Set(list.map((i) => i.iid));
    for (const card of Array.from(box.children)) if (!live.has(card.dataset.iid)) card.remove();
    for (const i of list) {
      if (this.shown.has(i.iid)) continue;
      this.shown.add(i.iid);
      const card = document.createElement("div");
      card.className = "interruption kind-" + i.kind;
      card.dataset.iid = i.iid;
      const hint = { "do-step": "The robot asks you to do this step yourself.",
                     "demonstrate": "The robot asks you to show it how, by teleoperation.",
                     "ask": "The robot has a question." }[i.kind] || "";
      card.innerHTML = '<p class="who"></p><p class="text"></p><p class="hint"></p>' +
        '<textarea class="answer" rows="2" aria-label="Your answer"></textarea>' +
        '<button type="button" class="answer-send">Answer</button>';
      card.querySelector(".who").textContent = (i.label || "The robot") + " needs your help";
      card.querySelector(".text").textContent = i.text;
      card.querySelector(".hint").textContent = hint;
      card.querySelector(".answer-send").addEventListener("click", async () => {
        const text = card.querySelector(".answer").value.trim() || "OK";
        try {
          await Study.post("/api/me/interruptions/" + i.iid + "/answer", { text });
          card.remove();
        } catch (e) { card.querySelector(".hint").textContent = "Not sent: " + e.message; }
      });
      box.appendChild(card);
      Study.event("interruption_shown", { iid: i.iid });
    }
  },

  renderSurveys(s) {
    const box = this.$("surveys");
    box.textContent = "";
    for (const d of s.questionnaires_due) {
      const a = document.createElement("a");
      a.href = d.url; a.className = "survey-link"; a.textContent = "Questionnaire about " + d.label;
      box.appendChild(a);
    }
    for (const d of s.ranking_due) {
      const a = document.createElement("a");
      a.href = d.url; a.className = "survey-link"; a.textContent = "Compare the robots (phase " + d.phase + ")";
      box.appendChild(a);
    }
  },

  async poll() {
    try {
      const s = await Study.state();
      this.renderInterruptions(s.interruptions);
      this.renderSurveys(s);
    } catch (e) { console.warn("poll", e.message); }
  },

  async init() {
    const s = await Study.init();
    this.$("sent-count").textContent = String(s.emails_sent);
    await Study.event("load", { focused: document.hasFocus(), visible: document.visibilityState === "visible" });
    if (document.hasFocus()) Study.event("focus");
    window.addEventListener("focus", () => Study.event("focus"));
    window.addEventListener("blur", () => Study.event("blur"));
    document.addEventListener("visibilitychange", () => Study.event(document.visibilityState === "visible" ? "visible" : "hidden"));
    this.$("send").addEventListener("click", () => this.send());
    this.$("pause").addEventListener("click", () => {
      this.paused = !this.paused;
      this.$("pause").textContent = this.paused ? "Resume" : "Pause";
      Study.event(this.paused ? "pause" : "resume");
      this.setEnabled();
    });
    this.$("break").addEventListener("click", () => {
      this.onBreak = true; this.$("break-overlay").hidden = false; Study.event("break_start"); this.setEnabled();
    });
    this.$("break-end").addEventListener("click", () => {
      this.onBreak = false; this.$("break-overlay").hidden = true; Study.event("break_end"); this.setEnabled();
    });
    this.$("finish").addEventListener("click", () => {
      if (!window.confirm("Finish the email task?")) return;
      this.finished = true; this.$("finish-overlay").hidden = false; Study.event("finish"); this.setEnabled();
    });
    await this.loadPrompt(s.emails_sent);
    this.renderInterruptions(s.interruptions);
    this.renderSurveys(s);
    const ms = Number(document.querySelector(".layout").dataset.pollMs) || 1000;
    setInterval(() => this.poll(), ms);
    document.body.dataset.ready = "1";
  },
};

// ---- questionnaires ------------------------------------------------------------------------
function collect(form) {
  const responses = {};
  const missing = [];
  const radios = new Set();
  for (const el of form.elements) {
    if (!el.name) continue;
    if (el.type === "radio") { radios.add(el.name); continue; }
    if (el.tagName === "SELECT" && el.name.startsWith("rank:")) {
      const [, descriptor, ...rest] = el.name.split(":");
      const label = rest.join(":");
      if (el.value === "") { missing.push(el.name); continue; }
      (responses[descriptor] = responses[descriptor] || {})[label] = Number(el.value);
    } else if (el.type === "range") {
      responses[el.name] = Number(el.value);
    }
  }
  for (const name of radios) {
    const checked = form.querySelector('input[name="' + CSS.escape(name) + '"]:checked');
    if (!checked) { missing.push(name); continue; }
    if (name.startsWith("pair:")) (responses.pairs = responses.pairs || {})[name.slice(5)] = checked.value;
    else responses[name] = Number(checked.value);
  }
  return { responses, missing };
}

async function initForm(form, bodyOf) {
  await Study.init();
  form.addEventListener("submit", async (ev) => {
    ev.preventDefault();
    const { responses, missing } = collect(form);
    const err = document.getElementById("form-error");
    if (missing.length) { err.textContent = "Please answer every item (" + missing.length + " left)."; return; }
    try {
      await Study.post("/api/me/questionnaires", bodyOf(responses));
      window.location.href = form.dataset.next;
    } catch (e) { err.textContent = e.message; }
  });
  document.body.dataset.ready = "1";
}

// ---- admin ---------------------------------------------------------------------------------
function initAdmin() {
  const out = (id, data) => { document.getElementById(id).textContent = JSON.stringify(data); };
  document.getElementById("new-participant").addEventListener("click", async () => {
    const r = await fetch("/admin/participants", { method: "POST", credentials: "same-origin", headers: csrfHeaders() });
    out("new-participant-out", await r.json());
  });
  document.getElementById("new-session").addEventListener("submit", async (ev) => {
    ev.preventDefault();
    const f = new FormData(ev.target);
    const body = { pid: f.get("pid"), phase: Number(f.get("phase")) };
    if (f.get("agent")) body.agent = f.get("agent");
    const r = await fetch("/admin/sessions", {
      method: "POST", credentials: "same-origin",
      headers: csrfHeaders({ "Content-Type": "application/json" }), body: JSON.stringify(body),
    });
    out("new-session-out", await r.json());
  });
  document.getElementById("logout").addEventListener("click", async () => {
    await fetch("/logout", { method: "POST", credentials: "same-origin", headers: csrfHeaders() });
    window.location.href = "/admin/login";
  });
}

document.addEventListener("DOMContentLoaded", () => {
  const page = document.body.dataset.page;
  if (page === "task") Task.init();
  else if (page === "questionnaire") {
    const form = document.getElementById("questionnaire");
    initForm(form, (responses) => ({ instrument: form.dataset.instrument, sid: form.dataset.sid, responses }));
  } else if (page === "ranking") {
    const form = document.getElementById("ranking");
    initForm(form, (responses) => ({ instrument: "ranking", phase: Number(form.dataset.phase), responses }));
  } else if (page === "admin") initAdmin();
});
