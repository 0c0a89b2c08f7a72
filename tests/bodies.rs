//! Synthetic bodies for tests: shapes whose volumes, centres and contacts are
//! known in closed form.
