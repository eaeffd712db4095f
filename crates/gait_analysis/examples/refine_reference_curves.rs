//! Refines the knot values of the reference gait's joint-angle curves
//! (`motion::reference_gait::GaitCurves`) so that the balanced cycle's
//! kinematic playback stays inside the normative mean ± 1 SD band
//! (`assets/gait_norms.json`) while its implied ground force keeps the human
//! shape and its feet stay planted.
//!
//! Method: a coordinate search over the knot values (percents fixed): each
//! value in turn is moved by ± a step (2°, then 1°, then 0.5°) and the move is
//! kept when it lowers the cost; a sweep without a kept move halves the step.
//! Cost: per normed kinematic variable (left side; the cycle is symmetric),
//! the mean over the cycle of (max(0, |x − mean| − 0.85 SD) / SD)², summed, plus
//! 100 × each violation of the targets of the playback report (vertical peaks
//! 103–132 % BW, valley 63–89, fore-aft within ±27 and both signs, medio-lateral
//! within 11, toe-off 58–63 %, root residual below 10 % BW RMS) and of the
//! contact tests (slide ≤ 4.5 mm, penetration ≤ 1.8 mm, some corner within 9 mm
//! of the ground, at the default, slow and fast speeds and at the four corners
//! of the environment's stride and cadence range, on the built-in humanoid).
//!
//! `cargo run --release -p gait_analysis --example refine_reference_curves`
//! prints the refined curves as Rust, to be pasted into `GaitCurves::default`.

use gait_analysis::Side;
use gait_analysis::angles::Variable;
use gait_analysis::norms::Norms;
use gait_analysis::playback::{PlaybackOptions, playback};
use gait_analysis::report::analyse;
use motion::reference_gait::{FootContact, GaitCurves, GaitParams, reference_cycle};
use skeleton::Model;

/// The curves the search moves, by name, with access to their knots.
const CURVES: [&str; 6] = [
    "hip_flexion",
    "hip_adduction",
    "knee_flexion",
    "ankle_dorsiflexion",
    "pelvic_tilt",
    "pelvic_obliquity",
];

fn knots<'a>(c: &'a mut GaitCurves, name: &str) -> &'a mut Vec<(f64, f64)> {
    match name {
        "hip_flexion" => &mut c.hip_flexion,
        "hip_adduction" => &mut c.hip_adduction,
        "knee_flexion" => &mut c.knee_flexion,
        "ankle_dorsiflexion" => &mut c.ankle_dorsiflexion,
        "pelvic_tilt" => &mut c.pelvic_tilt,
        "pelvic_obliquity" => &mut c.pelvic_obliquity,
        _ => unreachable!("{name}"),
    }
}

/// Amount by which `x` leaves `[lo, hi]`.
fn outside(x: f64, lo: f64, hi: f64) -> f64 {
    (lo - x).max(x - hi).max(0.0)
}

/// The cost of the module docs, with the band coverage (fraction of the cycle inside ±1 SD, averaged) beside it.
fn cost(model: &Model, norms: &Norms, curves: &GaitCurves) -> (f64, f64) {
    const FAIL: f64 = 1e6;
    let default = GaitParams {
        curves: curves.clone(),
        ..Default::default()
    };
    let mut conditions = vec![
        default.clone(),
        GaitParams {
            cadence: 100.0,
            stride_length: 1.2,
            frame_rate: 100.0,
            ..default.clone()
        },
        GaitParams {
            cadence: 118.0,
            stride_length: 1.45,
            frame_rate: 240.0,
            ..default.clone()
        },
    ];
    for (stride, cadence) in [(0.75, 0.75), (0.75, 1.25), (1.25, 0.75), (1.25, 1.25)] {
        conditions.push(GaitParams {
            cadence: 110.0 * cadence,
            stride_length: 1.35 * stride,
            ..default.clone()
        });
    }
    let mut penalty = 0.0;
    let mut cycles = Vec::new();
    for params in &conditions {
        let Ok(cycle) = reference_cycle(model, params) else {
            return (FAIL, 0.0);
        };
        let FootContact {
            slide,
            penetration,
            ground_gap,
            ..
        } = cycle.foot_contact(model);
        penalty += 1e3
            * (outside(slide, 0.0, 0.0045)
                + outside(penetration, 0.0, 0.0018)
                + outside(ground_gap, 0.0, 0.009));
        cycles.push(cycle);
    }
    let Ok(t) = playback(model, &cycles[0], 10.0, PlaybackOptions::default()) else {
        return (FAIL, 0.0);
    };
    let Ok(a) = analyse(model, &t, norms, "refinement") else {
        return (FAIL, 0.0);
    };
    let side = Side::Left;
    let Some(&to) = a.toe_off_percent.get(side.name()) else {
        return (FAIL, 0.0);
    };
    let curve = |name: &str| {
        a.kinetics
            .iter()
            .find(|c| c.name == name && c.side == side)
            .map(|c| c.mean.clone())
    };
    let (Some(vertical), Some(anterior), Some(medial)) = (
        curve("grf_vertical"),
        curve("grf_anterior"),
        curve("grf_medial"),
    ) else {
        return (FAIL, 0.0);
    };
    let end = (to.round() as usize).clamp(4, vertical.len());
    let max = |r: std::ops::Range<usize>| vertical[r].iter().copied().fold(f64::MIN, f64::max);
    let (p1, p2) = (max(0..end / 2), max(end / 2..end));
    let valley = vertical[end / 4..3 * end / 4]
        .iter()
        .copied()
        .fold(f64::MAX, f64::min);
    let braking = anterior.iter().copied().fold(f64::MAX, f64::min);
    let propulsion = anterior.iter().copied().fold(f64::MIN, f64::max);
    let lateral = medial.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    penalty += outside(p1, 103.0, 132.0) + outside(p2, 103.0, 132.0) + outside(valley, 63.0, 89.0);
    penalty += outside(braking, -27.0, -5.0)
        + outside(propulsion, 5.0, 27.0)
        + outside(lateral, 0.0, 11.0);
    penalty += 10.0 * outside(to, 58.0, 63.0) + outside(a.residual_force_rms, 0.0, 10.0);
    let (mut excess, mut inside, mut count) = (0.0, 0.0, 0.0);
    for c in a.kinematics.iter().filter(|c| c.side == side) {
        let Some(band) = Variable::from_name(&c.name).and_then(|v| norms.band(v, c.mean.len()))
        else {
            continue;
        };
        let n = c.mean.len() as f64;
        excess += c
            .mean
            .iter()
            .zip(band.mean.iter().zip(&band.sd))
            .map(|(x, (m, sd))| (outside((x - m).abs(), 0.0, 0.85 * sd) / sd).powi(2))
            .sum::<f64>()
            / n;
        inside += c
            .mean
            .iter()
            .zip(band.mean.iter().zip(&band.sd))
            .filter(|(x, (m, sd))| (*x - *m).abs() <= **sd)
            .count() as f64
            / n;
        count += 1.0;
    }
    (excess + 100.0 * penalty, inside / count)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = anatomy::Anatomy::shipped()?.skeleton;
    let norms = Norms::shipped()?;
    let mut curves = GaitCurves::default();
    let (mut best, coverage) = cost(&model, &norms, &curves);
    eprintln!(
        "start: cost {best:.4}, inside ±1 SD {:.1} %",
        100.0 * coverage
    );
    for step in [2.0, 1.0, 0.5] {
        loop {
            let mut moved = false;
            for name in CURVES {
                for k in 0..knots(&mut curves, name).len() {
                    for delta in [step, -step] {
                        let mut trial = curves.clone();
                        knots(&mut trial, name)[k].1 += delta;
                        let (c, coverage) = cost(&model, &norms, &trial);
                        if c < best - 1e-9 {
                            (best, curves, moved) = (c, trial, true);
                            eprintln!(
                                "step {step}: {name}[{k}] {delta:+} → cost {best:.4}, inside ±1 SD {:.1} %",
                                100.0 * coverage
                            );
                            break;
                        }
                    }
                }
            }
            if !moved {
                break;
            }
        }
    }
    let (_, coverage) = cost(&model, &norms, &curves);
    eprintln!(
        "end: cost {best:.4}, inside ±1 SD {:.1} %",
        100.0 * coverage
    );
    for name in CURVES {
        let list: Vec<String> = knots(&mut curves, name)
            .iter()
            .map(|(p, v)| format!("({p:.1}, {v:.1})"))
            .collect();
        println!("{name}: vec![{}],", list.join(", "));
    }
    Ok(())
}
