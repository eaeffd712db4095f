//! The ground force of a control step as a force plate sampled at the
//! control rate records it: the mean over the step's simulation steps (its
//! impulse divided by its duration), so a heel-strike transient shorter
//! than the control period is neither missed nor sampled at its crest.

use glam::DVec3;
use skeleton::BodyContact;

/// The mean ground contact of the last control step, per contact body.
#[derive(Clone, Debug, Default)]
pub(super) struct MeanGroundForce {
    /// Force (world frame, N), centre of pressure (world, m, weighted by the
    /// normal force of each step), the most points touching and the deepest penetration.
    mean: Vec<BodyContact>,
    /// Σ of the normal force over the steps so far, per body, N.
    normal_sum: Vec<f64>,
    steps: usize,
}

impl MeanGroundForce {
    /// Starts a control step for the bodies of `contacts`.
    pub fn start(&mut self, contacts: &[BodyContact]) {
        self.mean.clear();
        self.mean.extend(contacts.iter().map(|c| BodyContact {
            body: c.body,
            ..Default::default()
        }));
        self.normal_sum.clear();
        self.normal_sum.resize(contacts.len(), 0.0);
        self.steps = 0;
    }

    /// Adds the contact of one simulation step (`normal`: the ground's unit normal).
    pub fn add(&mut self, contacts: &[BodyContact], normal: DVec3) {
        for ((m, w), c) in self.mean.iter_mut().zip(&mut self.normal_sum).zip(contacts) {
            m.force += c.force;
            if c.points > 0 {
                let f_n = c.force.dot(normal).max(0.0);
                m.cop += c.cop * f_n;
                *w += f_n;
            }
            m.points = m.points.max(c.points);
            m.max_penetration = m.max_penetration.max(c.max_penetration);
        }
        self.steps += 1;
    }

    /// Ends the control step: the sums become means.
    pub fn finish(&mut self) {
        let n = self.steps.max(1) as f64;
        for (m, &w) in self.mean.iter_mut().zip(&self.normal_sum) {
            m.force /= n;
            m.cop = if w > 0.0 { m.cop / w } else { DVec3::ZERO };
        }
    }

    /// The means of the last finished control step.
    pub fn contacts(&self) -> &[BodyContact] {
        &self.mean
    }
}
