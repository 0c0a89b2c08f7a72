//! Writing npz archives deterministically: deflate, and a fixed timestamp
//! on every member, so the same arrays always give the same bytes (the baked
//! default body is compared byte for byte with a rebuild).

use std::io::{Seek, Write};

use npyz::WriterBuilder;
use npyz::npz::NpzWriter;

/// Member options: deflate at level 9, timestamp 1980-01-01 00:00.
fn options() -> npyz::zip::write::FileOptions {
    npyz::zip::write::FileOptions::default()
        .compression_method(npyz::zip::CompressionMethod::Deflated)
        .compression_level(Some(9))
        .last_modified_time(npyz::zip::DateTime::default())
}

/// An npz archive being written to `W`.
pub(crate) struct NpzOut<W: Write + Seek> {
    writer: NpzWriter<W>,
}

impl<W: Write + Seek> NpzOut<W> {
    /// An empty archive writing to `sink`.
    pub(crate) fn new(sink: W) -> Self {
        Self {
            writer: NpzWriter::new(sink),
        }
    }

    /// Adds a C-ordered array of `shape` (empty for a scalar).
    pub(crate) fn array<T: npyz::AutoSerialize + Copy>(
        &mut self,
        name: &str,
        shape: &[usize],
        data: &[T],
    ) -> std::io::Result<()> {
        let shape: Vec<u64> = shape.iter().map(|&d| d as u64).collect();
        let mut w = self
            .writer
            .array::<T>(name, options())?
            .default_dtype()
            .shape(&shape)
            .begin_nd()?;
        w.extend(data.iter().copied())?;
        w.finish()
    }

    /// Adds a 1-d numpy unicode (`<U`) string array.
    pub(crate) fn strings(&mut self, name: &str, data: &[String]) -> std::io::Result<()> {
        let width = data
            .iter()
            .map(|s| s.chars().count())
            .max()
            .unwrap_or(1)
            .max(1);
        let dtype = npyz::DType::Plain(
            format!("<U{width}")
                .parse()
                .map_err(|e| std::io::Error::other(format!("{e}")))?,
        );
        let mut w = self
            .writer
            .array::<str>(name, options())?
            .dtype(dtype)
            .shape(&[data.len() as u64])
            .begin_nd()?;
        for s in data {
            w.push(s.as_str())?;
        }
        w.finish()
    }

    /// Writes the archive's directory and returns the sink.
    pub(crate) fn finish(self) -> std::io::Result<W> {
        let mut writer = self.writer;
        writer.zip_writer().finish().map_err(std::io::Error::other)
    }
}
