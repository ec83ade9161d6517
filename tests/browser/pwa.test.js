// Installable PWA: Chrome's own installability check passes, the manifest and iOS icon are there,
// and deploying a new version shows the update prompt, whose Reload activates it.

import test from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { buildOnce, DIST, launch, serve, skipReason, waitState } from "./harness.js";

const skip = skipReason() ?? false;
const LOAD = 60_000;

test("PWA", { skip, timeout: 300_000 }, async (t) => {
  buildOnce();
  const files = {}; // filled later to "deploy" a new service worker
  const server = await serve({ files });
  const context = await launch(); // persistent profile: not "in-incognito" (PLATFORM.md §5.1)
  t.after(async () => {
    await context.close();
    await server.close();
  });
  const page = await context.newPage();
  await page.goto(`${server.url}/`);
  await waitState(page, (s) => s.ready && s.scene === "south", null, LOAD);

  await t.test("Chrome finds it installable; manifest and iOS tags are complete", async () => {
    const cdp = await context.newCDPSession(page);
    const { installabilityErrors } = await cdp.send("Page.getInstallabilityErrors");
    assert.deepEqual(installabilityErrors, []);
    const href = await page.getAttribute('link[rel="manifest"]', "href");
    const manifest = await (await fetch(new URL(href, `${server.url}/`))).json();
    assert.equal(manifest.display, "standalone");
    assert.ok(manifest.name && manifest.short_name && manifest.start_url && manifest.theme_color);
    assert.ok(manifest.icons.some((i) => i.purpose === "maskable" && i.sizes === "512x512"));
    for (const i of manifest.icons) {
      const res = await fetch(new URL(i.src, `${server.url}/`));
      assert.equal(res.status, 200, i.src);
      const png = Buffer.from(await res.arrayBuffer());
      assert.equal(`${png.readUInt32BE(16)}x${png.readUInt32BE(20)}`, i.sizes, `${i.src} is as large as declared`);
    }
    const apple = await page.getAttribute('link[rel="apple-touch-icon"]', "href");
    const png = Buffer.from(await (await fetch(new URL(apple, `${server.url}/`))).arrayBuffer());
    assert.equal(png.readUInt32BE(16), 180);
    assert.equal(await page.getAttribute('meta[name="apple-mobile-web-app-capable"]', "content"), "yes");
    assert.ok(await page.getAttribute('meta[name="apple-mobile-web-app-status-bar-style"]', "content"));
  });

  await t.test("a new deployment shows the update prompt; Reload switches to it", async (st) => {
    const t0 = Date.now();
    const mark = (what) => st.diagnostic(`${what} at ${Date.now() - t0} ms`);
    await page.evaluate(() => navigator.serviceWorker.ready);
    await page.reload(); // now controlled by the first worker
    await waitState(page, (s) => s.ready, null, LOAD);
    const first = await page.evaluate(() => navigator.serviceWorker.controller?.scriptURL);
    assert.ok(first, "controlled by the service worker");
    mark("controlled");
    files["/sw.js"] = readFileSync(join(DIST, "sw.js"), "utf8") + "\n// a new deployment\n";
    // Headless Chromium under Playwright takes about 60 s before it fetches the new script (seen
    // both with registration.update() and with a navigation); the app does nothing in between.
    await page.evaluate(async () => (await navigator.serviceWorker.getRegistration()).update());
    mark("update() done");
    await page.waitForSelector("text=A new version of PanoWalk is available.", { timeout: 2 * LOAD });
    mark("prompt shown");
    const changed = page.waitForEvent("load", { timeout: LOAD });
    await page.click('#messages button:has-text("Reload")');
    await changed;
    mark("reloaded");
    await waitState(page, (s) => s.ready && s.scene === "south", null, LOAD);
    const active = await page.evaluate(async () => {
      const r = await navigator.serviceWorker.getRegistration();
      return { waiting: !!r.waiting, controller: !!navigator.serviceWorker.controller };
    });
    assert.deepEqual(active, { waiting: false, controller: true }, "the new worker took over");
    assert.equal(await page.locator("text=A new version of PanoWalk is available.").count(), 0);
  });
});
