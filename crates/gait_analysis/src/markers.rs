//! Virtual markers and force platforms of a trajectory, as a gait lab's C3D
//! file ([`crate::c3d`]) would hold them.
//!
//! **Marker set**: the lower-body markers of Vicon's Plug-in Gait (after
//! Davis et al. 1991, Hum Mov Sci 10:575): LASI/RASI (anterior superior
//! iliac spines), LPSI/RPSI (posterior superior iliac spines), LTHI/RTHI
//! (lateral thigh), LKNE/RKNE (lateral femoral epicondyle), LTIB/RTIB
//! (lateral shank), LANK/RANK (lateral malleolus), LHEE/RHEE (posterior
//! calcaneus), LTOE/RTOE (second metatarsal head), placed on the built-in
//! humanoid's bones at the landmarks of `anatomy_builder::generator` (pelvis
//! and foot tables) or, for the thigh and shank, at mid-segment laterally.
//!
//! **Lab frame**: the C3D convention of most labs, z up: C3D (X, Y, Z) = the
//! simulation's (z, x, y), walking along +X, in millimetres.
//!
//! **Force platforms**: two type-2 platforms under the walkway, one per foot
//! (like an instrumented split-belt treadmill), each foot's ground force on
//! its own: the left under Y ∈ [0, 500] mm, the right under [−500, 0], along
//! the whole walk. A platform's frame is the lab's with y and z reversed (z
//! into the ground), its origin at the surface centre; it records the force
//! the foot exerts on it (minus the ground reaction) and the moment of that
//! force about its origin, applied at the foot's centre of pressure.

use crate::Side;
use crate::c3d::{C3dFile, ForcePlatform};
use crate::error::AnalysisError;
use crate::feet::FootContact;
use crate::trajectory::Trajectory;
use glam::DVec3;
use skeleton::{Data, Model, forward_kinematics_positions};

/// A marker: label without side (`ASI`), body without side (`Pelvis`, `Femur`), and the
/// point in the body's link frame as (lateral, up, forward), m (left: +x, right: −x).
const MARKERS: [(&str, &str, [f64; 3]); 8] = [
    ("ASI", "Pelvis", [0.115, 0.015, 0.065]),
    ("PSI", "Pelvis", [0.045, 0.02, -0.085]),
    ("THI", "Femur", [0.06, -0.2, 0.0]),
    ("KNE", "Femur", [0.05, -0.4133, 0.0]),
    ("TIB", "Tibia", [0.05, -0.2, 0.0]),
    ("ANK", "Tibia", [0.04, -0.415, 0.0]),
    ("HEE", "Talus", [0.0, -0.035, -0.079]),
    ("TOE", "Talus", [0.0, -0.035, 0.11]),
];

/// Width of each foot's platform across the walkway, mm.
const PLATFORM_WIDTH_MM: f64 = 500.0;
/// Platform length beyond the first and last foot position, mm.
const PLATFORM_MARGIN_MM: f64 = 1000.0;

/// The simulation's frame (y up) to the C3D lab frame (z up), mm.
fn lab_mm(p: DVec3) -> [f64; 3] {
    [1e3 * p.z, 1e3 * p.x, 1e3 * p.y]
}

/// The markers' labels and body-frame points on `model` (`L`/`R` prefixed).
fn marker_set(model: &Model) -> Result<Vec<(String, usize, DVec3)>, AnalysisError> {
    let mut out = Vec::new();
    for side in Side::BOTH {
        let (prefix, suffix) = if side == Side::Left {
            ("L", "L")
        } else {
            ("R", "R")
        };
        for (label, body, [lat, up, fwd]) in MARKERS {
            let name = if body == "Pelvis" {
                body.to_string()
            } else {
                format!("{body}{suffix}")
            };
            let b = model.body_index(&name).ok_or_else(|| {
                AnalysisError::Input(format!(
                    "the marker set needs a body '{name}' in {}",
                    model.source
                ))
            })?;
            out.push((
                format!("{prefix}{label}"),
                b,
                DVec3::new(side.lateral() * lat, up, fwd),
            ));
        }
    }
    Ok(out)
}

/// The C3D file of `trajectory` on `model`: the marker set's trajectories and
/// the feet's ground forces `feet` (left, right) on one platform each.
pub fn c3d_of(
    model: &Model,
    trajectory: &Trajectory,
    feet: &[FootContact; 2],
) -> Result<C3dFile, AnalysisError> {
    let set = marker_set(model)?;
    let mut data = Data::new(model);
    let points: Vec<Vec<[f32; 3]>> = trajectory
        .q
        .iter()
        .map(|q| {
            forward_kinematics_positions(model, &mut data, q);
            set.iter()
                .map(|(_, b, local)| {
                    lab_mm(data.pose[*b].point_to_parent(*local)).map(|x| x as f32)
                })
                .collect()
        })
        .collect();
    let rate = match trajectory.time.as_slice() {
        [a, b, ..] => (1.0 / (b - a)) as f32,
        _ => {
            return Err(AnalysisError::Input(
                "the C3D export needs at least two frames".into(),
            ));
        }
    };
    // The walkway along X: every root position, with a margin.
    let along: Vec<f64> = trajectory.q.iter().map(|q| 1e3 * q[2]).collect();
    let (x0, x1) = along
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let (x0, x1) = (x0 - PLATFORM_MARGIN_MM, x1 + PLATFORM_MARGIN_MM);
    let (cx, hx, hy) = ((x0 + x1) / 2.0, (x1 - x0) / 2.0, PLATFORM_WIDTH_MM / 2.0);
    let mut platforms = Vec::new();
    let mut labels = Vec::new();
    let mut centres = Vec::new();
    for (k, side) in Side::BOTH.into_iter().enumerate() {
        let cy = side.lateral() * hy;
        // Corners in the platform's quadrants (+x+y, −x+y, −x−y, +x−y); its y is the lab's −Y.
        let corner = |sx: f64, sy: f64| [(cx + sx * hx) as f32, (cy - sy * hy) as f32, 0.0];
        platforms.push(ForcePlatform {
            corners: [
                corner(1.0, 1.0),
                corner(-1.0, 1.0),
                corner(-1.0, -1.0),
                corner(1.0, -1.0),
            ],
            origin: [0.0; 3],
            channels: std::array::from_fn(|i| 6 * k + i),
        });
        centres.push([cx, cy, 0.0]);
        for (c, unit) in [
            ("Fx", "N"),
            ("Fy", "N"),
            ("Fz", "N"),
            ("Mx", "Nmm"),
            ("My", "Nmm"),
            ("Mz", "Nmm"),
        ] {
            labels.push((format!("{c}{}", k + 1), unit.to_string()));
        }
    }
    let analog = (0..trajectory.len())
        .map(|f| {
            let mut row = Vec::with_capacity(12);
            for (k, foot) in feet.iter().enumerate() {
                let g = lab_mm(foot.force[f]).map(|x| x / 1e3);
                // The force on the platform in its frame (lab x, −y, −z): minus the reaction.
                let on = [-g[0], g[1], g[2]];
                let (fp, mm) = if foot.force[f].y > 0.0 {
                    let cop = lab_mm(foot.cop[f]);
                    let r = [
                        cop[0] - centres[k][0],
                        -(cop[1] - centres[k][1]),
                        -(cop[2] - centres[k][2]),
                    ];
                    let m = DVec3::from_array(r).cross(DVec3::from_array(on));
                    (on, m.to_array())
                } else {
                    ([0.0; 3], [0.0; 3])
                };
                row.extend(fp.iter().chain(&mm).map(|x| *x as f32));
            }
            row
        })
        .collect();
    Ok(C3dFile {
        point_labels: set.into_iter().map(|(l, _, _)| l).collect(),
        points,
        rate,
        analog_labels: labels,
        analog,
        platforms,
        software: "gaitnet-rs".into(),
    })
}
