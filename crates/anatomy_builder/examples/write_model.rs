//! Regenerates the shipped model: `cargo run -p anatomy_builder --example write_model`.
//! With `-- --rigid-tendons PATH` it writes the rigid-tendon variant
//! (`anatomy_builder::generator::rigid_tendon_law`) to PATH instead.
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (law, path) = match args.as_slice() {
        [] => (
            anatomy_builder::generator::shipped_law(),
            anatomy::shipped_model_path(),
        ),
        [flag, path] if flag == "--rigid-tendons" => {
            (anatomy_builder::generator::rigid_tendon_law(), path.into())
        }
        _ => {
            eprintln!("usage: write_model [--rigid-tendons PATH]");
            std::process::exit(2);
        }
    };
    let model = match anatomy_builder::generator::generate_with(&law) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("cannot generate the model: {e}");
            std::process::exit(1);
        }
    };
    if let Err(e) = std::fs::write(&path, model.to_json()) {
        eprintln!("cannot write {}: {e}", path.display());
        std::process::exit(1);
    }
    println!("wrote {}", path.display());
}
