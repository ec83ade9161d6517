// The recorder never loses a recording: it keeps it in IndexedDB as it goes, so a reload (or a
// crash, or a killed tab) leaves it to be offered on the next visit, and the file reads back equal.

import test from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { LogReader } from "../../web/src/log.js";
import { motionSensors, openApp, skipReason, waitState } from "./harness.js";

const skip = skipReason();
const xyz = ([x, y, z]) => ({ xyz: { x, y, z } });

test("record, reload without stopping, recover, download: the same log", { skip: skip ?? false, timeout: 120_000 }, async (t) => {
  const { server, context } = await openApp(t, { launchOptions: { acceptDownloads: true } });
  const page = await context.newPage();
  const { enable: sensors, read } = await motionSensors(context, page);
  await sensors(true);
  await read("accelerometer", xyz([0, 9.8, 0]));
  await read("linear-acceleration", xyz([0, 0, 0]));
  await read("gyroscope", xyz([0.1, 0, 0]));
  await page.goto(`${server.url}/`);
  await waitState(page, (s) => s.ready, null, 60_000);
  await page.click("#start-button");
  await waitState(page, (s) => s.source === "live" && s.initialized, null, 30_000);
  await page.click("#record");
  await waitState(page, (s) => s.recordingProgress?.lines > 120, null, 40_000);

  // The events stop (so the log stops growing); wait until the store holds every line.
  await sensors(false);
  let last = null;
  await waitState(page, (s) => {
    const p = s.recordingProgress;
    const settled = last && p.lines === last.lines && p.stored === p.lines;
    last = p;
    return settled;
  }, null, 20_000);
  const recorded = await page.evaluate(() => window.panowalk.recordingText());

  // A reload while recording: the recording is offered back.
  await page.reload();
  await waitState(page, (s) => s.ready, null, 60_000);
  await page.waitForSelector("#messages button:has-text('Download')", { timeout: 10_000 });
  assert.match(await page.textContent("#messages"), /was not saved as a file/);
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#messages button:has-text('Download')")]);
  const text = await readFile(await download.path(), "utf8");
  assert.equal(text, recorded, "the recovered file is the recording, line for line");
  const reader = new LogReader("recovered");
  const events = text.trimEnd().split("\n").map((l) => reader.line(l));
  assert.equal(events[0].type, "header");
  assert.ok(events.filter((e) => e?.type === "motion").length > 100, "motion lines");

  // Downloaded once, it is gone from the store (the offer closes when it is): the next visit offers nothing.
  await page.waitForSelector("#messages button:has-text('Download')", { state: "detached", timeout: 10_000 });
  await page.reload();
  await waitState(page, (s) => s.ready, null, 60_000);
  await page.waitForTimeout(1000);
  assert.doesNotMatch((await page.textContent("#messages")) ?? "", /was not saved as a file/);
});
