// The phone's screen, portrait 390×844 and landscape 844×390: in every state a person meets
// (the Start panel, looking around with ways on out of view, the menu, a replayed walk with its
// messages and its menu, the details, an unusable tour) every button and link is at least 44×44
// CSS px, no control overlaps another, the title, or a message or panel it is not part of, none is
// cut off by the screen's edge, and none cuts its own text short (a select: its longest option).
// With PANOWALK_SHOTS=<dir> each state is also saved as a screenshot.

import test from "node:test";
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import { mkdirSync, mkdtempSync, readFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { clickControl, openApp, ROOT, skipReason, waitState } from "./harness.js";

const skip = skipReason() ?? false;
const LOAD = 90_000;
const SIZES = [
  { name: "portrait", width: 390, height: 844 },
  { name: "landscape", width: 844, height: 390 },
];
const SHOTS = process.env.PANOWALK_SHOTS ?? null;

/** In the page: every control on screen, and the surfaces they must not lie on unless inside them. */
function layoutReport() {
  const CONTROLS =
    "button, a[href], label.file-button, select, input:not([type=file]):not([type=hidden]), [role=button]";
  const SURFACES = ".msg, #walk-status, #minimap, #loading .loading-text, .panel, #menu, #titles, #hud";
  const shown = (el) => {
    const r = el.getBoundingClientRect();
    return (
      r.width > 0 && r.height > 0 && getComputedStyle(el).visibility !== "hidden" && el.closest("[hidden]") === null
    );
  };
  const menu = document.getElementById("menu");
  const menuOpen = !menu.hidden;
  // The menu scrolls when it is taller than the screen: what lies past its fold is checked once
  // scrolled to (the test looks at its top and its end).
  const inMenuView = (el) => {
    if (!menu.contains(el)) return true;
    const r = el.getBoundingClientRect(), m = menu.getBoundingClientRect();
    return r.top >= m.top - 0.5 && r.bottom <= m.bottom + 0.5;
  };
  const describe = (el) => {
    const r = el.getBoundingClientRect();
    const name = el.id ? `#${el.id}` : `${el.tagName.toLowerCase()}.${[...el.classList].join(".")}`;
    const text = (el.getAttribute("aria-label") ?? el.textContent ?? "").trim().replace(/\s+/g, " ").slice(0, 30);
    return {
      name: `${name} "${text}"`,
      left: r.left,
      top: r.top,
      right: r.right,
      bottom: r.bottom,
      width: r.width,
      height: r.height,
    };
  };
  // With the menu open the rest of the view is behind its scrim: only the header and the menu count.
  const controls = [...document.querySelectorAll(CONTROLS)]
    .filter(shown)
    .filter(inMenuView)
    .filter((el) => !menuOpen || el.closest("#menu, #top"));
  const surfaces = [...document.querySelectorAll(SURFACES)].filter(shown);
  const problems = [];
  const overlap = (a, b) =>
    Math.min(a.right, b.right) - Math.max(a.left, b.left) > 0.5 &&
    Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) > 0.5;
  // A select is as wide as its longest option when nothing constrains it: narrower cuts that option.
  const textCut = (el) => {
    if (el.tagName !== "SELECT") return el.scrollWidth > el.clientWidth + 1 || el.scrollHeight > el.clientHeight + 1;
    const free = el.cloneNode(true);
    free.removeAttribute("id");
    free.style.cssText = "position: absolute; visibility: hidden; width: auto; min-width: 0; max-width: none";
    el.after(free);
    const needed = free.getBoundingClientRect().width;
    free.remove();
    return needed > el.getBoundingClientRect().width + 0.5;
  };
  const boxes = controls.map((el) => ({ el, box: describe(el) }));
  for (const { el, box } of boxes) {
    if (box.width < 44 || box.height < 44)
      problems.push(`${box.name} is ${box.width.toFixed(0)}×${box.height.toFixed(0)} px`);
    if (box.left < -0.5 || box.top < -0.5 || box.right > innerWidth + 0.5 || box.bottom > innerHeight + 0.5)
      problems.push(`${box.name} is cut off by the screen's edge`);
    if (textCut(el)) problems.push(`${box.name} cuts its text short`);
    for (const s of surfaces) {
      if (s.contains(el) || el.contains(s)) continue;
      if (menuOpen && !s.closest("#menu, #top")) continue;
      if (overlap(box, describe(s))) problems.push(`${box.name} overlaps ${describe(s).name}`);
    }
  }
  for (let i = 0; i < boxes.length; i++) {
    for (let j = i + 1; j < boxes.length; j++) {
      const a = boxes[i], b = boxes[j];
      if (a.el.contains(b.el) || b.el.contains(a.el)) continue;
      if (overlap(a.box, b.box)) problems.push(`${a.box.name} overlaps ${b.box.name}`);
    }
  }
  return { controls: boxes.map((b) => b.box.name), problems };
}

async function check(page, size, state) {
  const report = await page.evaluate(layoutReport);
  if (SHOTS) {
    mkdirSync(SHOTS, { recursive: true });
    await page.screenshot({ path: join(SHOTS, `${size.name}-${state}.png`) });
  }
  assert.ok(report.controls.length > 0, `${size.name}, ${state}: no controls found`);
  assert.deepEqual(
    report.problems,
    [],
    `${size.name}, ${state}: ${report.controls.length} controls (${report.controls.join(", ")})`,
  );
  return report;
}

/** Turns the view (arrow keys: 5° each) until it faces `bearing`. */
async function face(page, bearing) {
  const s = await page.evaluate(() => window.panowalk.state());
  const turn = ((((bearing - s.viewBearing) % 360) + 540) % 360) - 180;
  const key = turn > 0 ? "ArrowRight" : "ArrowLeft";
  for (let i = 0; i < Math.round(Math.abs(turn) / 5); i++) await page.keyboard.press(key);
  return waitState(page, (s, b) => Math.abs(((((s.viewBearing - b) % 360) + 540) % 360) - 180) < 3, bearing, LOAD);
}

test(
  "phone layout: 44 px targets, nothing overlapping, in portrait and landscape",
  { skip, timeout: 900_000 },
  async (t) => {
    const out = join(mkdtempSync(join(tmpdir(), "panowalk-layout-")), "walk.jsonl");
    const args = ["simulate", "walk", "--path", "N 1 steps, SE 6 steps", "--out", out];
    const sim = spawnSync(process.execPath, [join(ROOT, "tools/panowalk.js"), ...args]);
    assert.equal(sim.status, 0, String(sim.stderr));
    const { server, context } = await openApp(t, {
      serveOptions: { files: { "/logs/walk.jsonl": readFileSync(out), "/t/broken.json": "{ not json" } },
      launchOptions: { viewport: null, hasTouch: true },
    });
    for (const size of SIZES) {
      await t.test(size.name, async () => {
        const page = await context.newPage();
        await page.setViewportSize({ width: size.width, height: size.height });
        await page.goto(`${server.url}/`);
        await waitState(page, (s) => s.ready && s.scene === "south" && s.frames > 3, null, LOAD);
        await check(page, size, "start");

        await page.click("#drag-only");
        const ahead = await waitState(page, (s) => !s.startPanel && s.frames > 5, null, LOAD);
        assert.ok(
          ahead.edgeLinks.length > 0 || size.name === "landscape",
          "portrait: the links at ±45° are out of view",
        );
        await check(page, size, "view");

        // Facing away from every link: all of them at the edges (the nearest two per side).
        const behind = await face(page, 180);
        await waitState(page, (s) => s.edgeLinks.length >= 2, null, LOAD);
        assert.ok(behind.viewBearing > 170 && behind.viewBearing < 190);
        await check(page, size, "facing-away");

        await clickControl(page, "#hud-toggle");
        await waitState(page, (s) => !s.menuOpen, null, LOAD);
        await check(page, size, "details");
        await clickControl(page, "#hud-toggle");

        await page.click("#menu-button");
        await waitState(page, (s) => s.menuOpen, null, LOAD);
        await check(page, size, "menu");
        await page.click("#menu .menu-close");
        await waitState(page, (s) => !s.menuOpen, null, LOAD);
        await page.close();

        // A replayed walk towards no link: its messages, the walking line, the hint.
        const walk = await context.newPage();
        await walk.setViewportSize({ width: size.width, height: size.height });
        await walk.goto(`${server.url}/?replay=/logs/walk.jsonl`);
        await waitState(walk, (s) => s.walking?.kind === "nowhere" && s.walking.visible, null, LOAD);
        await check(walk, size, "walking");
        // Its menu: the replay's own items too (Follow the recording, Recording held).
        await waitState(walk, (s) => s.screenGuess?.angle != null, null, LOAD);
        await walk.click("#menu-button");
        await waitState(walk, (s) => s.menuOpen, null, LOAD);
        const menu = await check(walk, size, "replay-menu");
        assert.ok(menu.controls.some((c) => c.startsWith("#replay-screen ")), "the menu offers Recording held");
        await walk.evaluate(() => document.getElementById("menu").scrollTo(0, 1e6)); // its end, if it scrolls
        await check(walk, size, "replay-menu-end");
        await walk.close();

        const broken = await context.newPage();
        await broken.setViewportSize({ width: size.width, height: size.height });
        await broken.goto(`${server.url}/?tour=/t/broken.json`);
        await waitState(broken, (s) => s.errorCard, null, LOAD);
        await check(broken, size, "error");
        await broken.close();
      });
    }
  },
);
