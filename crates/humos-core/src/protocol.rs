//! Every parameter of the metrics in one value, with the two named presets of
//! METRICS.md: `humos` (the authors' code, quirks included, so numbers compare
//! with theirs) and `exact` (the quirks fixed).
//!
//! Overriding a parameter is plain struct update syntax:
//! ```
//! use humos_core::Protocol;
//! let heavy = Protocol { mass_kg: 90.0, ..Protocol::humos() };
//! assert_eq!(heavy.name, "humos");
//! assert!(heavy.validate().is_ok());
//! ```

use crate::volume::CapFan;

/// Why a protocol cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ProtocolError {
    /// No preset has this name.
    #[error("unknown protocol {name:?}; expected one of: humos, exact")]
    Unknown {
        /// The name asked for.
        name: String,
    },
    /// A parameter is out of its range.
    #[error("protocol parameter {parameter} = {value}: {expected}")]
    Parameter {
        /// The field's name.
        parameter: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

/// Which ZMP denominator (METRICS.md 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZmpDenominator {
    /// The authors' code: `D = m (g - a_Gz) + 1e-6` (a sign slip, kept for
    /// comparability).
    AuthorsCode,
    /// The textbook form `D = m (g + a_Gz)`.
    Textbook,
}

/// All parameters of the metrics. Units: metres, seconds, kilograms.
#[derive(Debug, Clone, PartialEq)]
pub struct Protocol {
    /// Preset this protocol started from (`humos` or `exact`), recorded in outputs.
    pub name: &'static str,
    /// Rate the metrics are evaluated at (frames per second); `None` keeps the
    /// source rate. `humos`: 20.
    pub eval_fps: Option<f64>,
    /// Total body mass m (kg). Default 72.4.
    pub mass_kg: f64,
    /// Gravity g (m/s^2). Default 9.8.
    pub gravity_m_s2: f64,
    /// ZMP denominator form.
    pub zmp_denominator: ZmpDenominator,
    /// How part caps are closed for the volumes.
    pub cap_fan: CapFan,
    /// Frames with |z_min| at most this are neither penetrating nor floating (m). 0.005.
    pub ground_band_m: f64,
    /// Contact vertices are lower than this (m). 0.05.
    pub contact_height_m: f64,
    /// ... and move less than this per evaluated frame (m). 0.02.
    pub contact_displacement_m: f64,
    /// A foot point is in contact below this height in both frames (m). 0.015.
    pub foot_contact_height_m: f64,
    /// Number of pressure sample points N_p. 20000.
    pub pressure_points: usize,
    /// Seed of the surface sampling (any fixed value gives reproducible results).
    pub pressure_seed: u64,
    /// Pressure slope below ground, alpha (1/m). 100.
    pub pressure_alpha: f64,
    /// Pressure decay above ground, gamma (1/m). 30 (the authors' code; the
    /// supplementary text's 10 is IPMAN's value).
    pub pressure_gamma: f64,
    /// Below this largest pressure the CoP falls back to the projected CoM. 5e-4.
    pub cop_min_pressure: f64,
    /// Geman-McClure scale rho of L_dyn (m). 30.
    pub gmof_rho: f64,
}

/// The default sampling seed: "HUMOS" in ASCII.
pub const DEFAULT_PRESSURE_SEED: u64 = 0x48_55_4D_4F_53;

impl Protocol {
    /// The authors' code, quirks included: 20 fps, `g - a_z` ZMP denominator
    /// with its 1e-6, cap fans one triangle short.
    pub fn humos() -> Self {
        Self {
            name: "humos",
            eval_fps: Some(20.0),
            mass_kg: 72.4,
            gravity_m_s2: 9.8,
            zmp_denominator: ZmpDenominator::AuthorsCode,
            cap_fan: CapFan::OmitClosingTriangle,
            ground_band_m: 0.005,
            contact_height_m: 0.05,
            contact_displacement_m: 0.02,
            foot_contact_height_m: 0.015,
            pressure_points: 20_000,
            pressure_seed: DEFAULT_PRESSURE_SEED,
            pressure_alpha: 100.0,
            pressure_gamma: 30.0,
            cop_min_pressure: 5e-4,
            gmof_rho: 30.0,
        }
    }

    /// The quirks fixed: source frame rate, textbook ZMP, watertight parts.
    pub fn exact() -> Self {
        Self {
            name: "exact",
            eval_fps: None,
            zmp_denominator: ZmpDenominator::Textbook,
            cap_fan: CapFan::Complete,
            ..Self::humos()
        }
    }

    /// The preset called `name` (`humos` or `exact`, any case).
    ///
    /// # Errors
    /// [`ProtocolError::Unknown`] for any other name.
    pub fn from_name(name: &str) -> Result<Self, ProtocolError> {
        match name.to_ascii_lowercase().as_str() {
            "humos" => Ok(Self::humos()),
            "exact" => Ok(Self::exact()),
            _ => Err(ProtocolError::Unknown { name: name.into() }),
        }
    }

    /// The names of the presets.
    pub const PRESETS: [&'static str; 2] = ["humos", "exact"];

    /// Checks every parameter's range.
    ///
    /// # Errors
    /// The first parameter out of range.
    pub fn validate(&self) -> Result<(), ProtocolError> {
        let positive = [
            ("mass_kg", self.mass_kg),
            ("gravity_m_s2", self.gravity_m_s2),
            ("pressure_gamma", self.pressure_gamma),
            ("gmof_rho", self.gmof_rho),
            ("eval_fps", self.eval_fps.unwrap_or(1.0)),
            ("pressure_points", self.pressure_points as f64),
        ];
        for (parameter, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ProtocolError::Parameter {
                    parameter,
                    value,
                    expected: "must be positive and finite",
                });
            }
        }
        let non_negative = [
            ("ground_band_m", self.ground_band_m),
            ("contact_height_m", self.contact_height_m),
            ("contact_displacement_m", self.contact_displacement_m),
            ("foot_contact_height_m", self.foot_contact_height_m),
            ("pressure_alpha", self.pressure_alpha),
            ("cop_min_pressure", self.cop_min_pressure),
        ];
        for (parameter, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ProtocolError::Parameter {
                    parameter,
                    value,
                    expected: "must be zero or positive, and finite",
                });
            }
        }
        Ok(())
    }
}

impl Default for Protocol {
    fn default() -> Self {
        Self::humos()
    }
}
