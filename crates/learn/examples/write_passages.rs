//! Writes the planar narrow-passage family of the tests, fixtures/learn/passages_train.json
//! (30 problems, seed 1) and passages_test.json (10 problems, seed 2).
//!
//! ```text
//! cargo run -p piano-learn --example write_passages
//! ```

use piano_learn::plane;
use std::path::PathBuf;

fn main() -> std::io::Result<()> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/learn"));
    std::fs::create_dir_all(&dir)?;
    for (name, seed, count) in [
        ("passages_train.json", 1, 30),
        ("passages_test.json", 2, 10),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, plane::generate(seed, count).to_json() + "\n")?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
