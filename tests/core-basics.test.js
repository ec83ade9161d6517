// The WASM core through its JavaScript face: the same results in batch and one sample at a time,
// unit quaternions whatever comes in, errors for bad options, and the project's small fixtures.

import { test } from "node:test";
import assert from "node:assert/strict";
import { MotionCore, METHODS, wasmMemory } from "../tools/core.js";
import { pushRows, MAX_ROWS } from "../web/src/core-io.js";
import { replayLog } from "../tools/replay.js";
import { evaluate } from "../tools/eval.js";

const fixture = (name) => new URL(`fixtures/${name}`, import.meta.url).pathname;

function rows(n, f) {
  const out = new Float64Array(n * 7);
  for (let i = 0; i < n; i++) out.set(f(i), i * 7);
  return out;
}

test("pushRows (rows in place in the module's memory) gives pushBatch's estimates; too many rows are refused", () => {
  const data = rows(3000, (i) => [i / 60, 0.3 * Math.sin(i / 20), 0.1, -0.2 * Math.cos(i / 30), 0.5, 9.7, 1.1]);
  const a = new MotionCore("fused");
  const b = new MotionCore("fused");
  for (let o = 0; o < 3000; o += 700) {
    const part = data.subarray(o * 7, Math.min(3000, o + 700) * 7);
    assert.deepEqual(Array.from(pushRows(b, wasmMemory, part)), Array.from(a.pushBatch(part)), `rows from ${o}`);
  }
  assert.equal(MotionCore.inputStride(), 7);
  assert.equal(MotionCore.outputStride(), 9);
  assert.equal(pushRows(b, wasmMemory, new Float64Array(0)).length, 0);
  assert.throws(() => pushRows(b, wasmMemory, new Float64Array(7 * (MAX_ROWS + 1))), /at most 65536/);
  assert.throws(() => pushRows(b, wasmMemory, new Float64Array(10)), /whole number/);
  assert.equal(b.inputBuffer(1e9), 0, "no room for a billion rows, and no abort");
  // The rows run once: a second pushInput runs none (it would replay them back in time).
  const c = new MotionCore("fused");
  pushRows(c, wasmMemory, data.subarray(0, 700 * 7));
  const before = Array.from(c.counters());
  c.pushInput();
  assert.deepEqual(Array.from(c.counters()), before);
});

test("batch and single-sample calls agree exactly", () => {
  const data = rows(500, (i) => [i / 60, 0.3 * Math.sin(i / 20), 0.1, -0.2 * Math.cos(i / 30), 0.5, 9.7, 1.1]);
  for (const method of METHODS) {
    const a = new MotionCore(method);
    const b = new MotionCore(method);
    const batch = a.pushBatch(data);
    const k = MotionCore.outputStride();
    const one = new Float64Array(k);
    for (let i = 0; i < 500; i++) {
      b.push(...data.subarray(i * 7, i * 7 + 7));
      b.readEstimate(one);
      assert.deepEqual(Array.from(one), Array.from(batch.subarray(i * k, i * k + k)), `${method} row ${i}`);
    }
  }
});

test("hostile rows keep the quaternion finite and unit", () => {
  const bad = [NaN, Infinity, -Infinity, 1e308, -1e308, 0];
  const data = rows(3000, (i) => {
    const pick = (k) => bad[(i * 7 + k * 3) % bad.length];
    const t = i % 97 === 0 ? NaN : i % 89 === 0 ? i / 60 - 5 : i / 60;
    return i % 3 === 0 ? [t, pick(1), pick(2), 0.1, pick(4), 9.8, pick(6)] : [t, 0.2, -0.1, 0.05, 0.3, 9.6, 1.0];
  });
  for (const method of METHODS) {
    const out = new MotionCore(method).pushBatch(data);
    const k = MotionCore.outputStride();
    for (let i = 0; i < 3000; i++) {
      const q = out.subarray(i * k, i * k + 4);
      assert.ok(q.every(Number.isFinite), `${method} row ${i}: ${q}`);
      assert.ok(Math.abs(Math.hypot(...q) - 1) <= 1e-9, `${method} row ${i}: norm ${Math.hypot(...q)}`);
    }
  }
});

test("unknown method is a clear error; a partial row is counted, not read", () => {
  assert.throws(() => new MotionCore("madgwick"), /unknown method "madgwick"/);
  const core = new MotionCore("fused");
  assert.equal(core.pushBatch(new Float64Array(10)).length, MotionCore.outputStride());
  assert.equal(core.counters()[1], 1);
});

test("a still, biased phone: static, seed and fused find the bias (0.5, -0.3, 0.8) deg/s", async () => {
  for (const method of ["static", "seed", "fused"]) {
    const r = await replayLog(fixture("still-phone.jsonl"), { method });
    const last = r.estimates.subarray((r.times.length - 1) * r.stride);
    const deg = Array.from(last.subarray(4, 7), (b) => (b * 180) / Math.PI);
    assert.ok(Math.hypot(deg[0] - 0.5, deg[1] + 0.3, deg[2] - 0.8) < 0.06, `${method}: ${deg}`);
    assert.equal(last[7] & 1, 1, `${method}: at rest`);
  }
  const r = await replayLog(fixture("still-phone.jsonl"), { method: "gyro" });
  assert.deepEqual(Array.from(r.estimates.subarray(4, 7)), [0, 0, 0]);
});

test("a 90 degree turn is measured within 0.5 degree by every method", async () => {
  for (const method of METHODS) {
    const m = evaluate(await replayLog(fixture("turn-z-90.jsonl"), { method }));
    assert.ok(m.driftMax < 0.5, `${method}: ${m.driftMax}`);
  }
});

test("iOS-inverted accelerometer is detected from the data and gives the same attitude", async () => {
  const n = 300;
  const android = rows(n, (i) => [i / 60, 0, 0, 0, 0.3, 9.5, 2.4]);
  const ios = rows(n, (i) => [i / 60, 0, 0, 0, -0.3, -9.5, -2.4]);
  const a = new MotionCore("fused");
  const b = new MotionCore("fused");
  const k = MotionCore.outputStride();
  const qa = a.pushBatch(android).subarray((n - 1) * k, (n - 1) * k + 4);
  const qb = b.pushBatch(ios).subarray((n - 1) * k, (n - 1) * k + 4);
  assert.equal(a.accelSign(), 1);
  assert.equal(b.accelSign(), -1);
  const dot = Math.abs(qa.reduce((s, v, i) => s + v * qb[i], 0));
  assert.ok(dot > Math.cos((0.5 * Math.PI) / 180 / 2), `attitudes differ: ${qa} vs ${qb}`);
});

test("pushBatchLatest and takeStepsInto give what pushBatch and takeSteps give, without new arrays", async () => {
  const { readLogFile } = await import("../tools/logfile.js");
  const { writeMotionRow } = await import("../web/src/frames.js");
  const list = [];
  for await (const ev of readLogFile(fixture("sim-walk.jsonl.gz"))) if (ev.type === "motion") list.push(ev);
  const data = new Float64Array(list.length * 7);
  list.forEach((ev, i) => writeMotionRow(data, i * 7, ev.t, ev));
  const k = MotionCore.outputStride();
  const a = new MotionCore("fused");
  const b = new MotionCore("fused");
  const latest = new Float64Array(k);
  const buf = new Float64Array(2 * MotionCore.stepStride()); // small on purpose: steps stay queued
  const stepsA = [];
  const stepsB = [];
  for (let i = 0; i < list.length; i += 100) {
    const rows = data.subarray(i * 7, Math.min(list.length, i + 100) * 7);
    const all = a.pushBatch(rows);
    stepsA.push(...a.takeSteps());
    b.pushBatchLatest(rows, latest);
    assert.deepEqual(Array.from(latest), Array.from(all.subarray(all.length - k)));
    for (let n; (n = b.takeStepsInto(buf)) > 0; ) stepsB.push(...buf.subarray(0, n * MotionCore.stepStride()));
  }
  assert.ok(stepsA.length / MotionCore.stepStride() >= 6, `${stepsA.length / 3} steps on the simulated walk`);
  assert.deepEqual(stepsB, stepsA);
});
