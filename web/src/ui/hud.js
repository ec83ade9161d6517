// The heads-up display ("Details" in the menu): where the view points in the tour, steps and how
// many more a switch needs, attitude, bias, rest, sample rate, the screen and the wake lock.
// Redrawn a few times a second (text is built then, not every frame).

import { RAD_TO_DEG } from "../util/angles.js";
import { bearing, degrees, fixed } from "./format.js";

const INTERVAL_MS = 250;
const ROWS = [
  ...["motion", "scene", "bearing", "pitch", "roll", "steps", "to switch"],
  ...["bias", "rest", "rate", "fov", "screen", "screen lock"],
];
const SOURCE_WORDS = { live: "phone sensors", replay: "recording", drag: "drag" };

export class Hud {
  constructor(el) {
    this.el = el;
    this.visible = false;
    this.lastMs = 0;
    this.rows = new Map();
    for (const key of ROWS) {
      const dt = document.createElement("dt");
      dt.textContent = key;
      const dd = document.createElement("dd");
      el.append(dt, dd);
      this.rows.set(key, dd);
    }
  }

  toggle(on = !this.visible) {
    this.visible = on;
    this.el.hidden = !on;
  }

  /** snapshot: returns the app state (app/snapshot.js); called only when the HUD redraws. */
  update(nowMs, snapshot) {
    if (!this.visible || nowMs - this.lastMs < INTERVAL_MS) return;
    this.lastMs = nowMs;
    const s = snapshot();
    const set = (k, v) => {
      const dd = this.rows.get(k);
      if (dd.textContent !== v) dd.textContent = v;
    };
    set("motion", SOURCE_WORDS[s.source] ?? s.source);
    set("scene", s.scene ?? "–");
    set("bearing", s.viewBearing === null ? "–" : bearing(s.viewBearing));
    set("pitch", degrees(s.pitch));
    set("roll", degrees(s.roll));
    set("steps", `${s.steps}  ${Number.isFinite(s.cadence) ? s.cadence.toFixed(0) + " /min" : ""}`);
    set("to switch", s.stepsNeeded === null ? "–" : `${s.stepsNeeded} more`);
    set("bias", s.bias.map((b) => fixed(b * RAD_TO_DEG, 3)).join(" ") + " °/s");
    set("rest", s.rest ? "at rest" : "moving");
    set("rate", `${s.sampleRate.toFixed(1)} Hz`);
    set("fov", `${s.fov.toFixed(0)}°`);
    set("screen", `${s.screenAngle}°`);
    set("screen lock", s.wakeLock);
  }
}
