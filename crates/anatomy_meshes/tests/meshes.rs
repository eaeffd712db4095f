//! The shipped bone meshes (`assets/bones.glb`): current with the generator,
//! readable by the `gltf` crate, and geometrically plausible.

use anatomy::Anatomy;
use anatomy_meshes::{BoneMesh, bone_meshes, shipped_meshes_path, to_glb};
use glam::{Quat, Vec3};
use skeleton::model::Solid;

/// One node of a `.glb` as read back by the `gltf` crate.
struct ReadNode {
    name: String,
    translation: Vec3,
    rotation: Quat,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    indices: Vec<u32>,
}

fn read(bytes: &[u8]) -> Vec<ReadNode> {
    let gltf = gltf::Gltf::from_slice(bytes).expect("a valid glb");
    let blob = gltf.blob.as_deref().expect("a BIN chunk");
    assert_eq!(gltf.meshes().count(), gltf.nodes().count());
    gltf.nodes()
        .map(|node| {
            let (t, r, s) = node.transform().decomposed();
            assert_eq!(s, [1.0; 3]);
            let mesh = node.mesh().expect("every node has a mesh");
            assert_eq!(mesh.primitives().count(), 1);
            let p = mesh.primitives().next().unwrap();
            assert_eq!(p.mode(), gltf::mesh::Mode::Triangles);
            let reader = p.reader(|_| Some(blob));
            ReadNode {
                name: node.name().expect("named node").to_string(),
                translation: Vec3::from_array(t),
                rotation: Quat::from_array(r),
                positions: reader
                    .read_positions()
                    .expect("POSITION")
                    .map(Vec3::from_array)
                    .collect(),
                normals: reader
                    .read_normals()
                    .expect("NORMAL")
                    .map(Vec3::from_array)
                    .collect(),
                indices: reader.read_indices().expect("indices").into_u32().collect(),
            }
        })
        .collect()
}

fn shipped_bytes() -> Vec<u8> {
    std::fs::read(shipped_meshes_path()).expect("assets/bones.glb is shipped")
}

fn generated() -> (Anatomy, Vec<BoneMesh>) {
    let model = Anatomy::shipped().expect("shipped model loads");
    let meshes = bone_meshes(&model.skeleton, "shipped").expect("meshes generate");
    (model, meshes)
}

#[test]
fn shipped_file_is_current() {
    let (_, meshes) = generated();
    let shipped = read(&shipped_bytes());
    let fresh = read(&to_glb(&meshes).unwrap());
    assert_eq!(shipped.len(), fresh.len());
    for (a, b) in shipped.iter().zip(&fresh) {
        assert_eq!(a.name, b.name);
        assert!(
            a.translation.abs_diff_eq(b.translation, 1e-6),
            "{}: node moved",
            a.name
        );
        assert!(
            a.rotation.abs_diff_eq(b.rotation, 1e-6),
            "{}: node turned",
            a.name
        );
        assert_eq!(a.indices, b.indices, "{}: topology changed", a.name);
        assert_eq!(a.positions.len(), b.positions.len(), "{}", a.name);
        let same =
            |x: &[Vec3], y: &[Vec3], eps| x.iter().zip(y).all(|(p, q)| p.abs_diff_eq(*q, eps));
        assert!(
            same(&a.positions, &b.positions, 1e-6),
            "{}: positions changed; rerun the write_meshes example",
            a.name
        );
        assert!(
            same(&a.normals, &b.normals, 1e-5),
            "{}: normals changed; rerun the write_meshes example",
            a.name
        );
    }
}

#[test]
fn container_layout() {
    let bytes = shipped_bytes();
    let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(word(4), 2);
    assert_eq!(word(8), bytes.len());
    let json = word(12);
    assert_eq!(&bytes[16..20], b"JSON");
    assert_eq!(json % 4, 0);
    assert_eq!(&bytes[20 + json + 4..20 + json + 8], b"BIN\0");
    assert_eq!(20 + json + 8 + word(20 + json), bytes.len());
    assert!(bytes.len() < 1_000_000, "{} bytes", bytes.len());
}

#[test]
fn shipped_meshes_are_plausible() {
    let (model, _) = generated();
    let nodes = read(&shipped_bytes());
    let skel = &model.skeleton;
    assert_eq!(nodes.len(), 23);
    let names: Vec<&str> = nodes.iter().map(|n| n.name.as_str()).collect();
    let bodies: Vec<&str> = skel.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, bodies);
    let (mut low, mut high) = (f32::INFINITY, f32::NEG_INFINITY);
    let mut triangles = 0;
    for (b, node) in nodes.iter().enumerate() {
        let body = &skel.bodies[b];
        triangles += node.indices.len() / 3;
        assert!(
            node.indices.len() % 3 == 0 && node.indices.len() >= 300,
            "{}: {} indices",
            node.name,
            node.indices.len()
        );
        assert!(
            node.indices
                .iter()
                .all(|&i| (i as usize) < node.positions.len()),
            "{}: index out of range",
            node.name
        );
        assert_eq!(node.normals.len(), node.positions.len());
        assert!(
            node.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4),
            "{}: normals not unit",
            node.name
        );
        // The triangles wind outwards (positive enclosed volume) and the
        // vertex normals agree with the faces around them.
        let tri = |t: &[u32]| {
            t.iter()
                .map(|&i| node.positions[i as usize])
                .collect::<Vec<Vec3>>()
        };
        let volume: f32 = node
            .indices
            .chunks(3)
            .map(|t| {
                let v = tri(t);
                v[0].dot(v[1].cross(v[2])) / 6.0
            })
            .sum();
        assert!(volume > 0.0, "{}: enclosed volume {volume} m³", node.name);
        for t in node.indices.chunks(3) {
            let v = tri(t);
            let face = (v[1] - v[0]).cross(v[2] - v[0]);
            assert!(
                t.iter().all(|&i| node.normals[i as usize].dot(face) >= 0.0),
                "{}: normal against its face",
                node.name
            );
        }
        // Every vertex lies within the segment's reach from its joint: the
        // farthest child joint or corner of the body's solid or contact boxes.
        let mut reach: f64 = (0..skel.nbodies())
            .filter(|&c| skel.bodies[c].parent == Some(b))
            .map(|c| skel.bodies[c].placement.pos.length())
            .fold(0.0, f64::max);
        if let Some((Solid::Box { size }, pose)) = body.solid {
            reach = reach.max(pose.pos.length() + 0.5 * glam::DVec3::from_array(size).length());
        }
        for c in &body.contact_boxes {
            reach = reach.max(c.corners().iter().map(|p| p.length()).fold(0.0, f64::max));
        }
        let farthest = node
            .positions
            .iter()
            .map(|p| p.length())
            .fold(0.0, f32::max);
        assert!(
            farthest <= reach as f32 + 0.01,
            "{}: vertex {farthest} m from the joint, segment reach {reach} m",
            node.name
        );
        // The mesh is not a speck: its extent is at least a third of the reach.
        let (lo, hi) = node
            .positions
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        assert!(
            (hi - lo).max_element() >= reach as f32 / 3.0,
            "{}: extent {:?} for reach {reach}",
            node.name,
            hi - lo
        );
        for p in &node.positions {
            let y = (node.rotation * *p + node.translation).y;
            low = low.min(y);
            high = high.max(y);
        }
    }
    assert!(
        (high - low - 1.687).abs() < 0.05,
        "skeleton height {} m",
        high - low
    );
    assert!(low.abs() < 0.01, "soles at {low} m");
    assert!(
        (2_000..60_000).contains(&triangles),
        "{triangles} triangles"
    );
}
