// ugvwatch view: draws what the detector sees, from the JSON messages of /ws (docs/view.md).
// The vehicle frame is REP-103: x forward (up on the canvas), y to the left (left on the canvas).
"use strict";

const scanCanvas = document.getElementById("scan");
const scanCtx = scanCanvas.getContext("2d");
const cameraCanvas = document.getElementById("camera");
const cameraCtx = cameraCanvas.getContext("2d");
const statusText = document.getElementById("status");
const humanRows = document.querySelector("#humans tbody");
const controls = document.getElementById("replay-controls");
const pauseButton = document.getElementById("pause");
const stepButton = document.getElementById("step");
const speedSelect = document.getElementById("speed");

const PIXELS_PER_METRE = 24;
const ORIGIN = { x: scanCanvas.width / 2, y: scanCanvas.height * 0.62 };
let socket = null;
let lastCycle = null;
let image = null;        // { bitmap, width, height }: the latest camera frame, of the frame's own size
let lastSeq = null;      // the last datagram seq shown
let paused = false;

function toCanvas(x, y) {
  return [ORIGIN.x - y * PIXELS_PER_METRE, ORIGIN.y - x * PIXELS_PER_METRE];
}

// P 0 → blue, 0.5 → yellow, 1 → red.
function probabilityColour(p) {
  const t = Math.max(0, Math.min(1, p));
  const r = Math.round(t < 0.5 ? 60 + 390 * t : 255);
  const g = Math.round(t < 0.5 ? 120 + 200 * t : 220 - 400 * (t - 0.5));
  const b = Math.round(t < 0.5 ? 255 - 400 * t : 55 - 100 * (t - 0.5));
  return `rgb(${r},${g},${Math.max(0, b)})`;
}

function drawGrid(ctx) {
  ctx.strokeStyle = "#1f2830";
  ctx.lineWidth = 1;
  for (let r = 5; r <= 30; r += 5) {
    ctx.beginPath();
    ctx.arc(ORIGIN.x, ORIGIN.y, r * PIXELS_PER_METRE, 0, 2 * Math.PI);
    ctx.stroke();
  }
  ctx.fillStyle = "#44505c";
  ctx.fillText("x", ORIGIN.x + 4, 12);
  ctx.beginPath();
  ctx.moveTo(ORIGIN.x, 0); ctx.lineTo(ORIGIN.x, scanCanvas.height);
  ctx.moveTo(0, ORIGIN.y); ctx.lineTo(scanCanvas.width, ORIGIN.y);
  ctx.stroke();
  // The vehicle: a triangle pointing forward.
  ctx.fillStyle = "#8b96a1";
  ctx.beginPath();
  ctx.moveTo(ORIGIN.x, ORIGIN.y - 10);
  ctx.lineTo(ORIGIN.x - 6, ORIGIN.y + 6);
  ctx.lineTo(ORIGIN.x + 6, ORIGIN.y + 6);
  ctx.fill();
}

function drawZone(ctx, zone) {
  if (!zone) return;
  const [x0, y0] = toCanvas(zone.x_max, zone.y_max);
  const [x1, y1] = toCanvas(zone.x_min, zone.y_min);
  ctx.save();
  ctx.setLineDash([6, 4]);
  ctx.strokeStyle = "#c07020";
  ctx.lineWidth = 1.5;
  ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
  ctx.restore();
}

function inside(px, py) {
  return px >= 0 && py >= 0 && px < scanCanvas.width && py < scanCanvas.height;
}

function drawScan(cycle) {
  const ctx = scanCtx;
  ctx.clearRect(0, 0, scanCanvas.width, scanCanvas.height);
  drawGrid(ctx);
  drawZone(ctx, cycle.zone);
  let points = 0;
  ctx.fillStyle = "#7d8790";
  const p = cycle.points || [];
  for (let i = 0; i + 1 < p.length; i += 2) {
    const [px, py] = toCanvas(p[i], p[i + 1]);
    if (!inside(px, py)) continue;
    ctx.fillRect(px - 1, py - 1, 2, 2);
    ++points;
  }
  for (const c of cycle.clusters || []) {
    ctx.fillStyle = probabilityColour(c.p_laser);
    const q = c.points || [];
    for (let i = 0; i + 1 < q.length; i += 2) {
      const [px, py] = toCanvas(q[i], q[i + 1]);
      if (inside(px, py)) ctx.fillRect(px - 2, py - 2, 4, 4);
    }
  }
  let humans = 0;
  ctx.font = "12px sans-serif";
  for (const h of cycle.humans || []) {
    const [px, py] = toCanvas(h.x, h.y);
    ctx.strokeStyle = h.in_zone ? "#ff5a4f" : "#4fd18b";
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(px, py, 10, 0, 2 * Math.PI);
    ctx.stroke();
    if (h.vx !== undefined && h.vy !== undefined) {
      // The velocity over one second.
      const [ex, ey] = toCanvas(h.x + h.vx, h.y + h.vy);
      ctx.beginPath();
      ctx.moveTo(px, py); ctx.lineTo(ex, ey);
      ctx.stroke();
      const a = Math.atan2(ey - py, ex - px);
      ctx.beginPath();
      ctx.moveTo(ex, ey);
      ctx.lineTo(ex - 7 * Math.cos(a - 0.4), ey - 7 * Math.sin(a - 0.4));
      ctx.lineTo(ex - 7 * Math.cos(a + 0.4), ey - 7 * Math.sin(a + 0.4));
      ctx.closePath();
      ctx.fillStyle = ctx.strokeStyle;
      ctx.fill();
    }
    ctx.fillStyle = "#e8eef4";
    ctx.fillText(`#${h.id} P ${h.p.toFixed(2)}`, px + 12, py - 8);
    ++humans;
  }
  document.body.dataset.points = String(points);
  document.body.dataset.humans = String(humans);
}

function drawCamera(cycle) {
  const ctx = cameraCtx;
  ctx.clearRect(0, 0, cameraCanvas.width, cameraCanvas.height);
  if (!image) {
    ctx.fillStyle = "#44505c";
    ctx.fillText("no camera frame", 10, 20);
    document.body.dataset.windows = "0";
    return;
  }
  const scale = cameraCanvas.width / image.width;
  const height = Math.round(image.height * scale);
  if (cameraCanvas.height !== height) cameraCanvas.height = height;
  ctx.drawImage(image.bitmap, 0, 0, cameraCanvas.width, height);
  let windows = 0;
  for (const r of (cycle && cycle.regions) || []) {
    // The strongest windows the SVM called positive, thin, under the region's outline.
    ctx.strokeStyle = "#f2d45c";
    ctx.lineWidth = 1;
    for (const [x, y, w, h] of r.shown_windows || []) {
      ctx.strokeRect(x * scale, y * scale, w * scale, h * scale);
      ++windows;
    }
    ctx.strokeStyle = r.positive ? "#4fd18b" : "#c07020";
    ctx.lineWidth = r.positive ? 2 : 1;
    ctx.strokeRect(r.x * scale, r.y * scale, r.w * scale, r.h * scale);
    ctx.fillStyle = ctx.strokeStyle;
    ctx.fillText(`${r.positive_windows}/${r.windows}`, r.x * scale + 2, r.y * scale + 11);
  }
  document.body.dataset.windows = String(windows);
}

function showHumans(cycle) {
  const rows = (cycle.humans || []).map((h) => {
    const pc = h.p_camera === null || h.p_camera === undefined ? "–" : h.p_camera.toFixed(2);
    return `<tr><td>${h.id}</td><td>${h.x.toFixed(2)}</td><td>${h.y.toFixed(2)}</td>` +
      `<td>${h.p.toFixed(2)}</td><td>${h.p_laser.toFixed(2)}</td><td>${pc}</td></tr>`;
  });
  humanRows.innerHTML = rows.join("");
}

function showStatus(cycle) {
  const parts = [`scan ${cycle.scan_seq}`];
  if (lastSeq !== null) parts.push(`datagram ${lastSeq}`);
  if (cycle.alarm) parts.push("ALARM");
  if (cycle.replay) {
    controls.hidden = false;
    paused = cycle.replay.paused;
    pauseButton.textContent = paused ? "resume" : "pause";
    stepButton.disabled = !paused;
    parts.push(paused ? "paused" : `replay ${cycle.replay.speed}×`);
    if (cycle.replay.ended) parts.push("end of recording");
  } else {
    parts.push("live");
  }
  statusText.textContent = parts.join(" · ");
  statusText.className = cycle.alarm ? "alarm" : "";
}

function onCycle(cycle) {
  lastCycle = cycle;
  if (cycle.seq !== null && cycle.seq !== undefined) {
    lastSeq = cycle.seq;
    document.body.dataset.seq = String(lastSeq);
  }
  drawScan(cycle);
  drawCamera(cycle);
  showHumans(cycle);
  showStatus(cycle);
}

function onImage(message) {
  const img = new Image();
  img.onload = () => {
    image = { bitmap: img, width: message.width, height: message.height };
    drawCamera(lastCycle);
  };
  img.src = "data:image/jpeg;base64," + message.jpeg;
}

function send(control) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(control);
}

pauseButton.addEventListener("click", () => send(paused ? "resume" : "pause"));
stepButton.addEventListener("click", () => send("step"));
speedSelect.addEventListener("change", () => send("speed " + speedSelect.value));

function connect() {
  const scheme = location.protocol === "https:" ? "wss:" : "ws:";
  socket = new WebSocket(`${scheme}//${location.host}/ws`);
  socket.onopen = () => { statusText.textContent = "connected"; };
  socket.onmessage = (event) => {
    const message = JSON.parse(event.data);
    if (message.type === "cycle") onCycle(message);
    else if (message.type === "image") onImage(message);
  };
  socket.onclose = () => {
    statusText.textContent = "disconnected; retrying…";
    setTimeout(connect, 1000);
  };
}

drawGrid(scanCtx);
connect();
