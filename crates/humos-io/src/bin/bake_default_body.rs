//! Rebuilds the default-body asset from the MakeHuman / MPFB2 source folder:
//!
//! ```text
//! cargo run -p humos-io --bin bake_default_body -- ../shared/data/anny assets/default_body/default_body.npz
//! ```
//!
//! See `humos_io::default_body::bake` for what it keeps and how it converts.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [source, output] = &args[..] else {
        eprintln!("usage: bake_default_body <anny source folder> <output .npz>");
        return ExitCode::from(2);
    };
    match humos_io::default_body::bake::bake_to_file(&PathBuf::from(source), &PathBuf::from(output))
    {
        Ok(bytes) => {
            println!("wrote {output} ({bytes} bytes)");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bake_default_body: {e}");
            ExitCode::FAILURE
        }
    }
}
