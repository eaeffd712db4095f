//! What one frame of the 3D view shows, as instances of the renderer's
//! meshes: bones, the reference ghost, muscle tubes coloured by activation
//! (or passive force), insoles, contact-force arrows, the next foothold, the
//! centre of mass, the ground and its grid. Pure CPU data, built from a [`Snapshot`].

use crate::snapshot::{BodyPose, Snapshot};
use glam::{Mat4, Quat, Vec3};

/// One instance: a model matrix (column-major) and an RGBA colour in display (sRGB) space.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Instance {
    /// Model → world, column-major.
    pub model: [[f32; 4]; 4],
    /// Colour; a zero alpha marks an unlit instance.
    pub color: [f32; 4],
}

impl Instance {
    fn new(m: Mat4, color: [f32; 4]) -> Instance {
        Instance {
            model: m.to_cols_array_2d(),
            color,
        }
    }
}

/// Which unit mesh an instance uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// The bone mesh of a body (index in model order).
    Bone(usize),
    /// Unit cylinder along +z.
    Cylinder,
    /// Unit sphere.
    Sphere,
    /// Unit cone along +z.
    Cone,
    /// Unit cube centred at the origin.
    Cube,
    /// Ground quad.
    Quad,
}

/// Display toggles of the 3D view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewOptions {
    /// Draw the bones.
    pub bones: bool,
    /// Draw the muscles.
    pub muscles: bool,
    /// Colour muscles by passive force instead of activation.
    pub passive: bool,
    /// Draw the reference pose as a ghost.
    pub ghost: bool,
    /// Draw the contact-force arrows.
    pub contacts: bool,
    /// Draw the centre of mass and the next foothold.
    pub markers: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions {
            bones: true,
            muscles: true,
            passive: false,
            ghost: false,
            contacts: true,
            markers: true,
        }
    }
}

/// Background colour (display space).
pub const SKY: [f32; 4] = [0.80, 0.85, 0.90, 1.0];
/// Bone colour.
pub const BONE: [f32; 4] = [0.93, 0.90, 0.82, 1.0];
/// Reference-ghost colour.
pub const GHOST: [f32; 4] = [0.55, 0.70, 0.95, 1.0];
/// Muscle colour at zero activation.
pub const MUSCLE_RELAXED: [f32; 3] = [0.42, 0.30, 0.34];
/// Muscle colour at full activation.
pub const MUSCLE_ACTIVE: [f32; 3] = [1.0, 0.08, 0.05];
/// Muscle colour at full passive force (passive view).
pub const MUSCLE_PASSIVE: [f32; 3] = [1.0, 0.85, 0.1];
const GROUND: [f32; 4] = [0.70, 0.70, 0.66, 1.0];
const GRID: [f32; 4] = [0.45, 0.45, 0.42, 0.0];
const ARROW: [f32; 4] = [0.15, 0.75, 0.25, 1.0];
const COM: [f32; 4] = [1.0, 0.55, 0.0, 1.0];
const FOOTHOLD: [f32; 4] = [0.1, 0.45, 0.95, 1.0];
/// Insoles (dark rubber).
const SOLE: [f32; 4] = [0.25, 0.22, 0.20, 1.0];
/// Muscle tube radius, m.
const MUSCLE_RADIUS: f32 = 0.006;
/// Arrow length per newton, m/N (1 m per 1000 N).
const ARROW_M_PER_N: f32 = 1e-3;
/// Grid spacing, m, and half extent in lines.
const GRID_STEP: f32 = 0.5;
const GRID_LINES: i32 = 24;

/// Colour of a muscle: activation (or passive force over f_max in the
/// passive view) in [0, 1] blended from relaxed to active (or passive).
pub fn muscle_colour(activation: f32, passive_force: f32, passive_view: bool) -> [f32; 4] {
    let (x, hot) = if passive_view {
        (passive_force, MUSCLE_PASSIVE)
    } else {
        (activation, MUSCLE_ACTIVE)
    };
    let t = x.clamp(0.0, 1.0);
    let c: [f32; 3] = std::array::from_fn(|k| MUSCLE_RELAXED[k] + t * (hot[k] - MUSCLE_RELAXED[k]));
    [c[0], c[1], c[2], 1.0]
}

/// Transform of the unit cylinder (or cone) from `a` to `b` with `radius`; `None` when they coincide.
fn segment(a: Vec3, b: Vec3, radius: f32) -> Option<Mat4> {
    let d = b - a;
    let len = d.length();
    (len > 1e-6).then(|| {
        Mat4::from_scale_rotation_translation(
            Vec3::new(radius, radius, len),
            Quat::from_rotation_arc(Vec3::Z, d / len),
            a,
        )
    })
}

fn body_matrix(p: &BodyPose) -> Mat4 {
    Mat4::from_cols(
        p.rot.x_axis.extend(0.0),
        p.rot.y_axis.extend(0.0),
        p.rot.z_axis.extend(0.0),
        p.pos.extend(1.0),
    ) * Mat4::from_scale(Vec3::splat(p.scale))
}

/// A frame's geometry: triangle instances per shape and unlit line segments.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Instances in draw order, each with its shape.
    pub instances: Vec<(Shape, Instance)>,
    /// Line segments (world points, pairs) with their colour.
    pub lines: Vec<([f32; 3], [f32; 4])>,
}

impl Scene {
    fn push(&mut self, shape: Shape, m: Mat4, color: [f32; 4]) {
        self.instances.push((shape, Instance::new(m, color)));
    }

    /// The scene of `s` with `options`; the ground grid is centred near `focus`.
    pub fn build(s: &Snapshot, options: &ViewOptions, focus: Vec3) -> Scene {
        let mut scene = Scene::default();
        let centre = (focus / GRID_STEP).round() * GRID_STEP;
        scene.push(
            Shape::Quad,
            Mat4::from_scale_rotation_translation(
                Vec3::splat(GRID_STEP * GRID_LINES as f32),
                Quat::IDENTITY,
                Vec3::new(centre.x, -0.002, centre.z),
            ),
            GROUND,
        );
        let half = GRID_STEP * GRID_LINES as f32;
        for k in -GRID_LINES..=GRID_LINES {
            let o = k as f32 * GRID_STEP;
            for (a, b) in [
                (
                    Vec3::new(centre.x + o, 0.0, centre.z - half),
                    Vec3::new(centre.x + o, 0.0, centre.z + half),
                ),
                (
                    Vec3::new(centre.x - half, 0.0, centre.z + o),
                    Vec3::new(centre.x + half, 0.0, centre.z + o),
                ),
            ] {
                scene.lines.push((a.to_array(), GRID));
                scene.lines.push((b.to_array(), GRID));
            }
        }
        if options.bones {
            for (b, p) in s.bodies.iter().enumerate() {
                scene.push(Shape::Bone(b), body_matrix(p), BONE);
            }
        }
        for sole in &s.soles {
            scene.push(
                Shape::Cube,
                Mat4::from_cols(
                    sole.rot.x_axis.extend(0.0),
                    sole.rot.y_axis.extend(0.0),
                    sole.rot.z_axis.extend(0.0),
                    sole.centre.extend(1.0),
                ) * Mat4::from_scale(sole.size),
                SOLE,
            );
        }
        if options.ghost {
            for (b, p) in s.ghost.iter().enumerate() {
                scene.push(Shape::Bone(b), body_matrix(p), GHOST);
            }
        }
        if options.muscles {
            for m in &s.muscles {
                let color = muscle_colour(m.activation, m.passive, options.passive);
                for w in m.points.windows(2) {
                    if let Some(t) = segment(w[0], w[1], MUSCLE_RADIUS) {
                        scene.push(Shape::Cylinder, t, color);
                    }
                }
            }
        }
        if options.contacts {
            for c in &s.contacts {
                let tip = c.cop + c.force * ARROW_M_PER_N;
                let head = (0.06f32).min(0.5 * (tip - c.cop).length());
                let dir = (tip - c.cop).normalize_or_zero();
                if let Some(t) = segment(c.cop, tip - dir * head, 0.010) {
                    scene.push(Shape::Cylinder, t, ARROW);
                }
                if let Some(t) = segment(tip - dir * head, tip, 0.028) {
                    scene.push(Shape::Cone, t, ARROW);
                }
            }
        }
        if options.markers {
            scene.push(
                Shape::Sphere,
                Mat4::from_scale_rotation_translation(Vec3::splat(0.035), Quat::IDENTITY, s.com),
                COM,
            );
            scene.lines.push((s.com.to_array(), COM));
            scene.lines.push(([s.com.x, 0.0, s.com.z], COM));
            if let Some(t) = segment(s.foothold, s.foothold + Vec3::Y * 0.006, 0.07) {
                scene.push(Shape::Cylinder, t, FOOTHOLD);
            }
        }
        scene
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn muscle_colour_follows_activation_and_the_passive_toggle() {
        let close =
            |a: [f32; 4], b: [f32; 3]| a[..3].iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6);
        assert!(close(muscle_colour(0.0, 0.0, false), MUSCLE_RELAXED));
        assert!(close(muscle_colour(1.0, 0.0, false), MUSCLE_ACTIVE));
        assert!(close(muscle_colour(1.0, 0.0, true), MUSCLE_RELAXED));
        assert!(close(muscle_colour(0.0, 2.0, true), MUSCLE_PASSIVE));
        assert!(muscle_colour(0.5, 0.0, false)[0] > MUSCLE_RELAXED[0]);
    }

    #[test]
    fn segments_span_their_end_points() {
        let (a, b) = (Vec3::new(0.1, 0.2, 0.3), Vec3::new(-0.4, 1.0, 0.5));
        let m = segment(a, b, 0.01).unwrap();
        assert!((m.transform_point3(Vec3::ZERO) - a).length() < 1e-6);
        assert!((m.transform_point3(Vec3::Z) - b).length() < 1e-5);
        assert!(segment(a, a, 0.01).is_none());
    }
}
