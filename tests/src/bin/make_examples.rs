//! Writes the example motions of `examples/motions/` (see
//! `humos_tests::example_motions`): `cargo run -p humos-tests --bin make_examples`.
//! The files are deterministic: running this again rewrites identical bytes.

use std::process::ExitCode;

use humos_tests::example_motions::{examples, motions_dir, vertex_npz_bytes};

fn main() -> ExitCode {
    let dir = motions_dir();
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("creating {}: {e}", dir.display());
        return ExitCode::FAILURE;
    }
    let (body, examples) = examples();
    for example in &examples {
        let path = dir.join(example.file);
        let written = vertex_npz_bytes(&body, &example.track)
            .and_then(|bytes| std::fs::write(&path, &bytes).map(|()| bytes.len()));
        match written {
            Ok(len) => println!("{} ({len} bytes): {}", path.display(), example.about),
            Err(e) => {
                eprintln!("writing {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
