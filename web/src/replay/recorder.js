// Records the session as a DeviceMotion log (LOG_FORMAT.md) in memory and offers it as a file
// download. Nothing is sent anywhere.

import { formatEvent, header } from "../log.js";

const r1 = (v) => (typeof v === "number" && Number.isFinite(v) ? v : null);
const xyz = (a) => (a ? { x: r1(a.x), y: r1(a.y), z: r1(a.z) } : null);

export class Recorder {
  constructor(fields) {
    this.lines = [formatEvent(header(fields))];
    this.count = 0;
    this.t0 = null;
    this.tLast = null;
  }

  push(ev) {
    this.t0 ??= ev.t;
    this.tLast = ev.t;
    this.lines.push(formatEvent(ev));
    this.count++;
  }

  // DeviceMotionEvent members are platform objects: JSON.stringify would see {} (copy the fields).
  motion(t, ev) {
    const r = ev.rotationRate;
    this.push({
      type: "motion",
      t,
      interval: r1(ev.interval),
      rotationRate: r ? { alpha: r1(r.alpha), beta: r1(r.beta), gamma: r1(r.gamma) } : null,
      accelerationIncludingGravity: xyz(ev.accelerationIncludingGravity),
      acceleration: xyz(ev.acceleration),
    });
  }

  orientation(t, q, absolute) {
    this.push({ type: "os_orientation", t, q: [q[0], q[1], q[2], q[3]], absolute });
  }

  screen(t, angle) {
    this.push({ type: "screen", t, angle });
  }

  seconds() {
    return this.t0 === null ? 0 : this.tLast - this.t0;
  }

  /** A Blob of the whole log. */
  blob() {
    return new Blob(this.lines, { type: "application/jsonl" });
  }
}

/** Offers a blob as a file download (an object URL, revoked afterwards). */
export function download(blob, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}
