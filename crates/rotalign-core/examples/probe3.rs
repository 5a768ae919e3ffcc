#[path = "../tests/common/mod.rs"]
mod common;
use common::*;
use rotalign_core::montecarlo::run;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::units::*;
use std::sync::atomic::AtomicUsize;
fn main() {
    for kind in [SchemeKind::Improved, SchemeKind::Static] {
        for case in ["white", "all"] {
            let mut sc = matched_study(kind, 31);
            match case {
                "white" => sc.turn_on = Default::default(),
                "gyro white only" => {
                    sc.turn_on = Default::default();
                    sc.sensor.accel.white = [0.0; 3];
                }
                "accel white only" => {
                    sc.turn_on = Default::default();
                    sc.sensor.gyro.white = [0.0; 3];
                }
                "gyro bias only" => {
                    sc.sensor.gyro.white = [0.0; 3];
                    sc.sensor.accel.white = [0.0; 3];
                    sc.turn_on.accel_bias = [0.0; 3];
                }
                "accel bias only" => {
                    sc.sensor.gyro.white = [0.0; 3];
                    sc.sensor.accel.white = [0.0; 3];
                    sc.turn_on.gyro_bias = [0.0; 3];
                }
                "bias only" => {
                    sc.sensor.gyro.white = [0.0; 3];
                    sc.sensor.accel.white = [0.0; 3];
                }
                _ => {}
            }
            for dur in [60.0, 120.0] {
                sc.align.coarse.duration = dur;
                let r = run(&sc, 0, 40, &AtomicUsize::new(0)).unwrap();
                let n = r.runs.len() as f64;
                let rms =
                    |i: usize| (r.runs.iter().map(|o| o.coarse_error[i].powi(2)).sum::<f64>() / n).sqrt() / ARCSEC;
                let est = (r.runs.iter().map(|o| o.coarse_sigma[1].powi(2)).sum::<f64>() / n).sqrt() / ARCSEC;
                println!(
                    "{:9} {:18} T={dur} coarse rms h {:7.0}\" p {:5.1} r {:5.1}  est {:6.0}\"",
                    kind.name(),
                    case,
                    rms(0),
                    rms(1),
                    rms(2),
                    est
                );
            }
        }
    }
}
