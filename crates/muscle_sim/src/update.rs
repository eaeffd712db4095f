//! The per-step muscle update: path geometry, lengths and lengthening
//! velocities, tendon forces, and the resulting external forces on the bodies.
//!
//! For a unit with anchors `p₀ … p_{n−1}` (world) and segment directions
//! `uᵢ = (pᵢ₊₁ − pᵢ)/|pᵢ₊₁ − pᵢ|`, a tension F pulls anchor i with `F dᵢ`,
//! `dᵢ = uᵢ − uᵢ₋₁` (missing terms at the path ends are 0): each segment
//! carries equal and opposite point forces on its two anchors. A force `F dᵢ`
//! at `p` on body b is the world wrench `F (p × dᵢ, dᵢ)` about the world
//! origin; the per-unit-tension wrench of each force-bearing body is kept for
//! [`crate::coordination_data`]. The lengthening velocity uses the true
//! velocity of every anchor (blended anchors: the weighted velocities of both
//! bodies): `L̇ = −Σᵢ vᵢ · dᵢ`, with `vᵢ · dᵢ = V_b · (p × dᵢ, dᵢ)` for the
//! body's world twist `V_b`. Coincident anchors (segment shorter than 1e-12 m)
//! carry no force.
//!
//! A segment over a wrapping cylinder ([`crate::wrap`]) replaces its straight
//! length by the wrapped one, its direction at its first anchor by the
//! path's direction towards the first tangent point, and the incoming
//! direction at its second anchor by the path's direction from the second
//! tangent point; the cylinder's body receives the two tangent points' forces
//! (`−u₁` at `T₁`, `u₂` at `T₂`), its twist enters the velocity the same way.
//! Units without a wrap compute exactly as before.

use crate::damping::update_joint_damping;
use crate::data::{MuscleData, Stage};
use crate::error::MuscleError;
use crate::model::{MuscleModel, ViaPointForces, check_unit_interval};
use crate::wrap::wrap_segment;
use glam::DVec3;
use skeleton::Force;

#[inline]
fn wrench(p: DVec3, d: DVec3) -> Force {
    Force {
        n: p.cross(d),
        f: d,
    }
}

/// Updates the muscle state from a skeleton workspace whose poses and
/// velocities are current (after `skeleton::forward_kinematics` at the state),
/// with `activations` (length M, each in [0, 1]). Returns the per-body
/// external forces (link frame, about the link origin) to pass to
/// `skeleton::aba` or `skeleton::step`. Allocation-free. A non-finite tendon
/// force (an overflowing passive curve) is an error naming the unit's index.
pub fn update_from_kinematics<'a>(
    model: &MuscleModel,
    data: &'a mut MuscleData,
    sk: &skeleton::Data,
    activations: &[f64],
) -> Result<&'a [Force], MuscleError> {
    update_geometry(model, data, sk)?;
    set_activations(model, data, activations)
}

/// The part of [`update_from_kinematics`] that does not depend on the
/// activations: paths, lengths, lengthening velocities, fibre states and the
/// per-unit-tension wrenches, enough for [`crate::coordination_data`]. The
/// forces follow with [`set_activations`] (for a coordination step, whose
/// activations are solved at this state). Allocation-free.
pub fn update_geometry(
    model: &MuscleModel,
    data: &mut MuscleData,
    sk: &skeleton::Data,
) -> Result<(), MuscleError> {
    update_paths(model, data, sk)?;
    update_fibres(model, data)
}

/// The force law's half of [`update_geometry`]: the fibre states at the path
/// lengths and velocities of the last [`update_paths`] (or update), e.g.
/// again after [`MuscleData::set_conditions`]. Allocation-free.
pub fn update_fibres(model: &MuscleModel, data: &mut MuscleData) -> Result<(), MuscleError> {
    if data.stage == Stage::Empty {
        return Err(MuscleError::Usage(
            "update_fibres needs the paths of the current state: call update_paths or update first"
                .into(),
        ));
    }
    let params = &data.params;
    model.law.evaluate_units(
        |mi| params[mi],
        &data.length,
        &data.velocity,
        &mut data.fiber,
        &mut data.law,
    );
    data.stage = Stage::Updated;
    data.forces_current = false;
    Ok(())
}

/// The geometric half of [`update_geometry`]: anchor points, paths, lengths,
/// lengthening velocities and per-unit-tension wrenches from a skeleton
/// workspace whose poses and velocities are current; the fibre states follow
/// with [`update_fibres`]. Allocation-free.
pub fn update_paths(
    model: &MuscleModel,
    data: &mut MuscleData,
    sk: &skeleton::Data,
) -> Result<(), MuscleError> {
    let nb = model.skeleton.nbodies();
    if sk.pose.len() != nb || sk.vel.len() != nb {
        return Err(MuscleError::Shape {
            what: "skeleton data bodies",
            got: sk.pose.len(),
            expected: nb,
        });
    }
    data.stage = Stage::Empty;
    data.skeleton_moved = false;
    data.forces_current = false;
    for b in 0..nb {
        data.pose[b] = sk.pose[b];
        data.twist[b] = sk.pose[b].motion_to_parent(&sk.vel[b]);
    }
    let blended_forces = model.options.via_point_forces == ViaPointForces::Blended;
    // Anchor points (and the blended anchors' two images): independent of each other.
    for (ai, a) in model.anchors.iter().enumerate() {
        let p0 = data.pose[a.body].point_to_parent(a.local);
        data.points[ai] = match &a.blend {
            None => p0,
            Some(bl) => {
                let p1 = data.pose[bl.body].point_to_parent(bl.local);
                data.images[ai] = [p0, p1];
                p0 * bl.weight + p1 * (1.0 - bl.weight)
            }
        };
    }
    // Segment directions (the last anchor of a unit gets zero) and path lengths.
    for (mi, unit) in model.units.iter().enumerate() {
        let ar = unit.anchors.clone();
        let mut length = 0.0;
        for ai in ar.start..ar.end - 1 {
            let d = data.points[ai + 1] - data.points[ai];
            let l = d.length();
            length += l;
            data.seg_dir[ai] = if l > 1e-12 {
                d * l.recip()
            } else {
                DVec3::ZERO
            };
        }
        data.seg_dir[ar.end - 1] = DVec3::ZERO;
        if let Some(wi) = unit.wrap {
            let w = &model.wraps[wi];
            let k = w.segment;
            let x = &data.pose[w.body];
            let (p, s) = (data.points[k], data.points[k + 1]);
            data.wrap_exit[wi] = data.seg_dir[k];
            data.wrap_points[wi] = None;
            if let Some(g) = wrap_segment(
                p,
                s,
                x.point_to_parent(w.centre),
                x.rot * w.axis,
                x.rot * w.e1,
                w.radius,
                w.turn,
            ) {
                length += g.length - (s - p).length();
                data.seg_dir[k] = g.enter;
                data.wrap_exit[wi] = g.exit;
                data.wrap_points[wi] = Some([g.t1, g.t2]);
            }
        }
        data.length[mi] = length;
    }
    for (mi, unit) in model.units.iter().enumerate() {
        let ar = unit.anchors.clone();
        // Per-unit-tension wrenches and the lengthening velocity.
        let slots = &mut data.unit_wrench[unit.touched.clone()];
        slots.iter_mut().for_each(|w| *w = Force::ZERO);
        let mut power = 0.0;
        let mut prev = DVec3::ZERO;
        let wrapped = unit.wrap.map_or(usize::MAX, |wi| model.wraps[wi].segment);
        for ai in ar.clone() {
            let a = &model.anchors[ai];
            let next = data.seg_dir[ai];
            let d = next - prev;
            prev = if ai == wrapped {
                data.wrap_exit[unit.wrap.unwrap_or(0)]
            } else {
                next
            };
            let [s0, s1] = model.anchor_slots[ai];
            match &a.blend {
                None => {
                    let w = wrench(data.points[ai], d);
                    power += data.twist[a.body].dot(&w);
                    slots[s0] += w;
                }
                Some(bl) => {
                    let [p0, p1] = data.images[ai];
                    let w0 = wrench(p0, d) * bl.weight;
                    let w1 = wrench(p1, d) * (1.0 - bl.weight);
                    power += data.twist[a.body].dot(&w0) + data.twist[bl.body].dot(&w1);
                    if blended_forces {
                        slots[s0] += w0;
                        slots[s1] += w1;
                    } else {
                        slots[s0] += wrench(data.points[ai], d);
                    }
                }
            }
        }
        if let Some(wi) = unit.wrap
            && let Some([t1, t2]) = data.wrap_points[wi]
        {
            let w = &model.wraps[wi];
            let wr = wrench(t1, -data.seg_dir[w.segment]) + wrench(t2, data.wrap_exit[wi]);
            power += data.twist[w.body].dot(&wr);
            slots[model.wrap_slots[wi]] += wr;
        }
        data.velocity[mi] = -power;
    }
    data.stage = Stage::Paths;
    Ok(())
}

/// Sets the activations at the state of the last [`update_from_kinematics`]
/// or [`update_geometry`]: tendon forces and body forces from the stored
/// geometry and fibre states, without recomputing paths (for a coordination
/// step, whose new activations act at the state just updated). Returns the
/// per-body external forces. Coordination data stay valid.
pub fn set_activations<'a>(
    model: &MuscleModel,
    data: &'a mut MuscleData,
    activations: &[f64],
) -> Result<&'a [Force], MuscleError> {
    let m = model.units.len();
    if activations.len() != m {
        return Err(MuscleError::Shape {
            what: "activations",
            got: activations.len(),
            expected: m,
        });
    }
    check_unit_interval("activations", activations)?;
    if !data.stage.has_fibres() {
        return Err(MuscleError::Usage(
            "set_activations needs the geometry of the current state: call update first".into(),
        ));
    }
    if let Err(e) = apply_activations(model, data, activations) {
        data.stage = Stage::Empty;
        return Err(e);
    }
    data.forces_current = true;
    Ok(&data.fext)
}

/// Tendon forces `a f_active + f_passive` from the stored fibre states, and
/// the resulting link-frame body forces from the stored per-unit-tension wrenches.
fn apply_activations(
    model: &MuscleModel,
    data: &mut MuscleData,
    activations: &[f64],
) -> Result<(), MuscleError> {
    data.wrench.iter_mut().for_each(|w| *w = Force::ZERO);
    for (mi, unit) in model.units.iter().enumerate() {
        let fiber = &data.fiber[mi];
        let a = activations[mi];
        let force = a * fiber.active_force + fiber.passive_force;
        if !force.is_finite() {
            return Err(MuscleError::Value {
                what: "muscle force (unit index)",
                index: mi,
                value: force,
                reason: "not finite: the path is stretched far beyond its rest length",
            });
        }
        for (&b, w) in model.touched[unit.touched.clone()]
            .iter()
            .zip(&data.unit_wrench[unit.touched.clone()])
        {
            data.wrench[b] += *w * force;
        }
        data.activation[mi] = a;
        data.force[mi] = force;
    }
    for b in 0..model.skeleton.nbodies() {
        data.fext[b] = data.pose[b].force_to_child(&data.wrench[b]);
    }
    update_joint_damping(model, data);
    Ok(())
}

/// Runs `skeleton::forward_kinematics` on the model's skeleton at (q, v) into
/// `sk`, then [`update_from_kinematics`]. Returns the per-body external forces.
pub fn update<'a>(
    model: &MuscleModel,
    data: &'a mut MuscleData,
    sk: &mut skeleton::Data,
    q: &[f64],
    v: &[f64],
    activations: &[f64],
) -> Result<&'a [Force], MuscleError> {
    let skel = &model.skeleton;
    if q.len() != skel.nq {
        return Err(MuscleError::Shape {
            what: "q",
            got: q.len(),
            expected: skel.nq,
        });
    }
    if v.len() != skel.nv {
        return Err(MuscleError::Shape {
            what: "v",
            got: v.len(),
            expected: skel.nv,
        });
    }
    if let Some(i) = q.iter().chain(v).position(|x| !x.is_finite()) {
        let (what, index, value) = if i < q.len() {
            ("q", i, q[i])
        } else {
            ("v", i - q.len(), v[i - q.len()])
        };
        return Err(MuscleError::Value {
            what,
            index,
            value,
            reason: "not finite",
        });
    }
    if sk.pose.len() != skel.nbodies() {
        return Err(MuscleError::Shape {
            what: "skeleton data bodies",
            got: sk.pose.len(),
            expected: skel.nbodies(),
        });
    }
    skeleton::forward_kinematics(skel, sk, q, v);
    update_from_kinematics(model, data, sk, activations)
}
