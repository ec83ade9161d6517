// Where the app gets its tour: fetch a tour.json (same origin only) and parse it. Parsing and the
// switching decision belong to web/src/tour.js; this file is the one place that points at it.

import * as tourLogic from "./tour-fallback.js";

export const { parseTour, TourNavigator } = tourLogic;

/** Resolves { tour, errors: [string], base: URL, raw: the JSON } or throws an Error with a readable message. */
export async function loadTour(url) {
  const abs = new URL(url, location.href);
  if (abs.origin !== location.origin) throw new Error(`Tour ${url} is on another origin; only same-origin tours are loaded.`);
  let res;
  try {
    res = await fetch(abs);
  } catch (e) {
    throw new Error(`Could not fetch the tour ${abs.pathname} (${e.message}).`);
  }
  if (!res.ok) throw new Error(`The tour ${abs.pathname} could not be loaded: HTTP ${res.status}.`);
  let json;
  try {
    json = await res.json();
  } catch (e) {
    throw new Error(`The tour ${abs.pathname} is not valid JSON (${e.message}).`);
  }
  const { tour, errors } = parseTour(json, abs.pathname);
  if (!tour) throw new Error(`The tour ${abs.pathname} is not usable: ${errors.join("; ")}`);
  return { tour, errors, base: abs, raw: json };
}

/** Absolute URL of a scene's image (relative to the tour file). */
export function imageUrl(scene, base) {
  return new URL(scene.image, base).href;
}
