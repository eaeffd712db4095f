//! Triangle meshes the renderer draws: the bone meshes of `assets/bones.glb`
//! (one per body, in its link frame, m; written by `anatomy_meshes::glb`) and unit
//! primitives (cylinder, sphere, cone, box, ground quad) placed by instance transforms.

use crate::error::ViewerError;
use std::f32::consts::TAU;
use std::path::Path;

/// An indexed triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions, m.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals.
    pub normals: Vec<[f32; 3]>,
    /// Triangles (counter-clockwise seen from outside).
    pub indices: Vec<u32>,
}

/// Loads the bone meshes of `path` for the bodies `body_names`, in that
/// order: each body's mesh is the glTF mesh of the node named as the body.
/// A body without a node is an error naming the file and the body.
pub fn load_bone_meshes(path: &Path, body_names: &[String]) -> Result<Vec<MeshData>, ViewerError> {
    let bytes = std::fs::read(path).map_err(|source| ViewerError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_bone_meshes(&bytes, &path.display().to_string(), body_names)
}

/// The meshes of the named bodies from `.glb` bytes; `file` names them in errors.
pub fn parse_bone_meshes(
    bytes: &[u8],
    file: &str,
    body_names: &[String],
) -> Result<Vec<MeshData>, ViewerError> {
    let gltf = gltf::Gltf::from_slice(bytes).map_err(|source| ViewerError::Gltf {
        file: file.to_string(),
        source,
    })?;
    let blob = gltf
        .blob
        .as_deref()
        .ok_or_else(|| ViewerError::NoBinaryChunk {
            file: file.to_string(),
        })?;
    body_names
        .iter()
        .map(|name| {
            let bad = |message: String| ViewerError::BoneMesh {
                file: file.to_string(),
                body: name.clone(),
                message,
            };
            let node = gltf
                .nodes()
                .find(|n| n.name() == Some(name))
                .ok_or_else(|| bad("no node of that name".into()))?;
            let mesh = node
                .mesh()
                .ok_or_else(|| bad("its node has no mesh".into()))?;
            let mut out = MeshData::default();
            for p in mesh.primitives() {
                let reader = p.reader(|_| Some(blob));
                let base = out.positions.len() as u32;
                let positions: Vec<[f32; 3]> = reader
                    .read_positions()
                    .ok_or_else(|| bad("no POSITION".into()))?
                    .collect();
                let normals: Vec<[f32; 3]> = reader
                    .read_normals()
                    .ok_or_else(|| bad("no NORMAL".into()))?
                    .collect();
                if normals.len() != positions.len() {
                    return Err(bad(format!(
                        "{} normals for {} positions",
                        normals.len(),
                        positions.len()
                    )));
                }
                let indices = reader
                    .read_indices()
                    .ok_or_else(|| bad("no indices".into()))?
                    .into_u32();
                out.indices.extend(indices.map(|i| base + i));
                out.positions.extend(positions);
                out.normals.extend(normals);
            }
            if let Some(bad_index) = out
                .indices
                .iter()
                .find(|&&i| i as usize >= out.positions.len())
            {
                return Err(bad(format!(
                    "index {bad_index} out of {} vertices",
                    out.positions.len()
                )));
            }
            Ok(out)
        })
        .collect()
}

/// Sides of the round primitives.
const SIDES: usize = 14;

/// Unit cylinder: radius 1 about +z, from z = 0 to z = 1, with caps.
pub fn cylinder() -> MeshData {
    let mut m = MeshData::default();
    for k in 0..=SIDES {
        let (s, c) = (k as f32 / SIDES as f32 * TAU).sin_cos();
        for z in [0.0, 1.0] {
            m.positions.push([c, s, z]);
            m.normals.push([c, s, 0.0]);
        }
    }
    for k in 0..SIDES as u32 {
        let (a, b) = (2 * k, 2 * k + 2);
        m.indices.extend([a, b, a + 1, a + 1, b, b + 1]);
    }
    for (z, n) in [(0.0, -1.0), (1.0, 1.0)] {
        let centre = m.positions.len() as u32;
        m.positions.push([0.0, 0.0, z]);
        m.normals.push([0.0, 0.0, n]);
        for k in 0..SIDES {
            let (s, c) = (k as f32 / SIDES as f32 * TAU).sin_cos();
            m.positions.push([c, s, z]);
            m.normals.push([0.0, 0.0, n]);
        }
        for k in 0..SIDES as u32 {
            let (a, b) = (centre + 1 + k, centre + 1 + (k + 1) % SIDES as u32);
            if n > 0.0 {
                m.indices.extend([centre, a, b])
            } else {
                m.indices.extend([centre, b, a])
            }
        }
    }
    m
}

/// Unit cone: base of radius 1 at z = 0, apex at z = 1.
pub fn cone() -> MeshData {
    let mut m = MeshData::default();
    let slope = std::f32::consts::FRAC_1_SQRT_2;
    for k in 0..SIDES {
        let (s, c) = (k as f32 / SIDES as f32 * TAU).sin_cos();
        m.positions.extend([[c, s, 0.0], [0.0, 0.0, 1.0]]);
        m.normals.extend([[c * slope, s * slope, slope]; 2]);
    }
    for k in 0..SIDES as u32 {
        let (a, b) = (2 * k, 2 * ((k + 1) % SIDES as u32));
        m.indices.extend([a, b, a + 1]);
    }
    let centre = m.positions.len() as u32;
    m.positions.push([0.0, 0.0, 0.0]);
    m.normals.push([0.0, 0.0, -1.0]);
    for k in 0..SIDES as u32 {
        m.indices
            .extend([centre, 2 * ((k + 1) % SIDES as u32), 2 * k]);
    }
    m
}

/// Unit sphere (radius 1) as a latitude–longitude mesh.
pub fn sphere() -> MeshData {
    let mut m = MeshData::default();
    let rings = SIDES / 2;
    for i in 0..=rings {
        let (st, ct) = (i as f32 / rings as f32 * std::f32::consts::PI).sin_cos();
        for k in 0..=SIDES {
            let (s, c) = (k as f32 / SIDES as f32 * TAU).sin_cos();
            let p = [st * c, ct, st * s];
            m.positions.push(p);
            m.normals.push(p);
        }
    }
    let row = SIDES as u32 + 1;
    for i in 0..rings as u32 {
        for k in 0..SIDES as u32 {
            let (a, b) = (i * row + k, (i + 1) * row + k);
            m.indices.extend([a, a + 1, b, a + 1, b + 1, b]);
        }
    }
    m
}

/// Unit cube, x, y, z ∈ [−½, ½], with flat faces.
pub fn cube() -> MeshData {
    let mut m = MeshData::default();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut n = [0.0f32; 3];
            n[axis] = sign;
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = m.positions.len() as u32;
            for (du, dv) in [(-0.5f32, -0.5f32), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
                let mut p = [0.0f32; 3];
                p[axis] = 0.5 * sign;
                p[u] = du;
                p[v] = dv;
                m.positions.push(p);
                m.normals.push(n);
            }
            // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
            let quad = if sign > 0.0 {
                [0, 1, 2, 0, 2, 3]
            } else {
                [0, 2, 1, 0, 3, 2]
            };
            m.indices.extend(quad.iter().map(|k| base + k));
        }
    }
    m
}

/// Unit square in the ground plane, x, z ∈ [−1, 1], normal +y.
pub fn quad() -> MeshData {
    MeshData {
        positions: vec![
            [-1.0, 0.0, -1.0],
            [1.0, 0.0, -1.0],
            [1.0, 0.0, 1.0],
            [-1.0, 0.0, 1.0],
        ],
        normals: vec![[0.0, 1.0, 0.0]; 4],
        indices: vec![0, 2, 1, 0, 3, 2],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// Every triangle of a closed primitive faces away from its centroid axis.
    fn outward(m: &MeshData, centre: impl Fn(Vec3) -> Vec3) {
        for t in m.indices.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(m.positions[t[k] as usize]));
            let n = (b - a).cross(c - a);
            if n.length() < 1e-6 {
                continue;
            }
            let mid = (a + b + c) / 3.0;
            assert!(
                n.dot(mid - centre(mid)) > 0.0,
                "triangle {t:?} faces inwards"
            );
        }
    }

    #[test]
    fn primitives_are_closed_and_wind_outwards() {
        outward(&cylinder(), |p| Vec3::new(0.0, 0.0, p.z.clamp(0.01, 0.99)));
        outward(&sphere(), |_| Vec3::ZERO);
        outward(&cone(), |_| Vec3::new(0.0, 0.0, 0.25));
        outward(&cube(), |_| Vec3::ZERO);
        for m in [cylinder(), sphere(), cone(), cube(), quad()] {
            assert_eq!(m.positions.len(), m.normals.len());
            assert!(m.indices.iter().all(|&i| (i as usize) < m.positions.len()));
        }
        // The ground quad faces up.
        let q = quad();
        let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(q.positions[q.indices[k] as usize]));
        assert!((b - a).cross(c - a).y > 0.0);
    }

    #[test]
    fn shipped_bone_meshes_load_for_every_body() {
        let a = anatomy::Anatomy::shipped().unwrap();
        let names: Vec<String> = a.skeleton.bodies.iter().map(|b| b.name.clone()).collect();
        let meshes = load_bone_meshes(&anatomy_meshes::shipped_meshes_path(), &names).unwrap();
        assert_eq!(meshes.len(), names.len());
        assert!(meshes.iter().all(|m| m.indices.len() >= 36));
        let err = load_bone_meshes(
            &anatomy_meshes::shipped_meshes_path(),
            &["Tail".to_string()],
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("bones.glb") && err.contains("'Tail'"), "{err}");
    }
}
