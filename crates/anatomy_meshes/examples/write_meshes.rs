//! Regenerates the shipped bone meshes `assets/bones.glb` from the shipped
//! model: `cargo run -p anatomy_meshes --release --example write_meshes`.
fn main() {
    if let Err(e) = run() {
        eprintln!("{e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let model = anatomy::Anatomy::shipped()?;
    let meshes = anatomy_meshes::bone_meshes(
        &model.skeleton,
        &anatomy::shipped_model_path().display().to_string(),
    )?;
    let path = anatomy_meshes::shipped_meshes_path();
    anatomy_meshes::write_glb(&meshes, &path)?;
    let triangles: usize = meshes.iter().map(anatomy_meshes::BoneMesh::triangles).sum();
    println!(
        "wrote {} ({} meshes, {triangles} triangles)",
        path.display(),
        meshes.len()
    );
    Ok(())
}
