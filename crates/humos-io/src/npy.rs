//! Reading typed arrays out of an npz archive, whatever numeric dtype and
//! memory order numpy wrote them in.

use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

use npyz::npz::NpzArchive;
use npyz::{DType, NpyFile, Order, TypeChar};

use crate::error::LoadErrorKind;

/// An array: its shape and its values in C (row-major) order.
pub(crate) struct Array<T> {
    pub shape: Vec<usize>,
    pub values: Vec<T>,
}

/// An open npz archive.
pub(crate) struct Npz {
    archive: NpzArchive<BufReader<File>>,
}

fn malformed(detail: impl ToString) -> LoadErrorKind {
    LoadErrorKind::Malformed {
        format: "npz",
        detail: detail.to_string(),
    }
}

pub(crate) fn bad_field(field: &str, problem: impl Into<String>) -> LoadErrorKind {
    LoadErrorKind::BadField {
        field: field.into(),
        problem: problem.into(),
    }
}

impl Npz {
    pub fn open(path: &Path) -> Result<Self, LoadErrorKind> {
        let file = File::open(path)?;
        if file.metadata()?.len() == 0 {
            return Err(malformed("the file is empty"));
        }
        let archive = NpzArchive::new(BufReader::new(file)).map_err(malformed)?;
        Ok(Self { archive })
    }

    /// Whether the archive holds `name`.
    pub fn has(&self, name: &str) -> bool {
        self.archive.array_names().any(|n| n == name)
    }

    fn file(&mut self, name: &str) -> Result<Option<NpyFile<impl Read + '_>>, LoadErrorKind> {
        let file = self
            .archive
            .by_name(name)
            .map_err(|e| bad_field(name, format!("cannot be read: {e}")))?;
        if let Some(file) = &file
            && file.uses_pickled_array()
        {
            return Err(bad_field(
                name,
                "is a pickled object array; humos refuses to unpickle (it could run code): \
                 save it as a numeric or string array",
            ));
        }
        Ok(file)
    }

    /// A numeric array as f64 (from any float, int or bool dtype).
    pub fn floats(&mut self, name: &str) -> Result<Option<Array<f64>>, LoadErrorKind> {
        self.numeric(name, |v| v)
    }

    /// A numeric array as f32 (floats rounded; positions are stored at f32).
    ///
    /// float32 arrays (the usual case for vertex sequences) are read straight
    /// into their final buffer, with room for the one float of padding a
    /// [`humos_core::Motion`] appends, so a large file is held once.
    pub fn floats32(&mut self, name: &str) -> Result<Option<Array<f32>>, LoadErrorKind> {
        let is_f32 = match self.file(name)? {
            Some(file) => {
                matches!(file.dtype(), DType::Plain(ty) if ty.type_char() == TypeChar::Float && ty.size_field() == 4)
            }
            None => return Ok(None),
        };
        if !is_f32 {
            return self.numeric(name, |v| v as f32);
        }
        let Some(file) = self.file(name)? else {
            return Ok(None);
        };
        let shape: Vec<usize> = file.shape().iter().map(|&d| d as usize).collect();
        let order = file.order();
        let expected: usize = shape.iter().product();
        let mut values = Vec::with_capacity(expected + 1);
        let reader = file
            .data::<f32>()
            .map_err(|e| bad_field(name, format!("unreadable: {e}")))?;
        for value in reader {
            values.push(
                value.map_err(|e| bad_field(name, format!("truncated or corrupt data: {e}")))?,
            );
        }
        if values.len() != expected {
            return Err(bad_field(
                name,
                format!("holds {} values for shape {shape:?}", values.len()),
            ));
        }
        let values = match order {
            Order::C => values,
            Order::Fortran => fortran_to_c(&values, &shape),
        };
        Ok(Some(Array { shape, values }))
    }

    /// An integer array as i64 (floats with a fraction are refused).
    pub fn integers(&mut self, name: &str) -> Result<Option<Array<i64>>, LoadErrorKind> {
        let Some(array) = self.floats(name)? else {
            return Ok(None);
        };
        let values = array
            .values
            .iter()
            .map(|&v| {
                (v.fract() == 0.0 && v.is_finite() && v.abs() < 9.0e15)
                    .then_some(v as i64)
                    .ok_or_else(|| bad_field(name, format!("holds {v}, expected whole numbers")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Some(Array {
            shape: array.shape,
            values,
        }))
    }

    fn numeric<T>(
        &mut self,
        name: &str,
        convert: impl Fn(f64) -> T,
    ) -> Result<Option<Array<T>>, LoadErrorKind> {
        let Some(file) = self.file(name)? else {
            return Ok(None);
        };
        let shape: Vec<usize> = file.shape().iter().map(|&d| d as usize).collect();
        let order = file.order();
        let DType::Plain(ty) = file.dtype() else {
            return Err(bad_field(
                name,
                "is a structured array, expected a plain numeric array",
            ));
        };
        let read_err =
            |e: std::io::Error| bad_field(name, format!("truncated or corrupt data: {e}"));
        let values: Vec<f64> = match (ty.type_char(), ty.size_field()) {
            (TypeChar::Float, 4) => file
                .into_vec::<f32>()
                .map_err(read_err)?
                .into_iter()
                .map(f64::from)
                .collect(),
            (TypeChar::Float, 8) => file.into_vec::<f64>().map_err(read_err)?,
            (TypeChar::Int, 1) => file
                .into_vec::<i8>()
                .map_err(read_err)?
                .into_iter()
                .map(f64::from)
                .collect(),
            (TypeChar::Int, 2) => file
                .into_vec::<i16>()
                .map_err(read_err)?
                .into_iter()
                .map(f64::from)
                .collect(),
            (TypeChar::Int, 4) => file
                .into_vec::<i32>()
                .map_err(read_err)?
                .into_iter()
                .map(f64::from)
                .collect(),
            (TypeChar::Int, 8) => file
                .into_vec::<i64>()
                .map_err(read_err)?
                .into_iter()
                .map(|v| v as f64)
                .collect(),
            (TypeChar::Uint, 1) => file
                .into_vec::<u8>()
                .map_err(read_err)?
                .into_iter()
                .map(f64::from)
                .collect(),
            (TypeChar::Uint, 2) => file
                .into_vec::<u16>()
                .map_err(read_err)?
                .into_iter()
                .map(f64::from)
                .collect(),
            (TypeChar::Uint, 4) => file
                .into_vec::<u32>()
                .map_err(read_err)?
                .into_iter()
                .map(f64::from)
                .collect(),
            (TypeChar::Uint, 8) => file
                .into_vec::<u64>()
                .map_err(read_err)?
                .into_iter()
                .map(|v| v as f64)
                .collect(),
            (TypeChar::Bool, 1) => file
                .into_vec::<bool>()
                .map_err(read_err)?
                .into_iter()
                .map(|b| f64::from(u8::from(b)))
                .collect(),
            _ => {
                return Err(bad_field(
                    name,
                    format!("has dtype {ty}, expected a float or integer array"),
                ));
            }
        };
        let expected: usize = shape.iter().product();
        if values.len() != expected {
            return Err(bad_field(
                name,
                format!("holds {} values for shape {shape:?}", values.len()),
            ));
        }
        let values = match order {
            Order::C => values,
            Order::Fortran => fortran_to_c(&values, &shape),
        };
        Ok(Some(Array {
            shape,
            values: values.into_iter().map(convert).collect(),
        }))
    }

    /// A string array (numpy `<U` or `S`, 0-d or 1-d) as strings.
    pub fn strings(&mut self, name: &str) -> Result<Option<Vec<String>>, LoadErrorKind> {
        let Some(file) = self.file(name)? else {
            return Ok(None);
        };
        let DType::Plain(ty) = file.dtype() else {
            return Err(bad_field(name, "is a structured array, expected strings"));
        };
        if file.shape().len() > 1 {
            return Err(bad_field(
                name,
                format!(
                    "has shape {:?}, expected a 0-d or 1-d string array",
                    file.shape()
                ),
            ));
        }
        let read_err = |e: std::io::Error| bad_field(name, format!("unreadable strings: {e}"));
        match ty.type_char() {
            TypeChar::UnicodeStr => Ok(Some(file.into_vec::<String>().map_err(read_err)?)),
            TypeChar::ByteStr => Ok(Some(
                file.into_vec::<Vec<u8>>()
                    .map_err(read_err)?
                    .into_iter()
                    .map(|b| {
                        String::from_utf8_lossy(&b)
                            .trim_end_matches('\0')
                            .to_string()
                    })
                    .collect(),
            )),
            _ => Err(bad_field(
                name,
                format!("has dtype {ty}, expected a string array (<U or S)"),
            )),
        }
    }
}

/// Reorders Fortran-ordered values into C order.
fn fortran_to_c<T: Copy + Default>(values: &[T], shape: &[usize]) -> Vec<T> {
    let n = values.len();
    let mut out = vec![T::default(); n];
    let mut index = vec![0usize; shape.len()];
    for (c_pos, slot) in out.iter_mut().enumerate() {
        // Multi-index of C position c_pos, then its Fortran offset.
        let mut rest = c_pos;
        for (axis, &dim) in shape.iter().enumerate().rev() {
            index[axis] = rest % dim.max(1);
            rest /= dim.max(1);
        }
        let mut f_pos = 0;
        let mut stride = 1;
        for (axis, &dim) in shape.iter().enumerate() {
            f_pos += index[axis] * stride;
            stride *= dim;
        }
        *slot = values[f_pos];
    }
    out
}
