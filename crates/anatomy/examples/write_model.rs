//! Regenerates the shipped model: `cargo run -p anatomy --example write_model`.
fn main() {
    let path = anatomy::shipped_model_path();
    let text = anatomy::generator::generate().to_json();
    if let Err(e) = std::fs::write(&path, text) {
        eprintln!("cannot write {}: {e}", path.display());
        std::process::exit(1);
    }
    println!("wrote {}", path.display());
}
