// Loading and errors as a person on a slow network meets them: the progress bar is on screen from
// the first paint, the scene's preview is shown before its full image (which the server holds back
// until the test lets it go, so "before" is a fact, not a timing), imageLarge only where the GPU
// takes it; an unusable tour shows the error card instead of the Start panel, with Retry; offline
// says so and opens the tour once the network is back.

import test from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import sharp from "sharp";
import { compareWithPanorama, heldResponse, imageStats, openApp, ROOT, skipReason, waitState } from "./harness.js";

const skip = skipReason() ?? false;
const LOAD = 120_000;
const SOUTH = readFileSync(join(ROOT, "public/panoramas/south.jpg"));
const NORTH = readFileSync(join(ROOT, "public/panoramas/north.jpg"));

const tour = (extra = {}) =>
  JSON.stringify({
    version: 1,
    title: "Slow tour",
    start: "a",
    scenes: [
      {
        id: "a",
        title: "Plaza",
        image: "a.jpg",
        preview: "a.preview.jpg",
        imageLarge: "a.large.jpg",
        links: [{ to: "b", bearing: 0 }],
        ...extra,
      },
      { id: "b", title: "North", image: "b.jpg", links: [{ to: "a", bearing: 180 }] },
    ],
  });

test("loading and errors", { skip, timeout: 600_000 }, async (t) => {
  const preview = await sharp(SOUTH).resize(512, 256).jpeg({ quality: 60 }).toBuffer();
  let held = heldResponse(SOUTH, "image/jpeg", 4);
  let heldTour = heldResponse(Buffer.from(tour()), "application/json");
  let brokenTourBody = "{ version: 1, oops";
  const { server, context } = await openApp(t, {
    serveOptions: {
      files: { "/slow/a.preview.jpg": preview, "/slow/a.large.jpg": SOUTH, "/slow/b.jpg": NORTH },
      handlers: {
        "/slow/tour.json": (req, res) => heldTour.handler(req, res),
        "/slow/a.jpg": (req, res) => held.handler(req, res),
        "/t/fixable.json": (req, res) => {
          res.writeHead(brokenTourBody ? 500 : 200, {
            "Content-Type": "application/json",
            "Cache-Control": "no-store",
          });
          res.end(brokenTourBody ?? tour());
        },
        "/t/never.json": (req, res) => res.writeHead(200, { "Content-Type": "application/json" }).end(tour()),
        "/t/a.jpg": (req, res) => res.writeHead(200, { "Content-Type": "image/jpeg" }).end(SOUTH),
        "/t/a.preview.jpg": (req, res) => res.writeHead(200, { "Content-Type": "image/jpeg" }).end(preview),
        "/t/a.large.jpg": (req, res) => res.writeHead(200, { "Content-Type": "image/jpeg" }).end(SOUTH),
      },
    },
  });

  await t.test("progress from the first paint, the preview first, then the full image, then imageLarge", async (st) => {
    const page = await context.newPage();
    const requests = [];
    page.on("request", (r) => requests.push(new URL(r.url()).pathname));
    await page.goto(`${server.url}/?tour=/slow/tour.json`, { waitUntil: "domcontentloaded" });
    // In index.html, not hidden: painted with the page itself, before any script or download.
    assert.ok(await page.isVisible("#loading .loading-bar"), "the progress bar is in the first paint");
    const paint = await page.evaluate(
      () => performance.getEntriesByName("first-contentful-paint")[0]?.startTime ?? null,
    );
    st.diagnostic(`first contentful paint (with the bar) at ${paint?.toFixed(0)} ms after navigation`);
    await heldTour.requested;
    const waitingForTour = await waitState(page, (s) => s.loading.phase === "tour", null, LOAD);
    assert.equal(waitingForTour.loading.visible, true);
    assert.equal(waitingForTour.scene, null);
    heldTour.release();

    // The full image is held: the preview is what is shown, the bar says how far the image is.
    await held.requested;
    // The quality is set when the preview decodes, the loading phase at the next frame.
    const isPreview = (s) => s.image?.quality === "preview" && s.loading.phase === "full" && s.frames > 3;
    const pv = await waitState(page, isPreview, null, LOAD);
    assert.equal(pv.scene, "a");
    assert.equal(pv.loading.visible, true);
    assert.match(pv.loading.text, /^Loading the full image · 0 %/);
    await page.click("#drag-only");
    const shot = await page.screenshot();
    const stats = await imageStats(page, shot);
    assert.ok(stats.std > 20 && stats.luma > 30, "the preview is drawn");
    const rows = await compareWithPanorama(page, shot, "/slow/a.preview.jpg", {
      points: [
        { yaw: 0, pitch: 10 },
        { yaw: -20, pitch: 20 },
      ],
    });
    for (const r of rows)
      assert.ok(r.diff < 40, `preview on screen at ${r.yaw}°/${r.pitch}°: ${r.screen} vs ${r.image}`);

    held.release();
    held.release();
    const half = await waitState(page, (s) => s.loading.detail?.progress >= 0.5, null, LOAD);
    assert.equal(half.image.quality, "preview", "still the preview while the image loads");
    assert.ok(Number(await page.getAttribute("#loading", "aria-valuenow")) >= 50, "the bar shows the progress");
    held.release();
    held.release();
    const full = await waitState(page, (s) => s.image.quality !== "preview", null, LOAD);
    assert.equal(full.scene, "a");
    const maxTexture = full.maxTextureSize;
    const memory = await page.evaluate(() => navigator.deviceMemory ?? 8);
    if (maxTexture >= 8192 && memory >= 4) {
      const large = await waitState(page, (s) => s.image.quality === "large" && !s.loading.visible, null, LOAD);
      assert.deepEqual(large.image.shown.map((x) => x.variant), ["preview", "image", "large"]);
    } else {
      st.diagnostic(`maxTextureSize ${maxTexture}, deviceMemory ${memory}: imageLarge not expected`);
    }
    const settled = await waitState(page, (s) => !s.loading.visible, null, LOAD);
    assert.equal(settled.error, null);
    assert.equal(await page.isVisible("#loading"), false, "the bar goes when everything is there");
    assert.ok(requests.indexOf("/slow/a.preview.jpg") >= 0);
    await page.close();
  });

  await t.test("a GPU that takes 4096 px only never downloads imageLarge", async () => {
    held = heldResponse(SOUTH, "image/jpeg");
    held.release();
    heldTour = heldResponse(Buffer.from(tour()), "application/json");
    heldTour.release();
    const page = await context.newPage();
    const requests = [];
    page.on("request", (r) => requests.push(new URL(r.url()).pathname));
    await page.goto(`${server.url}/?tour=/slow/tour.json&maxTexture=4096`);
    const s = await waitState(
      page,
      (s) => s.image?.quality === "image" && !s.loading.visible && s.frames > 5,
      null,
      LOAD,
    );
    assert.equal(s.scene, "a");
    // The neighbour's image is loaded too (for the walk); the large one never.
    await waitState(page, () => requests.includes("/slow/b.jpg"), null, LOAD);
    assert.equal(
      requests.includes("/slow/a.large.jpg"),
      false,
      `requests: ${requests.filter((r) => r.startsWith("/slow/")).join(", ")}`,
    );
    await page.close();
  });

  await t.test(
    "an unusable tour: the error card instead of the Start panel; Retry opens it once it works",
    async () => {
      const page = await context.newPage();
      await page.goto(`${server.url}/?tour=/t/fixable.json`);
      const s = await waitState(page, (s) => s.errorCard, null, LOAD);
      assert.match(s.errorCard, /could not be loaded: HTTP 500/);
      assert.equal(s.startPanel, false);
      assert.equal(await page.isVisible("#start"), false, "no Start panel over the error");
      assert.equal(await page.isVisible("#start-button"), false);
      assert.match(await page.textContent("#error-card"), /HTTP 500/);
      assert.doesNotMatch((await page.textContent("#messages")) ?? "", /Ready to work offline/);
      assert.ok(await page.isVisible("#error-card .error-demo"), "the demo tour is offered");
      assert.equal(s.loading.visible, false, "no progress bar under an error");
      brokenTourBody = null; // the server is fixed
      await page.click("#error-card .error-retry");
      const ok = await waitState(page, (s) => s.scene === "a" && !s.errorCard, null, LOAD);
      assert.equal(ok.startPanel, true, "then the Start panel, as usual");
      await page.close();
    },
  );

  await t.test("offline: the card says so, and the tour opens when the network is back", async () => {
    const page = await context.newPage();
    await page.goto(`${server.url}/`);
    await waitState(page, (s) => s.ready && s.scene === "south", null, LOAD);
    await page.evaluate(() => navigator.serviceWorker.ready);
    await context.setOffline(true);
    // The app comes from the service worker; this tour was never visited, so it is not saved.
    await page.goto(`${server.url}/?tour=/t/never.json`);
    const s = await waitState(page, (s) => s.errorCard, null, LOAD);
    assert.equal(s.offline, true);
    assert.ok(await page.isVisible("#error-card .error-offline"), "the card says offline");
    assert.ok(await page.isVisible("#offline"), "offline in the header");
    assert.equal(s.startPanel, false);
    await context.setOffline(false);
    const back = await waitState(page, (s) => s.scene === "a" && !s.errorCard, null, LOAD);
    assert.equal(back.offline, false);
    assert.equal(await page.isVisible("#offline"), false);
    await page.close();
  });
});
