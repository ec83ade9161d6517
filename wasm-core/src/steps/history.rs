//! Short memories of the detector: the band-limited signal of the last seconds (for its
//! periodicity and the peaks it held), how the attitude turned over the last second, and small
//! fixed rings of recent values.

use super::peaks::vertex;
use super::{MAX_TURN_RATE_RAD_S, TURN_TAU_S};
use nalgebra::{UnitQuaternion, Vector3};

/// The last `len` values of a signal on the grid, the newest at `t_last`. A ring written twice
/// (at i and i + len), so that any stretch of it is one slice.
#[derive(Clone, Debug)]
pub(super) struct History {
    y: Vec<f64>,
    len: usize,
    next: usize,
    filled: usize,
    t_last: f64,
}

impl History {
    pub(super) fn new(len: usize) -> Self {
        let len = len.max(1);
        History { y: vec![0.0; 2 * len], len, next: 0, filled: 0, t_last: 0.0 }
    }

    pub(super) fn push(&mut self, t: f64, y: f64) {
        self.y[self.next] = y;
        self.y[self.next + self.len] = y;
        self.next += 1;
        if self.next == self.len {
            self.next = 0;
        }
        if self.filled < self.len {
            self.filled += 1;
        }
        self.t_last = t;
    }

    /// The values from `first` to `last` (≥ `last`, < the length) grid steps before the newest,
    /// oldest first.
    fn stretch(&self, first: usize, last: usize) -> &[f64] {
        let newest = self.next + self.len - 1;
        &self.y[newest - first..=newest - last]
    }

    /// The value `k` (< the length) grid steps before the newest.
    fn back(&self, k: usize) -> f64 {
        self.y[self.next + self.len - 1 - k]
    }

    /// The largest local maximum kept with its vertex in [t0, t1] (grid step `h`): (time, height).
    pub(super) fn largest_peak(&self, t0: f64, t1: f64, h: f64) -> Option<(f64, f64)> {
        let k = |t: f64| ((self.t_last - t) / h).round();
        let last = k(t1).max(1.0);
        let first = k(t0).min(self.filled as f64 - 2.0);
        if !(first >= last) {
            return None;
        }
        let mut best: Option<(f64, f64)> = None;
        for i in last as usize..=first as usize {
            let (y0, y1, y2) = (self.back(i + 1), self.back(i), self.back(i - 1));
            if y1 > y0 && y1 >= y2 {
                let (d, top) = vertex(y0, y1, y2);
                let t = self.t_last - (i as f64 - d) * h;
                if (t0..=t1).contains(&t) && best.is_none_or(|(_, b)| top > b) {
                    best = Some((t, top));
                }
            }
        }
        best
    }

    /// Normalized correlation of the signal over [t0, t1] (the part still kept, grid step `h`)
    /// with the signal `lag` s earlier; `None` when less than `min_span` s of it is kept (or no
    /// lag), 0 when flat.
    pub(super) fn correlation(&self, t0: f64, t1: f64, lag: f64, min_span: f64, h: f64) -> Option<f64> {
        let k = |t: f64| ((self.t_last - t) / h).round();
        let shift = (lag / h).round();
        let last = k(t1).max(0.0);
        let first = k(t0).min(self.filled as f64 - shift - 1.0);
        if !(shift >= 1.0 && first >= last + (min_span / h).round().max(1.0)) {
            return None;
        }
        let (first, last, shift) = (first as usize, last as usize, shift as usize);
        let (mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
        // Newest first, as the sums always ran.
        let (xs, ys) = (self.stretch(first, last), self.stretch(first + shift, last + shift));
        for (&x, &y) in xs.iter().rev().zip(ys.iter().rev()) {
            sx += x;
            sy += y;
            sxx += x * x;
            syy += y * y;
            sxy += x * y;
        }
        let n = (first - last + 1) as f64;
        let (vx, vy) = (sxx - sx * sx / n, syy - sy * sy / n);
        Some(if vx * vy > 1e-12 { (sxy - sx * sy / n) / (vx * vy).sqrt() } else { 0.0 })
    }
}

/// How the phone turned over the last `TURN_TAU_S` against the band-limited |a| (see
/// `turn_ratio`): exponential averages of the world-frame rotation rate (the attitude's change
/// per grid step), of its square, and of the band-limited |a| squared.
#[derive(Clone, Copy, Debug)]
pub(super) struct Rotation {
    /// 2 / the grid step, 1/s (the rate per unit of a rotation's vector part), and the averages'
    /// gain per grid step.
    two_over_h: f64,
    alpha: f64,
    /// The attitude at the last grid step.
    last_q: Option<UnitQuaternion<f64>>,
    rate_mean: Vector3<f64>,
    rate_sq: f64,
    signal_sq: f64,
}

impl Rotation {
    /// For a grid step of `h` s.
    pub(super) fn new(h: f64) -> Self {
        Rotation {
            two_over_h: 2.0 / h,
            alpha: 1.0 - (-h / TURN_TAU_S).exp(),
            last_q: None,
            rate_mean: Vector3::zeros(),
            rate_sq: 0.0,
            signal_sq: 0.0,
        }
    }

    /// One grid step: the attitude `q` (device → world) and the band-limited |a| `y`, m/s².
    pub(super) fn push(&mut self, q: &UnitQuaternion<f64>, y: f64) {
        // The rotation since the last grid step, d = q·last⁻¹, as 2·(its vector part): exact to
        // 2 % up to 40° per step, and no transcendental function (acos costs ~40 ns in WASM).
        let rate = match self.last_q {
            Some(last) => {
                let d = (q * last.inverse()).into_inner();
                // ±2/h: the same bits as ±2 divided by h, without a division per grid step.
                let r = d.imag() * self.two_over_h.copysign(d.w);
                // Faster is no rotation but a jump (the core restarting, a tilt or heading fix).
                if r.norm_squared() <= MAX_TURN_RATE_RAD_S * MAX_TURN_RATE_RAD_S {
                    r
                } else {
                    Vector3::zeros()
                }
            }
            None => Vector3::zeros(),
        };
        self.last_q = Some(*q);
        let a = self.alpha;
        self.rate_mean += (rate - self.rate_mean) * a;
        self.rate_sq += (rate.norm_squared() - self.rate_sq) * a;
        self.signal_sq += (y * y - self.signal_sq) * a;
    }

    /// The rotation rate less its mean (to and fro; a steady turn removed), deg/s.
    pub(super) fn oscillating_deg_s(&self) -> f64 {
        (self.rate_sq - self.rate_mean.norm_squared()).max(0.0).sqrt().to_degrees()
    }

    /// The rms of the band-limited |a|, m/s².
    pub(super) fn signal_rms(&self) -> f64 {
        self.signal_sq.sqrt()
    }
}

/// The last `N` values, oldest first (a fixed array: smaller WASM than `VecDeque`).
#[derive(Clone, Copy, Debug)]
pub(super) struct Recent<T: Copy, const N: usize> {
    v: [T; N],
    n: usize,
}

impl<T: Copy, const N: usize> Recent<T, N> {
    pub(super) fn new(fill: T) -> Self {
        Recent { v: [fill; N], n: 0 }
    }

    pub(super) fn push(&mut self, x: T) {
        if self.n == N {
            self.v.copy_within(1.., 0);
            self.n -= 1;
        }
        self.v[self.n] = x;
        self.n += 1;
    }

    pub(super) fn retain(&mut self, keep: impl Fn(&T) -> bool) {
        let mut k = 0;
        for i in 0..self.n {
            if keep(&self.v[i]) {
                self.v[k] = self.v[i];
                k += 1;
            }
        }
        self.n = k;
    }

    pub(super) fn clear(&mut self) {
        self.n = 0;
    }

    pub(super) fn len(&self) -> usize {
        self.n
    }

    pub(super) fn iter(&self) -> impl Iterator<Item = &T> {
        self.v[..self.n].iter()
    }

    pub(super) fn as_slice(&self) -> &[T] {
        &self.v[..self.n]
    }
}
