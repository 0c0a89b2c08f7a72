//! Writes a folder of test sequences for timing `humos eval` on a batch:
//!
//! ```sh
//! cargo run --release -p humos-cli --example make_batch -- DIR 1000
//! ```
//!
//! Nine in ten files are npz vertex sequences made from
//! `examples/motions/*.npz` (stand, float, sink, slide in turn), each
//! shifted by its own small offset (x by up to 1 m, z by -3..+3 mm) so that
//! no two files are alike; one in ten is a copy of the bundled CMU walk
//! (`examples/mocap/cmu_07_01_walk.bvh`), which drives the default body.
//! Files go into ten subfolders (`DIR/batch_00/` ...), named by index, so
//! the batch also exercises the folder walk. Deterministic.

use std::fs::File;
use std::io::{BufReader, BufWriter};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use npyz::WriterBuilder;
use npyz::npz::{NpzArchive, NpzWriter};

/// One example motion held in memory.
struct Example {
    vertices: (Vec<u64>, Vec<f32>),
    joints: (Vec<u64>, Vec<f32>),
    faces: (Vec<u64>, Vec<i64>),
    parts: (Vec<u64>, Vec<i64>),
    joint_names: (Vec<u64>, Vec<String>),
    fps: f64,
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("make_batch: {err:#}");
            ExitCode::from(2)
        }
    }
}

fn run() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let (Some(dir), Some(count)) = (args.next(), args.next()) else {
        bail!("usage: make_batch DIR COUNT");
    };
    let dir = PathBuf::from(dir);
    let count: usize = count.parse().context("COUNT is not a whole number")?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let examples: Vec<Example> = ["stand", "float", "sink", "slide"]
        .iter()
        .map(|name| read_example(&root.join(format!("examples/motions/{name}.npz"))))
        .collect::<anyhow::Result<_>>()?;
    let walk = root.join("examples/mocap/cmu_07_01_walk.bvh");
    for i in 0..count {
        let sub = dir.join(format!("batch_{:02}", i % 10));
        std::fs::create_dir_all(&sub).with_context(|| format!("creating {}", sub.display()))?;
        if i % 10 == 9 {
            let to = sub.join(format!("seq_{i:05}.bvh"));
            std::fs::copy(&walk, &to).with_context(|| format!("writing {}", to.display()))?;
        } else {
            let example = &examples[i % examples.len()];
            let dx = (i % 100) as f32 * 0.01;
            let dz = ((i % 7) as f32 - 3.0) * 0.001;
            let to = sub.join(format!("seq_{i:05}.npz"));
            write_variant(example, dx, dz, &to)
                .with_context(|| format!("writing {}", to.display()))?;
        }
    }
    println!("wrote {count} sequences under {}", dir.display());
    Ok(())
}

fn read_example(path: &Path) -> anyhow::Result<Example> {
    let mut npz = NpzArchive::open(path).with_context(|| format!("reading {}", path.display()))?;
    let fps: Vec<f64> = read(&mut npz, "fps")?.1;
    Ok(Example {
        vertices: read(&mut npz, "vertices")?,
        joints: read(&mut npz, "joints")?,
        faces: read(&mut npz, "faces")?,
        parts: read(&mut npz, "parts")?,
        joint_names: read(&mut npz, "joint_names")?,
        fps: fps.first().copied().context("empty fps")?,
    })
}

fn read<T: npyz::Deserialize>(
    npz: &mut NpzArchive<BufReader<File>>,
    key: &str,
) -> anyhow::Result<(Vec<u64>, Vec<T>)> {
    let array = npz.by_name(key)?.with_context(|| format!("no {key}"))?;
    let shape = array.shape().to_vec();
    Ok((shape, array.into_vec()?))
}

fn write_variant(example: &Example, dx: f32, dz: f32, to: &Path) -> anyhow::Result<()> {
    let shift = |flat: &[f32]| -> Vec<f32> {
        flat.chunks_exact(3)
            .flat_map(|p| [p[0] + dx, p[1], p[2] + dz])
            .collect()
    };
    let mut out = NpzWriter::create(to)?;
    put(
        &mut out,
        "vertices",
        &example.vertices.0,
        shift(&example.vertices.1),
    )?;
    put(
        &mut out,
        "joints",
        &example.joints.0,
        shift(&example.joints.1),
    )?;
    put(&mut out, "faces", &example.faces.0, example.faces.1.clone())?;
    put(&mut out, "parts", &example.parts.0, example.parts.1.clone())?;
    put(&mut out, "fps", &[], vec![example.fps])?;
    let (shape, names) = &example.joint_names;
    let width = names.iter().map(|n| n.chars().count()).max().unwrap_or(1);
    let unicode: npyz::TypeStr = format!("<U{width}").parse()?;
    let mut writer = out
        .array::<str>("joint_names", Default::default())?
        .dtype(npyz::DType::Plain(unicode))
        .shape(shape)
        .begin_nd()?;
    for name in names {
        writer.push(name)?;
    }
    writer.finish()?;
    out.zip_writer().finish()?;
    Ok(())
}

fn put<T: npyz::AutoSerialize>(
    out: &mut NpzWriter<BufWriter<File>>,
    name: &str,
    shape: &[u64],
    data: Vec<T>,
) -> anyhow::Result<()> {
    let mut writer = out
        .array::<T>(name, Default::default())?
        .default_dtype()
        .shape(shape)
        .begin_nd()?;
    writer.extend(data)?;
    writer.finish()?;
    Ok(())
}
