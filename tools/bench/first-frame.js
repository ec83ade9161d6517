// Time to the first panorama frame in headless Chromium: the built app (dist/, served by the
// browser tests' harness) opening a one-scene tour with a real 4096×2048 JPEG. Measured in the page
// as performance.now() (from navigation start) at the first animation frame rendered after the
// app reports the scene shown and no cross-fade running. A fresh profile per run: nothing cached.

import { existsSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { buildOnce, launch, REAL_PANORAMAS, serve, skipReason } from "../../tests/browser/harness.js";

export const IMAGE = "alma.jpg";

/** {ms: [per run], image, note} or {skipped: reason}. */
export async function firstFrame({ runs = 3 } = {}) {
  const skip = skipReason() ?? (existsSync(join(REAL_PANORAMAS, IMAGE)) ? null : `${join(REAL_PANORAMAS, IMAGE)} is missing`);
  if (skip) return { skipped: skip };
  buildOnce();
  const tour = { version: 1, title: "Bench", start: "p", scenes: [{ id: "p", title: "Bench", image: IMAGE, links: [] }] };
  const server = await serve({ mounts: { "/real/": REAL_PANORAMAS }, files: { "/real/bench-tour.json": JSON.stringify(tour) } });
  const ms = [];
  const size = readFileSync(join(REAL_PANORAMAS, IMAGE)).length;
  try {
    for (let r = 0; r < runs; r++) {
      const context = await launch();
      try {
        const page = await context.newPage();
        await page.goto(`${server.url}/?tour=/real/bench-tour.json`, { waitUntil: "commit" });
        const t = await page.evaluate(
          () =>
            new Promise((resolve, reject) => {
              let shownAt = null;
              const end = performance.now() + 60_000;
              const check = () => {
                const s = window.panowalk?.state?.();
                if (s?.error) return reject(new Error(s.error));
                if (s && shownAt === null && s.scene === "p" && !s.fading) shownAt = s.frames;
                if (shownAt !== null && s.frames > shownAt) return resolve(performance.now());
                if (performance.now() > end) return reject(new Error(`no panorama frame after 60 s: ${JSON.stringify(s)}`));
                requestAnimationFrame(check);
              };
              check();
            }),
        );
        ms.push(t);
      } finally {
        await context.close();
      }
    }
  } finally {
    await server.close();
  }
  return { ms, image: `${IMAGE} (4096×2048, ${(size / 1024).toFixed(0)} KiB)` };
}
