//! Gait Variable Scores and the Gait Profile Score (Baker et al. 2009, Gait
//! & Posture 30:265): GVS = RMS difference, over the 51 points of a cycle
//! (every 2 %), between a variable and the normative mean, degrees; the
//! per-side GPS = RMS of that side's nine GVS; the overall GPS = RMS of
//! all eighteen. Each cycle is scored and the GVS averaged over a side's
//! cycles. Clinically important difference 1.6° (Baker et al. 2012, Gait &
//! Posture 35:612).

use crate::Side;
use crate::angles::Variable;
use crate::cycles::INDEX_POINTS;
use crate::error::AnalysisError;
use crate::norms::Norms;
use serde::Serialize;

/// Scores of one side.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SideScores {
    /// The side.
    pub side: Side,
    /// Cycles scored.
    pub cycles: usize,
    /// GVS per GPS variable (in [`Variable::GPS`] order), degrees.
    pub gvs: Vec<(Variable, f64)>,
    /// GPS of this side, degrees.
    pub gps: f64,
}

/// The profile of both sides.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Profile {
    /// Per side with cycles.
    pub sides: Vec<SideScores>,
    /// RMS of all GVS of the sides present, degrees.
    pub overall: f64,
}

/// RMS difference of two equal-length curves.
pub fn gait_variable_score(curve: &[f64], norm: &[f64]) -> f64 {
    (curve
        .iter()
        .zip(norm)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / curve.len() as f64)
        .sqrt()
}

/// The profile of `cycles[side]`: per cycle, the nine GPS variables'
/// [`INDEX_POINTS`]-point curves in [`Variable::GPS`] order.
pub fn profile(cycles: &[Vec<[Vec<f64>; 9]>; 2], norms: &Norms) -> Result<Profile, AnalysisError> {
    let bands: Vec<Vec<f64>> = Variable::GPS
        .iter()
        .map(|&v| {
            norms.band(v, INDEX_POINTS).map(|b| b.mean).ok_or_else(|| {
                AnalysisError::Input(format!("the norms have no curve for {}", v.name()))
            })
        })
        .collect::<Result<_, _>>()?;
    let mut sides = Vec::new();
    for side in Side::BOTH {
        let cs = &cycles[side.index()];
        if cs.is_empty() {
            continue;
        }
        if let Some(bad) = cs.iter().flatten().find(|c| c.len() != INDEX_POINTS) {
            return Err(AnalysisError::Input(format!(
                "GPS curves need {INDEX_POINTS} points, got {}",
                bad.len()
            )));
        }
        let gvs: Vec<(Variable, f64)> = Variable::GPS
            .iter()
            .enumerate()
            .map(|(i, &v)| {
                (
                    v,
                    cs.iter()
                        .map(|c| gait_variable_score(&c[i], &bands[i]))
                        .sum::<f64>()
                        / cs.len() as f64,
                )
            })
            .collect();
        let gps = (gvs.iter().map(|g| g.1 * g.1).sum::<f64>() / gvs.len() as f64).sqrt();
        sides.push(SideScores {
            side,
            cycles: cs.len(),
            gvs,
            gps,
        });
    }
    if sides.is_empty() {
        return Err(AnalysisError::Input(
            "no complete gait cycle: cannot compute the GPS".into(),
        ));
    }
    let all: Vec<f64> = sides
        .iter()
        .flat_map(|s| s.gvs.iter().map(|g| g.1))
        .collect();
    let overall = (all.iter().map(|g| g * g).sum::<f64>() / all.len() as f64).sqrt();
    Ok(Profile { sides, overall })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn norm_cycle(norms: &Norms) -> [Vec<f64>; 9] {
        Variable::GPS.map(|v| norms.band(v, INDEX_POINTS).unwrap().mean)
    }

    #[test]
    fn the_normative_mean_scores_zero_and_an_offset_scores_its_size() {
        let norms = Norms::shipped().unwrap();
        let c = norm_cycle(&norms);
        let p = profile(&[vec![c.clone()], vec![c.clone(), c.clone()]], &norms).unwrap();
        assert!(p.overall.abs() < 1e-12 && p.sides.iter().all(|s| s.gps.abs() < 1e-12));
        // 6° added to the left knee flexion: that GVS is 6°, the left GPS 6/3 = 2°, the overall 6/√18.
        let mut off = c.clone();
        off[6].iter_mut().for_each(|x| *x += 6.0);
        let p = profile(&[vec![off], vec![c]], &norms).unwrap();
        let left = &p.sides[0];
        assert_eq!(left.gvs[6].0, Variable::KneeFlexion);
        assert!((left.gvs[6].1 - 6.0).abs() < 1e-12);
        assert!((left.gps - 2.0).abs() < 1e-12);
        assert!((p.overall - 6.0 / 18f64.sqrt()).abs() < 1e-12);
        assert!(profile(&[vec![], vec![]], &norms).is_err());
    }
}
