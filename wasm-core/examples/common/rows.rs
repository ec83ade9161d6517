//! The command line of the row benchmarks: `<rows.f64> [repeats]`, the file little-endian f64 rows
//! `[t, gx, gy, gz, ax, ay, az]` as tools/bench/run.js writes them.

/// The rows and the number of repeats (default 7); `name` is the example's, for the usage line.
pub fn rows_and_repeats(name: &str) -> (Vec<f64>, usize) {
    let mut args = std::env::args().skip(1);
    let path = args.next().unwrap_or_else(|| panic!("usage: {name} <rows.f64> [repeats]"));
    let repeats: usize = args.next().map_or(7, |s| s.parse().expect("repeats: a number"));
    let bytes = std::fs::read(&path).expect("cannot read the rows file");
    let rows = bytes.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect();
    (rows, repeats)
}
