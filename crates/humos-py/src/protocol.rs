//! `humos.Protocol`: the core [`Protocol`] presets and overrides.

use humos_core::Protocol;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::error::{ProtocolError, core_error};

/// Names accepted as overrides, as the CLI's JSON `protocol` object names them.
pub const OVERRIDES: [&str; 13] = [
    "eval_fps",
    "mass_kg",
    "gravity_m_s2",
    "ground_band_m",
    "contact_height_m",
    "contact_displacement_m",
    "foot_contact_height_m",
    "pressure_points",
    "pressure_seed",
    "pressure_alpha",
    "pressure_gamma",
    "cop_min_pressure",
    "gmof_rho",
];

/// A metric protocol: a preset (`"humos"`, `"exact"`) with overrides.
#[pyclass(name = "Protocol", module = "humos", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyProtocol(pub Protocol);

/// The protocol `protocol` (a name or a `Protocol`) names, with `overrides`
/// applied and validated.
pub fn build(
    protocol: &Bound<'_, PyAny>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<Protocol> {
    let mut p = if let Ok(name) = protocol.cast::<PyString>() {
        Protocol::from_name(&name.to_cow()?).map_err(|e| core_error(e.into()))?
    } else if let Ok(p) = protocol.extract::<PyProtocol>() {
        p.0
    } else {
        return Err(ProtocolError::new_err(format!(
            "protocol must be a name (one of: {}) or a humos.Protocol, got {}",
            Protocol::PRESETS.join(", "),
            protocol.get_type().name()?
        )));
    };
    if let Some(overrides) = overrides {
        for (key, value) in overrides.iter() {
            let key: String = key.extract()?;
            apply(&mut p, &key, &value)?;
        }
    }
    p.validate().map_err(|e| core_error(e.into()))?;
    Ok(p)
}

fn apply(p: &mut Protocol, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
    let float = || -> PyResult<f64> {
        value
            .extract::<f64>()
            .map_err(|_| ProtocolError::new_err(format!("override {key} must be a number")))
    };
    match key {
        "eval_fps" => {
            p.eval_fps = if value.is_none() {
                None
            } else {
                Some(float()?)
            };
        }
        "mass_kg" => p.mass_kg = float()?,
        "gravity_m_s2" => p.gravity_m_s2 = float()?,
        "ground_band_m" => p.ground_band_m = float()?,
        "contact_height_m" => p.contact_height_m = float()?,
        "contact_displacement_m" => p.contact_displacement_m = float()?,
        "foot_contact_height_m" => p.foot_contact_height_m = float()?,
        "pressure_points" => {
            p.pressure_points = value.extract().map_err(|_| {
                ProtocolError::new_err("override pressure_points must be a positive integer")
            })?;
        }
        "pressure_seed" => {
            p.pressure_seed = value.extract().map_err(|_| {
                ProtocolError::new_err("override pressure_seed must be a non-negative integer")
            })?;
        }
        "pressure_alpha" => p.pressure_alpha = float()?,
        "pressure_gamma" => p.pressure_gamma = float()?,
        "cop_min_pressure" => p.cop_min_pressure = float()?,
        "gmof_rho" => p.gmof_rho = float()?,
        _ => {
            return Err(ProtocolError::new_err(format!(
                "unknown override {key:?}; expected one of: {}",
                OVERRIDES.join(", ")
            )));
        }
    }
    Ok(())
}

#[pymethods]
impl PyProtocol {
    /// `Protocol(name="humos", **overrides)`: a preset with parameters
    /// overridden (units: metres, seconds, kilograms; see `to_dict`).
    #[new]
    #[pyo3(signature = (name = None, **overrides))]
    fn new(
        py: Python<'_>,
        name: Option<&Bound<'_, PyAny>>,
        overrides: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let default = PyString::new(py, "humos");
        build(name.unwrap_or(default.as_any()), overrides).map(Self)
    }

    /// The authors' code, quirks included (20 fps, `g - a_z` ZMP denominator).
    #[staticmethod]
    fn humos() -> Self {
        Self(Protocol::humos())
    }

    /// The quirks fixed (source rate, textbook ZMP, watertight parts).
    #[staticmethod]
    fn exact() -> Self {
        Self(Protocol::exact())
    }

    /// The preset this protocol started from.
    #[getter]
    fn name(&self) -> &'static str {
        self.0.name
    }

    /// Every parameter, keyed as in the CLI's JSON `protocol` object.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.0;
        let d = PyDict::new(py);
        d.set_item("name", p.name)?;
        d.set_item("eval_fps", p.eval_fps)?;
        d.set_item("mass_kg", p.mass_kg)?;
        d.set_item("gravity_m_s2", p.gravity_m_s2)?;
        d.set_item("ground_band_m", p.ground_band_m)?;
        d.set_item("contact_height_m", p.contact_height_m)?;
        d.set_item("contact_displacement_m", p.contact_displacement_m)?;
        d.set_item("foot_contact_height_m", p.foot_contact_height_m)?;
        d.set_item("pressure_points", p.pressure_points)?;
        d.set_item("pressure_seed", p.pressure_seed)?;
        d.set_item("pressure_alpha", p.pressure_alpha)?;
        d.set_item("pressure_gamma", p.pressure_gamma)?;
        d.set_item("cop_min_pressure", p.cop_min_pressure)?;
        d.set_item("gmof_rho", p.gmof_rho)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Protocol({:?}, eval_fps={:?}, mass_kg={}, pressure_points={})",
            self.0.name, self.0.eval_fps, self.0.mass_kg, self.0.pressure_points
        )
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.0 == other.0
    }
}
