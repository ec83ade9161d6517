// The app icons, drawn in code at build time (no binary files in the repo): a globe with a
// horizon and a walking arrow. PNG encoded with node:zlib. Used by vite.config.js.

import { deflateSync } from "node:zlib";

const CRC = new Uint32Array(256).map((_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
function crc32(buf) {
  let c = 0xffffffff;
  for (const b of buf) c = CRC[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}
function chunk(type, data) {
  const len = Buffer.alloc(4);
  len.writeUInt32BE(data.length);
  const td = Buffer.concat([Buffer.from(type, "ascii"), data]);
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(crc32(td));
  return Buffer.concat([len, td, crc]);
}

/** RGBA pixels (Uint8Array, w*h*4) → PNG bytes. */
export function encodePng(w, h, rgba) {
  const raw = Buffer.alloc((w * 4 + 1) * h);
  for (let y = 0; y < h; y++) {
    raw[y * (w * 4 + 1)] = 0; // filter: none
    Buffer.from(rgba.buffer, rgba.byteOffset + y * w * 4, w * 4).copy(raw, y * (w * 4 + 1) + 1);
  }
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(w, 0);
  ihdr.writeUInt32BE(h, 4);
  ihdr[8] = 8; // bit depth
  ihdr[9] = 6; // RGBA
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    chunk("IHDR", ihdr),
    chunk("IDAT", deflateSync(raw, { level: 9 })),
    chunk("IEND", Buffer.alloc(0)),
  ]);
}

const BG = [11, 37, 48];
const FG = [242, 246, 248];
const ACCENT = [63, 193, 201];

/**
 * Draws the icon at `size` px. `inset` is the fraction of the size the artwork may use (maskable
 * icons keep it inside the 80 % safe zone); `round` gives a transparent outside circle.
 */
export function drawIcon(size, { inset = 0.86, round = false } = {}) {
  const px = new Uint8Array(size * size * 4);
  const c = size / 2;
  const R = (size / 2) * inset * 0.82; // globe radius
  const line = Math.max(1.5, size * 0.028);
  const cov = (d) => Math.max(0, Math.min(1, 0.5 - d)); // signed distance in px → coverage
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const dx = x + 0.5 - c;
      const dy = y + 0.5 - c;
      const r = Math.hypot(dx, dy);
      let col = BG.slice();
      const mix = (rgb, a) => {
        for (let i = 0; i < 3; i++) col[i] = col[i] * (1 - a) + rgb[i] * a;
      };
      // Lower half of the globe lighter: the ground.
      if (r < R && dy > 0) mix([20, 70, 84], cov(r - R));
      mix(FG, cov(Math.abs(r - R) - line / 2)); // outline
      // Horizon (equator seen slightly from above) and one meridian: thin ellipses.
      const eq = Math.abs(Math.hypot(dx / R, dy / (R * 0.32)) - 1) * R * 0.32;
      if (r < R) mix(FG, 0.8 * cov(eq - line * 0.35));
      const mer = Math.abs(Math.hypot(dx / (R * 0.42), dy / R) - 1) * R * 0.42;
      if (r < R) mix(FG, 0.55 * cov(mer - line * 0.3));
      // Walking arrow: a triangle pointing up, on the ground ahead.
      const ax = dx / R;
      const ay = (dy - R * 0.36) / R;
      const inTri = ay < 0.32 && ay > -0.22 && Math.abs(ax) < (ay + 0.22) * 0.55;
      if (inTri) mix(ACCENT, 1);
      let alpha = 255;
      if (round) alpha = Math.round(255 * cov(r - size / 2 + 0.5));
      const o = (y * size + x) * 4;
      px[o] = col[0];
      px[o + 1] = col[1];
      px[o + 2] = col[2];
      px[o + 3] = alpha;
    }
  }
  return encodePng(size, size, px);
}

/** The files: name → PNG bytes. */
export function icons() {
  return {
    "icons/icon-192.png": drawIcon(192),
    "icons/icon-512.png": drawIcon(512),
    "icons/maskable-512.png": drawIcon(512, { inset: 0.66 }),
    "icons/apple-touch-icon.png": drawIcon(180),
  };
}
