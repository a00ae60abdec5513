// The als console page: a Foxglove WebSocket client (JSON channels) that
// draws every aircraft's approach with uPlot. No build step, no network
// beyond this console.
"use strict";

const WINDOW_ROWS = 1200;       // 60 s at 20 Hz per aircraft
const REDRAW_MS = 500;
const URGENCY = { lost: 0, coasting: 1, acquiring: 2, tracking: 3 };

const channels = new Map();     // channel id -> topic
const aircraft = new Map();     // id -> state of one aircraft
const alarms = [];              // newest first
let tracker = null;             // the latest TrackerStatus

function makeAircraft(id) {
  const a = {
    id, state: "acquiring", since: Date.now(), history: [], rows: [], rowBySeq: new Map(),
    glide: { range: [], alt: [], ref: [] }, radarBySeq: new Map(), rangeBySeq: new Map(), truthBySeq: new Map(), status: null,
    truth: null, air: null, lastCommand: null, roundTripMs: null, plan: null, card: null, plots: null, dirty: true,
    // The lateral axis (a radar with an azimuth channel): the plan view.
    planView: { range: [], lateral: [], bank: [] }, lateralBySeq: new Map(), lastLateral: null, lastBank: null,
  };
  aircraft.set(id, a);
  a.card = makeCard(a);
  return a;
}

function get(id) { return aircraft.get(id) || makeAircraft(id); }

function makeCard(a) {
  const card = document.createElement("div");
  card.className = "card";
  card.id = `aircraft-${a.id}`;
  card.dataset.aircraftId = a.id;
  card.innerHTML = `<h3>aircraft ${a.id} <span class="state" data-state="acquiring">acquiring</span></h3>
    <div class="history"></div><div class="ledger"></div><div class="altitude"></div><div class="glide"></div>
    <div class="plan-view"></div>`;
  document.getElementById("aircraft").appendChild(card);
  const altitude = new uPlot({
    title: "altitude and pitch command", width: 640, height: 220,
    scales: { x: { time: true }, pitch: { auto: true } },
    series: [{}, { label: "radar [m]", stroke: "#1565c0", points: { show: false } },
      { label: "truth [m]", stroke: "#2e7d32", dash: [4, 4] },
      { label: "reference [m]", stroke: "#6a1b9a" },
      { label: "pitch [deg]", stroke: "#ef6c00", scale: "pitch" }],
    axes: [{}, { label: "m" }, { side: 1, scale: "pitch", label: "deg", grid: { show: false } }],
  }, [[], [], [], [], []], card.querySelector(".altitude"));
  const glide = new uPlot({
    title: "glide path: altitude against range to touchdown", width: 640, height: 180,
    scales: { x: { time: false } },
    series: [{ label: "range [m]" }, { label: "aircraft [m]", stroke: "#1565c0", width: 2 },
      { label: "reference [m]", stroke: "#6a1b9a", dash: [6, 4] }],
    axes: [{ label: "range to touchdown [m]" }, { label: "m" }],
  }, [[], [], []], card.querySelector(".glide"));
  a.plots = { altitude, glide, plan: null };
  return card;
}

// The plan view, made on the aircraft's first bank command (a pitch-only
// radar has none): the lateral deviation against the range to touchdown,
// and the bank command on its own scale.
function makePlanView(a) {
  a.plots.plan = new uPlot({
    title: "plan view: lateral deviation (+ right) against range to touchdown, and the bank command",
    width: 640, height: 180,
    scales: { x: { time: false }, bank: { auto: true } },
    series: [{ label: "range [m]" }, { label: "lateral [m]", stroke: "#1565c0", width: 2 },
      { label: "bank [deg]", stroke: "#ef6c00", scale: "bank" }],
    axes: [{ label: "range to touchdown [m]" }, { label: "m" },
      { side: 1, scale: "bank", label: "deg", grid: { show: false } }],
  }, [[], [], []], a.card.querySelector(".plan-view"));
}

function remember(map, key, value) {
  map.set(key, value);
  if (map.size > 64) map.delete(map.keys().next().value);
}

function setState(a, state) {
  if (state === a.state && a.history.length) return;
  a.history.push({ state, at: new Date() });
  if (a.history.length > 50) a.history.shift();
  a.state = state;
  a.since = Date.now();
}

function onRadar(s, t) {
  const a = get(s.aircraft_id);
  remember(a.radarBySeq, s.seq, s.altitude_m);
  remember(a.rangeBySeq, s.seq, s.range_m);
  a.lastRange = s.range_m;
  // The command may have come first: its row takes the sample now.
  const row = a.rowBySeq.get(s.seq);
  if (row && row.radar === null && row.measured) { row.radar = s.altitude_m; a.dirty = true; }
}

// An airframe model's air data (the paper's plant has none): the table's airspeed.
function onAirData(s) { get(s.aircraft_id).air = s; }

function onTruth(s) {
  const a = get(s.aircraft_id);
  a.truth = s;
  remember(a.truthBySeq, s.seq, s.altitude_m);
  if (s.round_trip_ns >= 0) a.roundTripMs = s.round_trip_ns / 1e6;
  const row = a.rowBySeq.get(s.seq);
  if (row && row.truth === null) { row.truth = s.altitude_m; a.dirty = true; }
}

// One row per command: the radar sample it answers, the truth at that
// sample, the reference and the command.
function onCommand(c, t) {
  const a = get(c.aircraft_id);
  a.lastCommand = c;
  setState(a, c.state);
  // A coasting or lost command used no radar sample: its row has none.
  const measured = c.state !== "coasting" && c.state !== "lost";
  const radar = measured && a.radarBySeq.has(c.answers_seq) ? a.radarBySeq.get(c.answers_seq) : null;
  const truth = a.truthBySeq.has(c.answers_seq) ? a.truthBySeq.get(c.answers_seq) : null;
  const row = { t, measured, radar, truth, ref: c.reference_m, pitch: degrees(c.pitch_cmd_rad) };
  a.rows.push(row);
  remember(a.rowBySeq, c.answers_seq, row);
  if (a.rows.length > WINDOW_ROWS) a.rows.splice(0, a.rows.length - WINDOW_ROWS);
  // The glide path is drawn against the radar's range: the one of the
  // sample the command answers (a coasting command: the latest).
  const range = a.rangeBySeq.has(c.answers_seq) ? a.rangeBySeq.get(c.answers_seq) : a.lastRange;
  if (range !== undefined) {
    // uPlot wants x ascending: the range falls, so a new point goes first,
    // unless the radar's noise puts it behind one already drawn.
    const g = a.glide;
    let at = 0;
    while (at < g.range.length && g.range[at] < range) ++at;
    g.range.splice(at, 0, range); g.alt.splice(at, 0, truth !== null ? truth : radar); g.ref.splice(at, 0, c.reference_m);
    for (const k of Object.keys(g)) if (g[k].length > WINDOW_ROWS) g[k].length = WINDOW_ROWS;
  }
  a.dirty = true;
}

function onLateral(s) {
  const a = get(s.aircraft_id);
  remember(a.lateralBySeq, s.seq, s.lateral_m);
  remember(a.rangeBySeq, s.seq, s.range_m);
  a.lastLateral = s.lateral_m;
}

// One plan-view point per bank command: the range and lateral deviation of
// the sample it answers (a coasting command: the filter's position).
function onBank(c) {
  const a = get(c.aircraft_id);
  a.lastBank = c;
  if (!a.plots.plan) makePlanView(a);
  const measured = c.state !== "coasting" && c.state !== "lost";
  const y = measured && a.lateralBySeq.has(c.answers_seq) ? a.lateralBySeq.get(c.answers_seq) : c.position_m;
  const range = a.rangeBySeq.has(c.answers_seq) ? a.rangeBySeq.get(c.answers_seq) : a.lastRange;
  if (range === undefined) return;
  const p = a.planView;
  let at = 0;
  while (at < p.range.length && p.range[at] < range) ++at;
  p.range.splice(at, 0, range); p.lateral.splice(at, 0, y); p.bank.splice(at, 0, degrees(c.bank_cmd_rad));
  for (const k of Object.keys(p)) if (p[k].length > WINDOW_ROWS) p[k].length = WINDOW_ROWS;
  a.dirty = true;
}

function onStatus(s) {
  tracker = s;
  for (const st of s.aircraft) {
    const a = get(st.aircraft_id);
    a.status = st;
  }
}

function onPlan(p) { get(p.aircraft_id).plan = p; }

// Alarms of one kind for one aircraft are one banner: its count, its first
// and last time, and a level that escalates with the rate (a warning that
// comes ESCALATE_COUNT times within ESCALATE_WINDOW_MS is shown as an error).
const ESCALATE_COUNT = 5;
const ESCALATE_WINDOW_MS = 10000;
const LEVELS = { info: 0, warning: 1, error: 2 };

function onAlarm(al) {
  const now = new Date();
  const key = `${al.aircraft_id}/${al.kind}`;
  let entry = alarms.find((x) => x.key === key);
  if (!entry) {
    entry = { key, kind: al.kind, aircraft_id: al.aircraft_id, count: 0, first: now, times: [] };
    alarms.unshift(entry);
  } else {
    alarms.splice(alarms.indexOf(entry), 1);  // the latest goes first
    alarms.unshift(entry);
  }
  entry.count += 1;
  entry.last = now;
  entry.message = al.message;
  entry.times.push(now.getTime());
  while (entry.times.length && entry.times[0] < now.getTime() - ESCALATE_WINDOW_MS) entry.times.shift();
  const escalated = al.level === "warning" && entry.times.length >= ESCALATE_COUNT;
  entry.level = escalated ? "error" : (LEVELS[al.level] ?? 0) >= (LEVELS[entry.level] ?? -1) ? al.level : entry.level;
  entry.rate = entry.times.length;
  if (alarms.length > 200) alarms.length = 200;
  renderAlarms();
}

function renderAlarms() {
  const box = document.getElementById("alarms");
  box.replaceChildren(...alarms.slice(0, 8).map((al) => {
    const d = document.createElement("div");
    d.className = "alarm";
    d.dataset.level = al.level;
    d.dataset.kind = al.kind;
    d.dataset.aircraftId = al.aircraft_id;
    d.dataset.count = al.count;
    const times = al.count > 1
      ? `×${al.count} (${al.rate} in ${ESCALATE_WINDOW_MS / 1000} s), first ${al.first.toLocaleTimeString()}, last `
      : "";
    d.textContent = `${times}${al.last.toLocaleTimeString()}  ${al.message}`;
    return d;
  }));
}

// The pitch command in the unit a coupler's limits are stated in.
function degrees(rad) { return rad * 180 / Math.PI; }

function fmt(v, digits = 1) { return v === null || v === undefined || Number.isNaN(v) ? "–" : Number(v).toFixed(digits); }

function render() {
  const list = [...aircraft.values()].sort((x, y) =>
    (URGENCY[x.state] ?? 9) - (URGENCY[y.state] ?? 9) ||
    ((y.status?.samples_rejected ?? 0) - (x.status?.samples_rejected ?? 0)) || x.id - y.id);
  const body = document.querySelector("#overview tbody");
  body.replaceChildren(...list.map((a) => {
    const tr = document.createElement("tr");
    tr.dataset.aircraftId = a.id;
    tr.dataset.state = a.state;
    const c = a.lastCommand, st = a.status;
    const alt = a.truth ? a.truth.altitude_m : c ? c.position_m : null;
    const cells = [a.id, `<span class="state" data-state="${a.state}">${a.state}</span>`,
      fmt((Date.now() - a.since) / 1000) + " s", fmt(alt), fmt(c?.reference_m), fmt(c?.error_m, 2),
      fmt(c ? degrees(c.pitch_cmd_rad) : null, 2), fmt(a.lastRange, 0), fmt(a.air ? a.air.airspeed_m_s : null, 1), st?.samples_received ?? "–",
      st?.samples_used ?? "–", st?.samples_rejected ?? "–", st?.coasted_ticks ?? "–", fmt(a.roundTripMs, 2),
      a.plan ? `${a.plan.kind} r${a.plan.revision}` : "–", fmt(a.lastLateral, 2),
      fmt(a.lastBank ? degrees(a.lastBank.bank_cmd_rad) : null, 2)];
    tr.innerHTML = cells.map((v) => `<td>${v}</td>`).join("");
    tr.onclick = () => a.card.scrollIntoView({ behavior: "smooth" });
    return tr;
  }));
  for (const a of list) {
    const card = a.card;
    const badge = card.querySelector(".state");
    badge.dataset.state = a.state;
    badge.textContent = a.state;
    card.dataset.state = a.state;
    card.dataset.alarm = String(a.state === "coasting" || a.state === "lost");
    card.querySelector(".history").textContent =
      a.history.slice(-12).map((h) => `${h.at.toLocaleTimeString()} ${h.state}`).join(" → ");
    const st = a.status;
    card.querySelector(".ledger").textContent = st
      ? `samples received ${st.samples_received} = used ${st.samples_used} + superseded ${st.samples_superseded}` +
        ` + rejected ${st.samples_rejected}` +
        Object.entries(st.samples_by_fate).filter(([k, v]) => v > 0 && k !== "used" && k !== "superseded")
          .map(([k, v]) => ` (${k} ${v})`).join("") +
        `; commands ${st.commands_sent}, coasted ${st.coasted_ticks}, lost ${st.lost_ticks}` +
        `; round trip ${fmt(a.roundTripMs, 2)} ms` +
        (tracker ? `; sample age p50 ${fmt(tracker.sample_age_ns.p50 / 1e3)} µs p99 ${fmt(tracker.sample_age_ns.p99 / 1e3)} µs` : "")
      : "no tracker status yet";
    if (a.dirty) {
      const r = a.rows;
      a.plots.altitude.setData([r.map((x) => x.t), r.map((x) => x.radar), r.map((x) => x.truth), r.map((x) => x.ref),
        r.map((x) => x.pitch)]);
      a.plots.glide.setData([a.glide.range, a.glide.alt, a.glide.ref]);
      if (a.plots.plan) a.plots.plan.setData([a.planView.range, a.planView.lateral, a.planView.bank]);
      card.dataset.points = r.length;
      a.dirty = false;
    }
  }
  if (tracker) {
    document.getElementById("tracker").textContent =
      `tracker ${tracker.tracker_id}: ${tracker.ticks} ticks, ${tracker.overruns} overruns, ` +
      `${tracker.deadline_misses} deadline misses, tick compute p99 ${fmt(tracker.tick_compute_ns.p99 / 1e3)} µs`;
  }
}

function connect() {
  const badge = document.getElementById("connection");
  const ws = new WebSocket(`ws://${location.host}/`, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  const decoder = new TextDecoder();
  ws.onopen = () => { badge.dataset.state = "open"; badge.textContent = "live"; };
  ws.onclose = () => {
    badge.dataset.state = "closed"; badge.textContent = "disconnected: retrying";
    setTimeout(connect, 1000);
  };
  ws.onmessage = (ev) => {
    if (typeof ev.data === "string") {
      const m = JSON.parse(ev.data);
      if (m.op === "advertise") {
        const subs = [];
        for (const c of m.channels) { channels.set(c.id, c.topic); subs.push({ id: c.id, channelId: c.id }); }
        ws.send(JSON.stringify({ op: "subscribe", subscriptions: subs }));
      }
      return;
    }
    const view = new DataView(ev.data);
    if (view.getUint8(0) !== 0x01) return;
    const topic = channels.get(view.getUint32(1, true));
    const t = Number(view.getBigUint64(5, true)) / 1e9;
    const msg = JSON.parse(decoder.decode(new Uint8Array(ev.data, 13)));
    switch (topic) {
      case "als_radar_sample": onRadar(msg, t); break;
      case "als_aircraft_truth": onTruth(msg); break;
      case "als_aircraft_air_data": onAirData(msg); break;
      case "als_pitch_command": onCommand(msg, t); break;
      case "als_tracker_status": onStatus(msg); break;
      case "als_approach_plan": onPlan(msg); break;
      case "als_console_alarm": onAlarm(msg); break;
      case "als_lateral_sample": onLateral(msg); break;
      case "als_bank_command": onBank(msg); break;
    }
  };
}

connect();
setInterval(render, REDRAW_MS);
