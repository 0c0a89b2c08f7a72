//! Height, body volume and mass of the default body at a few shapes:
//! `cargo run --release -p humos-io --example default_body_shapes`.

use humos_core::body::BodyShape;
use humos_core::mass::MassModel;
use humos_core::volume::CapFan;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seg = humos_io::default_body::segmentation()?;
    println!(
        "gender muscle weight height | height_m volume_m3 (complete fan) volume_m3 (humos fan) mass_kg"
    );
    for [gender, muscle, weight, height] in [
        [0.0, 0.0, 0.0, 0.0],
        [0.5, 0.5, 0.5, 0.5],
        [1.0, 1.0, 1.0, 1.0],
        [0.0, 0.5, 0.0, 0.0],
        [1.0, 0.5, 1.0, 1.0],
        [0.5, 0.5, 0.5, 0.0],
        [0.5, 0.5, 0.5, 1.0],
        [0.0, 0.5, 0.5, 0.5],
        [1.0, 0.5, 0.5, 0.5],
        [1.0, 1.0, 0.0, 0.5],
    ] {
        let shape = BodyShape {
            gender,
            muscle,
            weight,
            height,
        };
        let body = humos_io::default_body::shaped(&shape)?;
        let complete = MassModel::new(&body.vertices, &seg, CapFan::Complete, 72.4)?;
        let humos = MassModel::new(&body.vertices, &seg, CapFan::OmitClosingTriangle, 72.4)?;
        println!(
            "{gender} {muscle} {weight} {height} | {:.3} {:.4} {:.4} {}",
            body.height_m(),
            complete.body_volume_m3(),
            humos.body_volume_m3(),
            humos.mass_kg()
        );
    }
    Ok(())
}
