//! Kinematic playback of a reference gait cycle as a [`Trajectory`] (no
//! physics), so the analysis can be checked on a motion whose stride,
//! cadence and contact pattern are known.
//!
//! - **Contact** from foot height: a foot is in contact while its lowest
//!   contact-box corner is within [`PlaybackOptions::contact_height`] of the
//!   ground (default: the generator's own double-support band,
//!   `motion::reference_gait::BLEND_HEIGHT`, 1 cm).
//! - **Ground force**: the whole body's external force from Newton's law,
//!   `F = M (a_com − g)`. The centre-of-mass acceleration is that of the
//!   cycle's COM path (forward progression removed, so it is periodic)
//!   low-pass filtered at [`PlaybackOptions::cutoff`] (default 6 Hz, the
//!   usual cut-off for gait kinematics, Winter 2009 §2.2) by truncating its
//!   Fourier series: zero phase lag, exact second derivative. In single support the stance foot
//!   carries it all; in double support it passes linearly in time from the
//!   trailing to the leading foot (the linear transfer of the "smooth
//!   transition assumption", Ren, Jones & Howard 2008, J. Biomech. 41:2750).
//! - **Centre of pressure**: the mean of the foot's corners within the
//!   contact height, on the ground. The force is attributed to the foot's
//!   talus; with a purely kinematic motion, the moments about the COM need
//!   not balance: the inverse dynamics reports that as a root residual.

use crate::Side;
use crate::angles::ClinicalRig;
use crate::error::AnalysisError;
use crate::trajectory::{ContactTrack, Trajectory};
use glam::DVec3;
use motion::reference_gait::ReferenceCycle;
use skeleton::{Data, Model, center_of_mass, forward_kinematics_positions};

/// Options of the playback.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaybackOptions {
    /// Height, m, of a foot's lowest corner below which the foot is in contact.
    pub contact_height: f64,
    /// Low-pass cut-off of the centre-of-mass path, Hz.
    pub cutoff: f64,
    /// With `Some(v)`, a low corner also has to move horizontally slower
    /// than `v`, m/s, to put its foot in contact (a captured cycle's swing foot
    /// can pass within the contact band); `None`: height alone.
    pub contact_speed: Option<f64>,
    /// Contact runs shorter than this many frames (periodic) are dropped (1: none).
    pub min_contact_frames: usize,
}

impl Default for PlaybackOptions {
    fn default() -> Self {
        PlaybackOptions {
            contact_height: motion::reference_gait::BLEND_HEIGHT,
            cutoff: 6.0,
            contact_speed: None,
            min_contact_frames: 1,
        }
    }
}

/// Contact corners (indices into `Data::contact.points`) of each foot (left, right).
pub fn foot_points(model: &Model, rig: &ClinicalRig) -> [Vec<usize>; 2] {
    let data = Data::new(model);
    let below = |mut b: usize, foot: usize| loop {
        if b == foot {
            return true;
        }
        match model.bodies[b].parent {
            Some(p) => b = p,
            None => return false,
        }
    };
    Side::BOTH.map(|s| {
        data.contact
            .points
            .iter()
            .enumerate()
            .filter(|(_, p)| below(p.body, rig.foot(s)))
            .map(|(i, _)| i)
            .collect()
    })
}

/// The world positions, m, of the contact corners `points` (from
/// [`foot_points`]) within `contact_height` of the ground at the poses in
/// `data` (after forward kinematics): the foot is in contact when there is any.
pub fn low_corners(data: &Data, points: &[usize], contact_height: f64) -> Vec<DVec3> {
    points
        .iter()
        .map(|&i| {
            data.pose[data.contact.points[i].body].point_to_parent(data.contact.points[i].local)
        })
        .filter(|p| p.y <= contact_height)
        .collect()
}

/// Per-frame foot state of one cycle: contact flag and COP per foot, and the COM.
struct CycleFrame {
    contact: [bool; 2],
    cop: [DVec3; 2],
    com: DVec3,
}

/// Plays `cycle` (made for `model`) for `seconds` from its frame 0 (left initial contact).
pub fn playback(
    model: &Model,
    cycle: &ReferenceCycle,
    seconds: f64,
    options: PlaybackOptions,
) -> Result<Trajectory, AnalysisError> {
    if !(seconds.is_finite() && seconds > 0.0) {
        return Err(AnalysisError::Input(format!(
            "playback: seconds must be positive, got {seconds}"
        )));
    }
    if !options.cutoff.is_finite() || options.cutoff <= 0.0 {
        return Err(AnalysisError::Input(format!(
            "playback: cutoff must be positive, got {} Hz",
            options.cutoff
        )));
    }
    if !(options.contact_height.is_finite() && options.contact_height > 0.0) {
        return Err(AnalysisError::Input(format!(
            "playback: contact_height must be positive, got {} m",
            options.contact_height
        )));
    }
    let rig = ClinicalRig::new(model)?;
    let points = foot_points(model, &rig);
    if let Some(s) = Side::BOTH
        .into_iter()
        .find(|s| points[s.index()].is_empty())
    {
        return Err(AnalysisError::Input(format!(
            "{}: the {} foot has no contact boxes",
            model.source,
            s.name()
        )));
    }
    let n = cycle.frames.len();
    let mut data = Data::new(model);
    // Corner positions one frame before and after each frame, for the speed rule.
    let corner_at = |data: &mut Data, k: i64| -> Vec<DVec3> {
        forward_kinematics_positions(model, data, &cycle.frame(k));
        data.contact
            .points
            .iter()
            .map(|p| data.pose[p.body].point_to_parent(p.local))
            .collect()
    };
    let frames: Vec<CycleFrame> = (0..n as i64)
        .map(|k| {
            let (before, after) = match options.contact_speed {
                Some(_) => (corner_at(&mut data, k - 1), corner_at(&mut data, k + 1)),
                None => (vec![], vec![]),
            };
            let q = cycle.frame(k);
            forward_kinematics_positions(model, &mut data, &q);
            let mut contact = [false; 2];
            let mut cop = [DVec3::ZERO; 2];
            for s in Side::BOTH {
                let slow: Vec<usize> = match options.contact_speed {
                    Some(v) => points[s.index()]
                        .iter()
                        .copied()
                        .filter(|&i| {
                            let d = after[i] - before[i];
                            DVec3::new(d.x, 0.0, d.z).length() / (2.0 * cycle.frame_time) < v
                        })
                        .collect(),
                    None => points[s.index()].clone(),
                };
                let low = low_corners(&data, &slow, options.contact_height);
                contact[s.index()] = !low.is_empty();
                if !low.is_empty() {
                    let c = low.iter().fold(DVec3::ZERO, |a, p| a + *p) / low.len() as f64;
                    cop[s.index()] = DVec3::new(c.x, 0.0, c.z);
                }
            }
            CycleFrame {
                contact,
                cop,
                com: center_of_mass(model, &data),
            }
        })
        .collect();
    let mut frames = frames;
    drop_short_contacts(&mut frames, options.min_contact_frames);
    let at = |k: usize| &frames[k];
    let weights = support_weights(&(0..n).map(|k| at(k).contact).collect::<Vec<_>>())?;
    let mass = model.total_mass();
    let h = cycle.frame_time;
    let com: Vec<DVec3> = frames.iter().map(|f| f.com).collect();
    let com_acc =
        filtered_acceleration(&com, DVec3::new(0.0, 0.0, cycle.stride), h, options.cutoff);
    let total = (seconds / h).round() as usize + 1;
    let mut t = Trajectory::new(
        &[
            model.bodies[rig.foot(Side::Left)].name.clone(),
            model.bodies[rig.foot(Side::Right)].name.clone(),
        ],
        None,
        false,
        false,
    );
    for k in 0..total {
        let j = k % n;
        let force = (com_acc[j] - model.gravity) * mass;
        t.time.push(k as f64 * h);
        t.phase.push(j as f64 / n as f64);
        t.cycle.push((k / n) as i64);
        t.q.push(cycle.frame(k as i64));
        let shift = DVec3::new(0.0, 0.0, cycle.stride * (k / n) as f64);
        for s in Side::BOTH {
            let c: &mut ContactTrack = &mut t.contacts[s.index()];
            let w = weights[j][s.index()];
            c.force.push(force * w);
            c.cop.push(if at(j).contact[s.index()] {
                at(j).cop[s.index()] + shift
            } else {
                DVec3::ZERO
            });
        }
    }
    Ok(t)
}

/// Second derivative of the periodic path `x` (one cycle of frames `h` s
/// apart, advancing by `advance` per cycle), keeping the Fourier harmonics up to `cutoff` Hz.
fn filtered_acceleration(x: &[DVec3], advance: DVec3, h: f64, cutoff: f64) -> Vec<DVec3> {
    let n = x.len();
    let period = n as f64 * h;
    let detrended: Vec<DVec3> = x
        .iter()
        .enumerate()
        .map(|(k, p)| *p - advance * (k as f64 / n as f64))
        .collect();
    let harmonics = ((cutoff * period).floor() as usize).min((n - 1) / 2);
    let mut acc = vec![DVec3::ZERO; n];
    for m in 1..=harmonics {
        let w = 2.0 * std::f64::consts::PI * m as f64 / n as f64;
        let (mut a, mut b) = (DVec3::ZERO, DVec3::ZERO);
        for (k, d) in detrended.iter().enumerate() {
            a += *d * (w * k as f64).cos();
            b += *d * (w * k as f64).sin();
        }
        let (a, b) = (a * (2.0 / n as f64), b * (2.0 / n as f64));
        let omega = 2.0 * std::f64::consts::PI * m as f64 / period;
        for (k, out) in acc.iter_mut().enumerate() {
            *out -= (a * (w * k as f64).cos() + b * (w * k as f64).sin()) * (omega * omega);
        }
    }
    acc
}

/// Share of the body's ground force carried by each foot over one periodic
/// cycle of contact flags: all on the only foot in contact; in double
/// support passed linearly from the trailing foot (in contact before) to the leading one.
/// Clears each foot's contact runs (periodic over the cycle) shorter than `min` frames.
fn drop_short_contacts(frames: &mut [CycleFrame], min: usize) {
    let n = frames.len();
    for side in 0..2 {
        let on: Vec<bool> = frames.iter().map(|f| f.contact[side]).collect();
        if on.iter().all(|&c| c) {
            continue;
        }
        // Start from a frame without contact so that runs do not wrap around the start.
        let first_off = on.iter().position(|&c| !c).unwrap_or(0);
        let mut run = vec![];
        for d in 1..=n {
            let k = (first_off + d) % n;
            if on[k] {
                run.push(k);
            } else {
                if run.len() < min {
                    run.iter().for_each(|&r| frames[r].contact[side] = false);
                }
                run.clear();
            }
        }
    }
}

fn support_weights(contact: &[[bool; 2]]) -> Result<Vec<[f64; 2]>, AnalysisError> {
    let n = contact.len();
    let both = |k: usize| contact[k % n][0] && contact[k % n][1];
    if (0..n).all(both) {
        return Err(AnalysisError::Input(
            "playback: both feet touch the ground over the whole cycle; lower the contact height"
                .into(),
        ));
    }
    let mut w = vec![[0.0; 2]; n];
    for k in 0..n {
        match contact[k] {
            [true, false] => w[k] = [1.0, 0.0],
            [false, true] => w[k] = [0.0, 1.0],
            [false, false] => {}
            [true, true] => {
                // The double-support run around k: frames s..=e (periodic).
                let s = (0..n)
                    .map(|d| (k + n - d) % n)
                    .take_while(|&i| both(i))
                    .last()
                    .unwrap_or(k);
                let e = (0..n)
                    .map(|d| (k + d) % n)
                    .take_while(|&i| both(i))
                    .last()
                    .unwrap_or(k);
                let before = contact[(s + n - 1) % n];
                let len = (e + n - s) % n + 2;
                let pos = (k + n - s) % n + 1;
                let trailing_share = 1.0 - pos as f64 / len as f64;
                w[k] = match before {
                    [true, false] => [trailing_share, 1.0 - trailing_share],
                    [false, true] => [1.0 - trailing_share, trailing_share],
                    _ => [0.5, 0.5],
                };
            }
        }
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_filtered_acceleration_of_a_slow_sine_is_exact_and_fast_ripple_is_removed() {
        // 1 Hz sine of 2 cm plus a 20 Hz ripple, 100 frames over 1 s, advancing 1.3 m.
        let (n, h) = (100, 0.01);
        let x: Vec<DVec3> = (0..n)
            .map(|k| {
                let t = k as f64 * h;
                let tau = 2.0 * std::f64::consts::PI;
                DVec3::new(
                    0.0,
                    0.02 * (tau * t).sin() + 0.001 * (20.0 * tau * t).sin(),
                    1.3 * t,
                )
            })
            .collect();
        let a = filtered_acceleration(&x, DVec3::new(0.0, 0.0, 1.3), h, 6.0);
        for (k, a) in a.iter().enumerate() {
            let want = -0.02
                * (2.0 * std::f64::consts::PI).powi(2)
                * (2.0 * std::f64::consts::PI * k as f64 * h).sin();
            assert!(
                (a.y - want).abs() < 1e-9 && a.z.abs() < 1e-9,
                "frame {k}: {a} vs {want}"
            );
        }
    }

    #[test]
    fn double_support_passes_the_load_linearly_to_the_leading_foot() {
        // L alone, then both for three frames, then R alone.
        let c = [
            [true, false],
            [true, true],
            [true, true],
            [true, true],
            [false, true],
            [false, true],
        ];
        let w = support_weights(&c).unwrap();
        assert_eq!(w[0], [1.0, 0.0]);
        assert_eq!(w[1], [0.75, 0.25]);
        assert_eq!(w[2], [0.5, 0.5]);
        assert_eq!(w[3], [0.25, 0.75]);
        assert_eq!(w[4], [0.0, 1.0]);
        assert!(support_weights(&[[true, true]; 4]).is_err());
    }
}
