// Live path: CDP virtual sensors (PLATFORM.md §6.2b) produce trusted devicemotion events; turning
// at a known rate for a few seconds must turn the camera by rate × time, in portrait and landscape.

import test from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { readFile } from "node:fs/promises";
import { LogReader } from "../../web/src/log.js";
import { motionSensors, openApp, skipReason, waitState } from "./harness.js";

const skip = skipReason();
const RATE = 0.5; // rad/s about the vertical
const SECONDS = 3;
const G = 9.8;

// Poses: the screen angle and which device axis points up (PLATFORM.md §3.1: angle 90 = top edge left,
// so device +x points up; angle 270 = top edge right, device −x up).
const POSES = [
  { name: "portrait", angle: 0, type: "portraitPrimary", w: 400, h: 800, up: [0, 1, 0], query: "?method=static" },
  { name: "portrait", angle: 0, type: "portraitPrimary", w: 400, h: 800, up: [0, 1, 0] },
  { name: "landscape, top edge left (90)", angle: 90, type: "landscapePrimary", w: 800, h: 400, up: [1, 0, 0] },
  { name: "landscape, top edge right (270)", angle: 270, type: "landscapeSecondary", w: 800, h: 400, up: [-1, 0, 0] },
];

const wrap180 = (d) => ((((d + 180) % 360) + 360) % 360) - 180;
const xyz = ([x, y, z], k = 1) => ({ xyz: { x: x * k, y: y * k, z: z * k } });

test("live sensors: the camera turns by the angle the phone turned", { skip: skip ?? false, timeout: 240_000 }, async (t) => {
  const { server, context } = await openApp(t, { launchOptions: { viewport: null } }); // our own device metrics below, not Playwright's
  for (const pose of POSES) {
    await t.test(`${pose.name}${pose.query ?? ""}`, async (st) => {
      const page = await context.newPage();
      const { cdp, enable, read } = await motionSensors(context, page);
      await cdp.send("Emulation.setDeviceMetricsOverride", {
        width: pose.w,
        height: pose.h,
        deviceScaleFactor: 1,
        mobile: true,
        screenOrientation: { type: pose.type, angle: pose.angle },
      });
      await enable();
      await read("accelerometer", xyz(pose.up, G));
      await read("linear-acceleration", xyz([0, 0, 0]));
      await read("gyroscope", xyz([0, 0, 0]));

      await page.goto(`${server.url}/${pose.query ?? ""}`);
      await waitState(page, (s) => s.ready, null, 60_000);
      await page.click("#start-button");
      const before = await waitState(page, (s) => s.source === "live" && s.initialized && s.samples > 60, null, 30_000);
      assert.equal(before.screenAngle, pose.angle, "screen angle seen by the app");
      assert.ok(Math.abs(before.pitch) < 3 && Math.abs(before.roll) < 3, `upright phone looks at the horizon (pitch ${before.pitch}, roll ${before.roll})`);

      // The events the page really got, integrated on their own timestamps (trapezoid): headless
      // SwiftShader renders slowly and the 60 Hz pump runs on the main thread, so events come late
      // and irregular, and wall-clock time × rate is only good to a few degrees.
      await page.evaluate((up) => {
        window.__turn = { deg: 0, last: null, n: 0 };
        addEventListener("devicemotion", (e) => {
          const r = e.rotationRate;
          if (!r || r.alpha === null) return;
          const w = up[0] * r.alpha + up[1] * r.beta + up[2] * r.gamma; // deg/s about the vertical
          const tr = window.__turn;
          if (tr.last) tr.deg += ((w + tr.last.w) / 2) * ((e.timeStamp - tr.last.t) / 1000);
          tr.last = { t: e.timeStamp, w };
          tr.n++;
        });
      }, pose.up);
      // Turn left (counter-clockwise from above) about the vertical for SECONDS.
      await read("gyroscope", xyz(pose.up, RATE));
      const t0 = Date.now();
      await page.waitForTimeout(SECONDS * 1000);
      await read("gyroscope", xyz([0, 0, 0]));
      const held = (Date.now() - t0) / 1000;
      await page.waitForTimeout(600);
      const after = await page.evaluate(() => window.panowalk.state());
      const delivered = await page.evaluate(() => window.__turn);

      const turned = wrap180(after.yaw - before.yaw);
      const commanded = (RATE * held * 180) / Math.PI;
      assert.ok(delivered.n > 15 * SECONDS, `devicemotion kept flowing (${delivered.n} events)`);
      assert.ok(Math.abs(delivered.deg - commanded) < 5, `the browser delivered ${delivered.deg.toFixed(2)}° of ${commanded.toFixed(2)}° commanded`);
      st.diagnostic(`view turned ${turned.toFixed(2)}°, events ${(-delivered.deg).toFixed(2)}°, commanded ${(-commanded).toFixed(2)}°`);
      // View yaw is positive to the right, so a left turn is negative.
      assert.ok(Math.abs(turned + delivered.deg) <= 2, `turned ${turned.toFixed(2)}°, expected ${(-delivered.deg).toFixed(2)}° (±2°)`);
      assert.ok(Math.abs(after.pitch) < 2 && Math.abs(after.roll) < 2, `still level after the turn (pitch ${after.pitch}, roll ${after.roll})`);
      await page.close();
    });
  }
});

test("live sensors: calibration, recenter, gyro off, and the recorder's log", { skip: skip ?? false, timeout: 240_000 }, async (t) => {
  const { server, context } = await openApp(t, { launchOptions: { acceptDownloads: true } });
  const page = await context.newPage();
  const { enable, read } = await motionSensors(context, page);
  await enable();
  const BIAS = [0.02, -0.01, 0.005]; // rad/s, a still phone with a biased gyro
  await read("accelerometer", xyz([0, 1, 0], G));
  await read("linear-acceleration", xyz([0, 0, 0]));
  await read("gyroscope", xyz(BIAS));
  await page.goto(`${server.url}/`);
  await waitState(page, (s) => s.ready, null, 60_000);
  await page.click("#start-button");
  await waitState(page, (s) => s.source === "live" && s.initialized, null, 30_000);
  await page.click("#record");

  await page.click("#calibrate");
  assert.ok(await page.isVisible("#calibration"), "the hold-still panel is shown");
  const cal = await waitState(page, (s) => s.calibration && s.calibration.progress >= 1 && !s.calibration.active, null, 30_000);
  assert.match(cal.calibration.text, /Gyro bias found/);
  for (let i = 0; i < 3; i++) {
    // Chromium rounds the gyro to 0.1 °/s (PLATFORM.md §1.5).
    const want = Math.round((BIAS[i] * 180) / Math.PI / 0.1) * 0.1;
    assert.ok(Math.abs((cal.bias[i] * 180) / Math.PI - want) < 0.06, `bias ${i}: ${(cal.bias[i] * 180) / Math.PI} °/s, want ${want}`);
  }
  await page.click("#calibration .calib-close");

  // After calibration a still, biased phone does not drift.
  const y0 = (await page.evaluate(() => window.panowalk.state())).yaw;
  await page.waitForTimeout(2000);
  const y1 = (await page.evaluate(() => window.panowalk.state())).yaw;
  assert.ok(Math.abs(wrap180(y1 - y0)) < 0.5, `drift after calibration ${wrap180(y1 - y0)}° in 2 s`);

  // Turn, then Recenter: what is in view becomes the scene's forward view (startBearing 0).
  await read("gyroscope", xyz([BIAS[0], BIAS[1] + 0.6, BIAS[2]]));
  await page.waitForTimeout(1500);
  await read("gyroscope", xyz(BIAS));
  await page.waitForTimeout(400);
  const turned = await page.evaluate(() => window.panowalk.state());
  assert.ok(Math.abs(wrap180(turned.viewBearing)) > 20, `turned away from forward (bearing ${turned.viewBearing})`);
  await page.click("#recenter");
  const centred = await page.evaluate(() => window.panowalk.state());
  assert.ok(Math.abs(wrap180(centred.viewBearing)) < 1, `recentred (bearing ${centred.viewBearing})`);

  // Gyro off: the view stays where it is and no longer follows the phone.
  await page.click("#gyro");
  const off0 = await page.evaluate(() => window.panowalk.state());
  assert.equal(off0.gyro, false);
  assert.ok(Math.abs(wrap180(off0.viewBearing - centred.viewBearing)) < 1, "no jump when the gyro is switched off");
  await read("gyroscope", xyz([BIAS[0], BIAS[1] + 0.6, BIAS[2]]));
  await page.waitForTimeout(1000);
  await read("gyroscope", xyz(BIAS));
  const off1 = await page.evaluate(() => window.panowalk.state());
  assert.ok(Math.abs(wrap180(off1.yaw - off0.yaw)) < 0.5, "gyro off: turning the phone does not turn the view");

  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#record")]);
  assert.match(download.suggestedFilename(), /^panowalk-.*\.jsonl$/);
  const text = await readFile(await download.path(), "utf8");
  const reader = new LogReader("recorded");
  const events = text.trimEnd().split("\n").map((l) => reader.line(l));
  assert.equal(events[0].type, "header");
  const motion = events.filter((e) => e?.type === "motion");
  assert.ok(motion.length > 100, `${motion.length} motion lines`);
  assert.ok(Math.abs(motion[10].rotationRate.alpha - 1.1) < 0.051, `rotationRate in deg/s (${motion[10].rotationRate.alpha})`);
  assert.ok(Math.abs(motion[10].accelerationIncludingGravity.y - 9.8) < 0.051);
  assert.ok(events.some((e) => e?.type === "screen" && e.angle === 0), "the screen angle is recorded");

  // The recording replays through the app (Replay button, the file chooser path).
  await page.setInputFiles("#replay-file", await download.path().then((p) => ({ name: "recorded.jsonl", mimeType: "application/jsonl", buffer: readFileSync(p) })));
  const replayed = await waitState(page, (s) => s.source === "replay" && s.replay?.done, null, 60_000);
  assert.equal(replayed.error, null);
  assert.ok(replayed.samples >= motion.length - 1, `replayed ${replayed.samples} of ${motion.length} motion lines`);
});

test("live sensors: events stopping shows a note, and the view follows again when they resume", { skip: skip ?? false, timeout: 120_000 }, async (t) => {
  const { server, context } = await openApp(t);
  const page = await context.newPage();
  const { enable: sensors, read } = await motionSensors(context, page);
  const still = async () => {
    await read("accelerometer", xyz([0, 1, 0], G));
    await read("linear-acceleration", xyz([0, 0, 0]));
    await read("gyroscope", xyz([0, 0, 0]));
  };
  await sensors(true);
  await still();
  await page.goto(`${server.url}/`);
  await waitState(page, (s) => s.ready, null, 60_000);
  await page.click("#start-button");
  await waitState(page, (s) => s.source === "live" && s.initialized && s.samples > 30, null, 30_000);
  // The sensors go away (as when the OS stops delivering): a note, drag keeps working.
  await sensors(false);
  const stalled = await waitState(page, (s) => s.sensorStatus === "stalled", null, 10_000);
  assert.match(await page.textContent("#messages"), /Motion events stopped/);
  await page.keyboard.press("ArrowRight");
  await waitState(page, (s, y) => Math.abs(wrap180(s.yaw - y - 5)) < 0.2, stalled.yaw, 10_000);
  // They come back: live again, note gone, the view turns with the phone.
  await sensors(true);
  await still();
  const back = await waitState(page, (s) => s.sensorStatus === "live", null, 10_000);
  assert.doesNotMatch(await page.textContent("#messages"), /Motion events stopped/);
  await read("gyroscope", xyz([0, 1, 0], RATE));
  await page.waitForTimeout(1500);
  await read("gyroscope", xyz([0, 0, 0]));
  const turned = await page.evaluate(() => window.panowalk.state());
  assert.ok(wrap180(turned.yaw - back.yaw) < -20, `the view follows the phone again (${wrap180(turned.yaw - back.yaw)}°)`);
});
