// Seeded pseudo-random numbers: xoshiro128** seeded through splitmix32, one independent stream per
// concern (motion, timing, gyro noise, ...) so that changing one part of a simulation leaves the
// others' numbers unchanged (an iOS and an Android log of the same seed see the same noise).

/** 32-bit FNV-1a hash of a string: turns a stream name into a seed offset. */
function hash32(text) {
  let h = 0x811c9dc5;
  for (let i = 0; i < text.length; i++) {
    h ^= text.charCodeAt(i);
    h = Math.imul(h, 0x01000193);
  }
  return h >>> 0;
}

function splitmix32(state) {
  let s = state >>> 0;
  return () => {
    s = (s + 0x9e3779b9) >>> 0;
    let z = s;
    z = Math.imul(z ^ (z >>> 16), 0x85ebca6b);
    z = Math.imul(z ^ (z >>> 13), 0xc2b2ae35);
    return (z ^ (z >>> 16)) >>> 0;
  };
}

const rotl = (x, k) => (x << k) | (x >>> (32 - k));

/** A random stream for (`seed`, `stream`): uniform(), normal(), range(a, b), int(a, b), pick(list). */
export function createRng(seed, stream = "") {
  if (!Number.isSafeInteger(seed)) throw new Error(`seed must be an integer (got ${seed})`);
  // Fold the high bits in so that seeds differing above 2^32 still differ.
  const init = splitmix32((seed >>> 0) ^ hash32(stream) ^ Math.floor(seed / 2 ** 32));
  let a = init();
  let b = init();
  let c = init();
  let d = init();
  if ((a | b | c | d) === 0) a = 1;
  const next = () => {
    const r = Math.imul(rotl(Math.imul(b, 5), 7), 9) >>> 0;
    const t = b << 9;
    c ^= a;
    d ^= b;
    b ^= c;
    a ^= d;
    c ^= t;
    d = rotl(d, 11);
    return r;
  };
  let spare = null;
  const uniform = () => (next() * 2 ** 21 + (next() >>> 11)) / 2 ** 53; // 53 random bits, [0, 1)
  return {
    uniform,
    /** Standard normal (Box–Muller, the second value kept for the next call). */
    normal() {
      if (spare !== null) {
        const s = spare;
        spare = null;
        return s;
      }
      const u = 1 - uniform(); // (0, 1]: log is finite
      const v = uniform();
      const r = Math.sqrt(-2 * Math.log(u));
      spare = r * Math.sin(2 * Math.PI * v);
      return r * Math.cos(2 * Math.PI * v);
    },
    range: (lo, hi) => lo + (hi - lo) * uniform(),
    /** Integer in [lo, hi], both included. */
    int: (lo, hi) => lo + Math.floor(uniform() * (hi - lo + 1)),
    pick: (list) => list[Math.floor(uniform() * list.length)],
  };
}
