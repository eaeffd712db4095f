//! Regenerates the shipped model: `cargo run -p anatomy --example write_model`.
fn main() {
    let path = anatomy::shipped_model_path();
    let model = match anatomy::generator::generate() {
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
