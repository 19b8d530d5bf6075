//! The table and the JSON object of a [`Report`].

use std::fmt::Write as _;

use super::{Method, Report, Summary, DISTANCES, DISTANCE_TITLES, PERTURBATION_ANGLE};
use crate::json::number as num;
use crate::precision::Precision;

/// The paper's figures (supplement, Appendix D), per distance.
const PAPER_CONTINUITY: [&str; 3] = [
    "reaches 2 (several vectors at 2)",
    "reaches 2 (several vectors at 2)",
    "uniform, around 0.2, ±1e-14",
];
const PAPER_INVARIANCE: [&str; 3] = [
    "significant variability",
    "significant variability",
    "order of 7.69e-14",
];

/// The precision's name.
pub fn precision_name(p: Precision) -> &'static str {
    match p {
        Precision::F64 => "f64",
        Precision::F32 => "f32",
    }
}

/// The report as one JSON object on one line (keys in a fixed order).
pub fn json(report: &Report) -> String {
    let mut o = String::new();
    let c = &report.config;
    let _ = write!(
        o,
        "{{\"directions\": {}, \"vectors\": {}, \"perturbation_angle\": {}, \"continuity\": ",
        c.directions,
        report.vectors(),
        num(PERTURBATION_ANGLE)
    );
    match &report.continuity {
        None => o.push_str("null"),
        Some(cont) => {
            o.push('{');
            for (d, s) in cont.summaries().iter().enumerate() {
                if d > 0 {
                    o.push_str(", ");
                }
                let _ = write!(
                    o,
                    "\"{}\": {{\"min\": {}, \"median\": {}, \"max\": {}, \"count_ge_1_9\": {}}}",
                    DISTANCES[d],
                    num(s.min),
                    num(s.median),
                    num(s.max),
                    s.count_ge_1_9
                );
            }
            o.push('}');
        }
    }
    o.push_str(", \"rotation_invariance\": ");
    match &report.invariance {
        None => o.push_str("null"),
        Some(inv) => {
            let _ = write!(
                o,
                "{{\"pairs\": {}, \"rotations\": {}",
                inv.pairs.len(),
                inv.rotations
            );
            for (d, s) in inv.summaries().iter().enumerate() {
                let _ = write!(
                    o,
                    ", \"{}\": {{\"max\": {}, \"median\": {}}}",
                    DISTANCES[d],
                    num(s.max),
                    num(s.median)
                );
            }
            o.push('}');
        }
    }
    let _ = writeln!(
        o,
        ", \"precision\": \"{}\", \"seconds\": {}}}",
        precision_name(c.precision),
        num(report.seconds)
    );
    o
}

/// The report as a table for a terminal, our figures beside the paper's.
pub fn table(report: &Report) -> String {
    let c = &report.config;
    let n = c.directions;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "s2l2 validate: supplement Appendix D, {} ({} threads, {:.2} s)",
        precision_name(c.precision),
        report.threads,
        report.seconds
    );
    if c.precision == Precision::F32 {
        let _ = writeln!(
            o,
            "  (kernels, frames and rotations in f32; distances accumulated in f64)"
        );
    }
    let method = match c.method {
        Method::Quaternion => "quaternion: S2L2(R s) = encode_quaternion(q_R ⊗ q_F, s)",
        Method::Matrix => "matrix: S2L2(R s) = encode_frame(R F, s), R F a matrix product",
        Method::Wigner => "wigner: S2L2(R s) = R_S2L2(q_R) encode_quaternion(q_F, s)",
    };
    let _ = writeln!(o, "  method {method}");
    let _ = writeln!(
        o,
        "data set: N = {n} spherical Fibonacci directions, {} unit spin-2 Stokes vectors \
         (c, d) = (±1, 0), (0, ±1) in the θφ frame",
        report.vectors()
    );
    if let Some(cont) = &report.continuity {
        let sums = cont.summaries();
        let _ = writeln!(
            o,
            "\nD.1 continuity: per vector, max over the {n} rotations R_j = R_ω_j({PERTURBATION_ANGLE} rad) of d(s, R_j s)"
        );
        let _ = writeln!(
            o,
            "  {:<24} {:>22} {:>22} {:>22} {:>9}   paper",
            "distance", "min", "median", "max", "count≥1.9"
        );
        for (d, s) in sums.iter().enumerate() {
            let _ = writeln!(
                o,
                "  {:<24} {:>22} {:>22} {:>22} {:>9}   {}",
                DISTANCE_TITLES[d],
                format!("{:?}", s.min),
                format!("{:?}", s.median),
                format!("{:?}", s.max),
                s.count_ge_1_9,
                PAPER_CONTINUITY[d]
            );
        }
        let (spread, off) = s2l2_spread(&sums[2]);
        let _ = writeln!(
            o,
            "  S2L2 spread (max − min) = {spread:.3e} (paper: ±1e-14); max |value − 2 sin({PERTURBATION_ANGLE})| = \
             {off:.3e}, 2 sin({PERTURBATION_ANGLE}) = {:?}",
            expected_s2l2()
        );
    }
    if let Some(inv) = &report.invariance {
        let sums = inv.summaries();
        let k = c.angles;
        let v = report.vectors() as u64;
        let total = v * v.saturating_sub(1) / 2;
        let _ = writeln!(
            o,
            "\nD.2 rotation invariance: per pair, max over the {} rotations R_ω_i(2πk/{k}), \
             i = 1..{n}, k = 1..{}, of |d(R s, R t) − d(s, t)|",
            inv.rotations,
            k - 1
        );
        let sampling = if inv.exhaustive {
            format!("all {} pairs", inv.pairs.len())
        } else {
            format!(
                "{} pairs sampled without replacement from the {total} (seed {})",
                inv.pairs.len(),
                c.seed
            )
        };
        let _ = writeln!(o, "  sampling: {sampling}");
        let _ = writeln!(
            o,
            "  {:<24} {:>22} {:>22}   paper",
            "distance", "max", "median"
        );
        for (d, s) in sums.iter().enumerate() {
            let _ = writeln!(
                o,
                "  {:<24} {:>22} {:>22}   {}",
                DISTANCE_TITLES[d],
                format!("{:?}", s.max),
                format!("{:?}", s.median),
                PAPER_INVARIANCE[d]
            );
        }
    }
    o
}

/// The exact S2L2 continuity maximum, `2 sin(0.1)`: rotating a unit spin-2
/// vector about its own direction by α turns `s1 + i s2` by 2α.
pub fn expected_s2l2() -> f64 {
    2.0 * PERTURBATION_ANGLE.sin()
}

/// Of the S2L2 continuity summary: the spread `max − min` and
/// `max |value − 2 sin(0.1)|`.
pub fn s2l2_spread(s: &Summary) -> (f64, f64) {
    let expected = expected_s2l2();
    (
        s.max - s.min,
        (s.min - expected).abs().max((s.max - expected).abs()),
    )
}
