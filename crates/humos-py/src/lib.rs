//! Python bindings of humos: the extension module `humos._humos`, re-exported
//! by the pure-Python package `humos` (python/humos). The files mirror
//! humos-core's and hold no metric logic: arrays are extracted (see
//! [`motion`] for what is copied), then core runs with the GIL released.
//!
//! | file | wraps |
//! |---|---|
//! | `evaluate.rs` | `humos_core::Evaluator` (`evaluate`, `evaluate_batch`) |
//! | `result.rs` | `SequenceResult`, `DatasetAggregate` (`Result`, `aggregate`) |
//! | `motion.rs` | `Motion` and `humos_io::load_motion` (`Motion`, `load`) |
//! | `protocol.rs` | `Protocol` |
//! | `error.rs` | core and io errors as `InputError`, `ProtocolError`, `LoadError` |

use pyo3::prelude::*;

mod error;
mod evaluate;
mod motion;
mod protocol;
mod result;

#[pymodule]
fn _humos(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_function(wrap_pyfunction!(evaluate::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate::evaluate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(motion::load, m)?)?;
    m.add_function(wrap_pyfunction!(result::aggregate, m)?)?;
    m.add_class::<protocol::PyProtocol>()?;
    m.add_class::<result::PyResult_>()?;
    m.add_class::<motion::PyMotion>()?;
    m.add("InputError", py.get_type::<error::InputError>())?;
    m.add("ProtocolError", py.get_type::<error::ProtocolError>())?;
    m.add("LoadError", py.get_type::<error::LoadError>())?;
    m.add("METRIC_KEYS", result::METRIC_KEYS.to_vec())?;
    m.add("OVERRIDES", protocol::OVERRIDES.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
