//! Python bindings of humos: a placeholder until the bindings issue; the
//! module will mirror `humos-core` file for file (see the README).
