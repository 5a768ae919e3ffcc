//! Benchmark of the IMU log CSV format: write and parse a 2-hour 100 Hz log (720,000 rows),
//! the size the alignment benchmark reads. Target: parse > 3 M rows/s (alignment must stay
//! > 1 M samples/s including reading). Prints the median of several runs and ratios.

use rotalign_core::attitude::dcm_from_heading_pitch_roll;
use rotalign_core::earth::Site;
use rotalign_core::logfmt::{parse_csv, write_csv};
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::truth::{generate, Carrier, TruthConfig};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let scheme = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).expect("paper scheme");
    let carrier = Carrier {
        site: Site::new(39.9f64.to_radians(), 50.0).expect("site"),
        c_bn: dcm_from_heading_pitch_roll(0.5, 0.001, -0.002),
    };
    let cfg = TruthConfig::new(100.0, 7200.0, Default::default()).expect("config");
    let log = generate(&scheme, &carrier, &cfg);
    let rows = log.len() as f64;
    let comments = vec!["bench".to_string()];
    let runs = 7;
    let mut write_s = Vec::new();
    let mut parse_s = Vec::new();
    let mut bytes = Vec::new();
    for _ in 0..runs {
        let t0 = Instant::now();
        bytes = write_csv(&log, &comments).expect("write");
        write_s.push(t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        let parsed = parse_csv(&bytes, "bench.csv").expect("parse");
        parse_s.push(t0.elapsed().as_secs_f64());
        assert_eq!(parsed.log.len(), log.len());
    }
    let (w, p) = (median(write_s), median(parse_s));
    let mb = bytes.len() as f64 / 1e6;
    println!(
        "logfmt: {} rows (2 h at 100 Hz, with theta), {mb:.1} MB, {} threads",
        log.len(),
        rayon::current_num_threads()
    );
    println!("  write_csv  median {:7.1} ms  {:6.2} M rows/s  {:6.0} MB/s", w * 1e3, rows / w / 1e6, mb / w);
    println!("  parse_csv  median {:7.1} ms  {:6.2} M rows/s  {:6.0} MB/s", p * 1e3, rows / p / 1e6, mb / p);
    println!("  parse vs 3 M rows/s target: {:.2}x", rows / p / 3e6);
}
