// Stand-in for web/src/tour.js until it lands: the same two exports, minimal rules.
// parseTour(json, name) → { tour, errors }; TourNavigator decides switches from steps.

const num = (v, d) => (typeof v === "number" && Number.isFinite(v) ? v : d);

export function parseTour(json, name = "tour.json") {
  const errors = [];
  if (!json || typeof json !== "object" || !Array.isArray(json.scenes)) return { tour: null, errors: [`${name}: no "scenes" array`] };
  const scenes = [];
  for (const [i, s] of json.scenes.entries()) {
    if (!s || typeof s.id !== "string" || typeof s.image !== "string") {
      errors.push(`${name}: scene ${i} needs a string "id" and "image"`);
      continue;
    }
    scenes.push({
      id: s.id,
      title: typeof s.title === "string" ? s.title : s.id,
      image: s.image,
      northOffset: num(s.northOffset, 0),
      startBearing: num(s.startBearing, 0),
      links: (Array.isArray(s.links) ? s.links : [])
        .filter((l) => l && typeof l.to === "string" && Number.isFinite(l.bearing))
        .map((l) => ({ to: l.to, bearing: l.bearing, distance: num(l.distance, 5) })),
    });
  }
  const ids = new Set(scenes.map((s) => s.id));
  for (const s of scenes) {
    for (const l of s.links) if (!ids.has(l.to)) errors.push(`${name}: scene ${s.id} links to unknown scene ${l.to}`);
    s.links = s.links.filter((l) => ids.has(l.to));
  }
  if (scenes.length === 0) return { tour: null, errors: [...errors, `${name}: no usable scene`] };
  const start = ids.has(json.start) ? json.start : scenes[0].id;
  const tour = { title: typeof json.title === "string" ? json.title : "", start, scenes, byId: new Map(scenes.map((s) => [s.id, s])) };
  return { tour, errors };
}

const STEPS = 3; // steps towards a link before switching
const CONE = 40; // degrees either side of the link's bearing

/** Switches after STEPS consecutive steps whose bearing (tour frame) is within CONE of a link. */
export class TourNavigator {
  constructor(tour) {
    this.tour = tour;
    this.scene = tour.byId.get(tour.start);
    this.count = 0;
    this.towards = null;
  }

  /** step: { t, bearing } with bearing in tour degrees; returns the new scene id or null. */
  step({ bearing }) {
    if (!Number.isFinite(bearing)) return null;
    let best = null;
    let bestDiff = CONE;
    for (const l of this.scene.links) {
      const d = Math.abs(((bearing - l.bearing + 540) % 360) - 180);
      if (d <= bestDiff) {
        best = l;
        bestDiff = d;
      }
    }
    if (!best || best.to !== this.towards) this.count = 0;
    this.towards = best?.to ?? null;
    if (best && ++this.count >= STEPS) return this.goTo(best.to);
    return null;
  }

  goTo(id) {
    this.scene = this.tour.byId.get(id);
    this.count = 0;
    this.towards = null;
    return id;
  }
}
