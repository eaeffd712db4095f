//! Muscles over the gait cycle: MTU lines grouped by anatomical muscle,
//! activation timing against EMG on/off windows, and the metabolic cost of
//! transport.
//!
//! Unit names `L_<muscle>[_<k>]` / `R_<muscle>[_<k>]` (the shipped model's
//! convention, e.g. `L_gluteus_maximus_3`) are grouped by side and muscle
//! (lower case, the line index dropped); other names are left out. A
//! muscle's activation is the mean of its lines' activations, its force the
//! sum of their forces. A muscle is "on" where its cycle-mean activation
//! exceeds [`ON_FRACTION`] of that curve's peak (and the peak exceeds
//! [`MIN_PEAK`]), the usual relative-threshold rule for EMG envelopes.

use crate::Side;
use serde::Serialize;

/// Fraction of the cycle peak above which a muscle counts as on.
pub const ON_FRACTION: f64 = 0.3;
/// Peak activation below which a muscle counts as off all cycle.
pub const MIN_PEAK: f64 = 0.02;

/// One anatomical muscle of one side.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MuscleGroup {
    /// Side.
    pub side: Side,
    /// Muscle name, e.g. `gluteus_maximus`.
    pub muscle: String,
    /// Indices of its units (MTU lines).
    pub units: Vec<usize>,
}

/// Groups unit `names` by side and anatomical muscle (sorted by side, then name).
pub fn group_units(names: &[String]) -> Vec<MuscleGroup> {
    let mut groups: Vec<MuscleGroup> = Vec::new();
    for (i, n) in names.iter().enumerate() {
        let Some((side, rest)) = skeleton::mirror::split_side_prefix(n) else {
            continue;
        };
        let base = match rest.rsplit_once('_') {
            Some((b, k)) if !k.is_empty() && k.chars().all(|c| c.is_ascii_digit()) => b,
            _ => rest,
        };
        let muscle = base.to_ascii_lowercase();
        match groups
            .iter_mut()
            .find(|g| g.side == side && g.muscle == muscle)
        {
            Some(g) => g.units.push(i),
            None => groups.push(MuscleGroup {
                side,
                muscle,
                units: vec![i],
            }),
        }
    }
    groups.sort_by(|a, b| (a.side.index(), &a.muscle).cmp(&(b.side.index(), &b.muscle)));
    groups
}

/// Mean over `units` of each frame's values.
pub fn group_mean(frames: &[Vec<f64>], units: &[usize]) -> Vec<f64> {
    frames
        .iter()
        .map(|f| units.iter().map(|&u| f[u]).sum::<f64>() / units.len() as f64)
        .collect()
}

/// Sum over `units` of each frame's values.
pub fn group_sum(frames: &[Vec<f64>], units: &[usize]) -> Vec<f64> {
    frames
        .iter()
        .map(|f| units.iter().map(|&u| f[u]).sum::<f64>())
        .collect()
}

/// On flags of a cycle curve (see the module docs).
pub fn on_flags(curve: &[f64]) -> Vec<bool> {
    let peak = curve.iter().copied().fold(0.0, f64::max);
    curve
        .iter()
        .map(|&a| peak > MIN_PEAK && a > ON_FRACTION * peak)
        .collect()
}

/// On windows `[from, to]` (percent) of flags on an evenly spaced 0–100 % grid.
pub fn windows(flags: &[bool]) -> Vec<[f64; 2]> {
    let pct = |k: usize| 100.0 * k as f64 / (flags.len() - 1) as f64;
    let mut out = Vec::new();
    let mut start = None;
    for (k, &on) in flags.iter().enumerate() {
        match (on, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                out.push([pct(s), pct(k - 1)]);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push([pct(s), 100.0]);
    }
    out
}

/// On flags on the same grid as `flags_len` points from windows `[from, to]` (percent).
pub fn flags_of_windows(windows: &[[f64; 2]], points: usize) -> Vec<bool> {
    (0..points)
        .map(|k| 100.0 * k as f64 / (points - 1) as f64)
        .map(|p| windows.iter().any(|w| w[0] <= p && p <= w[1]))
        .collect()
}

/// Percent of grid points where two flag sequences agree.
pub fn agreement(a: &[bool], b: &[bool]) -> f64 {
    100.0 * a.iter().zip(b).filter(|(x, y)| x == y).count() as f64 / a.len() as f64
}

/// Metabolic cost of transport, J/(kg·m): the energy of `power` (W, at
/// `time`, trapezoidal) over `distance` (m) and `mass` (kg).
pub fn cost_of_transport(time: &[f64], power: &[f64], mass: f64, distance: f64) -> Option<f64> {
    if time.len() < 2 || distance.is_nan() || distance <= 0.0 {
        return None;
    }
    let energy: f64 = time
        .windows(2)
        .zip(power.windows(2))
        .map(|(t, p)| 0.5 * (p[0] + p[1]) * (t[1] - t[0]))
        .sum();
    Some(energy / (mass * distance))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_group_by_side_and_muscle() {
        let names: Vec<String> = [
            "L_soleus_1",
            "L_soleus_2",
            "R_soleus_1",
            "L_gracilis",
            "L_biceps_femoris_short_2",
            "spine",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let g = group_units(&names);
        let find = |s: Side, m: &str| {
            g.iter()
                .find(|x| x.side == s && x.muscle == m)
                .map(|x| x.units.clone())
        };
        assert_eq!(find(Side::Left, "soleus"), Some(vec![0, 1]));
        assert_eq!(find(Side::Right, "soleus"), Some(vec![2]));
        assert_eq!(find(Side::Left, "gracilis"), Some(vec![3]));
        assert_eq!(find(Side::Left, "biceps_femoris_short"), Some(vec![4]));
        assert_eq!(g.len(), 4);
        let frames = vec![vec![0.2, 0.4, 1.0, 0.0, 0.0, 0.0]];
        assert!((group_mean(&frames, &[0, 1])[0] - 0.3).abs() < 1e-12);
    }

    #[test]
    fn timing_windows_and_agreement() {
        let curve: Vec<f64> = (0..101)
            .map(|k| if (10..=40).contains(&k) { 0.5 } else { 0.05 })
            .collect();
        let flags = on_flags(&curve);
        assert_eq!(windows(&flags), vec![[10.0, 40.0]]);
        let emg = flags_of_windows(&[[10.0, 50.0]], 101);
        assert!((agreement(&flags, &emg) - 100.0 * 91.0 / 101.0).abs() < 1e-9);
        assert!(on_flags(&[0.01; 11]).iter().all(|f| !f));
        assert_eq!(
            cost_of_transport(&[0.0, 1.0, 2.0], &[300.0, 300.0, 300.0], 75.0, 2.8),
            Some(600.0 / (75.0 * 2.8))
        );
    }
}
