// Live path: CDP virtual sensors (PLATFORM.md §6.2b) produce trusted devicemotion events; turning
// at a known rate for a few seconds must turn the camera by rate × time, in portrait and landscape.

import test from "node:test";
import assert from "node:assert/strict";
import { buildOnce, launch, serve, skipReason, waitState } from "./harness.js";

const skip = skipReason();
const RATE = 0.5; // rad/s about the vertical
const SECONDS = 3;
const G = 9.8;

// Poses: the screen angle and which device axis points up (PLATFORM.md §3.1: angle 90 = top edge left,
// so device +x points up; angle 270 = top edge right, device −x up).
const POSES = [
  { name: "portrait", angle: 0, type: "portraitPrimary", w: 400, h: 800, up: [0, 1, 0], query: "?method=fused", todo: "the fused bias estimator takes a steady turn for bias (reported to the core)" },
  { name: "portrait", angle: 0, type: "portraitPrimary", w: 400, h: 800, up: [0, 1, 0] },
  { name: "landscape, top edge left (90)", angle: 90, type: "landscapePrimary", w: 800, h: 400, up: [1, 0, 0] },
  { name: "landscape, top edge right (270)", angle: 270, type: "landscapeSecondary", w: 800, h: 400, up: [-1, 0, 0] },
];

const wrap180 = (d) => ((((d + 180) % 360) + 360) % 360) - 180;
const xyz = ([x, y, z], k = 1) => ({ xyz: { x: x * k, y: y * k, z: z * k } });

test("live sensors: the camera turns by the angle the phone turned", { skip: skip ?? false, timeout: 240_000 }, async (t) => {
  buildOnce();
  const server = await serve();
  const context = await launch();
  t.after(async () => {
    await context.close();
    await server.close();
  });
  for (const pose of POSES) {
    await t.test(`${pose.name}${pose.query ?? ""}`, { todo: pose.todo ?? false }, async () => {
      const page = await context.newPage();
      const cdp = await context.newCDPSession(page);
      await cdp.send("Emulation.setDeviceMetricsOverride", {
        width: pose.w,
        height: pose.h,
        deviceScaleFactor: 1,
        mobile: true,
        screenOrientation: { type: pose.type, angle: pose.angle },
      });
      for (const type of ["accelerometer", "linear-acceleration", "gyroscope"]) {
        await cdp.send("Emulation.setSensorOverrideEnabled", { enabled: true, type, metadata: { available: true } });
      }
      const read = (type, reading) => cdp.send("Emulation.setSensorOverrideReadings", { type, reading });
      await read("accelerometer", xyz(pose.up, G));
      await read("linear-acceleration", xyz([0, 0, 0]));
      await read("gyroscope", xyz([0, 0, 0]));

      await page.goto(`${server.url}/${pose.query ?? ""}`);
      await waitState(page, (s) => s.ready, null, 60_000);
      await page.click("#start-button");
      const before = await waitState(page, (s) => s.source === "live" && s.initialized && s.samples > 60, null, 30_000);
      assert.equal(before.screenAngle, pose.angle, "screen angle seen by the app");
      assert.ok(Math.abs(before.pitch) < 3 && Math.abs(before.roll) < 3, `upright phone looks at the horizon (pitch ${before.pitch}, roll ${before.roll})`);
      const n0 = before.samples;

      // Headless SwiftShader renders slowly and the 60 Hz pump runs on the main thread, so expect fewer events.
      // Turn left (counter-clockwise from above) about the vertical for SECONDS.
      await read("gyroscope", xyz(pose.up, RATE));
      const t0 = Date.now();
      await page.waitForTimeout(SECONDS * 1000);
      await read("gyroscope", xyz([0, 0, 0]));
      const held = (Date.now() - t0) / 1000;
      await page.waitForTimeout(600);
      const after = await page.evaluate(() => window.panowalk.state());

      const turned = wrap180(after.yaw - before.yaw);
      const expected = -((RATE * held * 180) / Math.PI); // view yaw is positive to the right
      assert.ok(after.samples - n0 > 15 * SECONDS, `devicemotion kept flowing (${after.samples - n0} samples)`);
      assert.ok(Math.abs(turned - expected) <= 2, `turned ${turned.toFixed(2)}°, expected ${expected.toFixed(2)}° (±2°)`);
      assert.ok(Math.abs(after.pitch) < 2 && Math.abs(after.roll) < 2, `still level after the turn (pitch ${after.pitch}, roll ${after.roll})`);
      await page.close();
    });
  }
});
