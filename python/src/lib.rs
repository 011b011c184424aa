//! The native module `blossom_cagd._core`: a thin layer between numpy arrays and the `blossom`
//! crate. The Python package (`blossom_cagd/*.py`) checks shapes and numbers and builds the
//! objects users see; the functions here take contiguous float arrays (control points as
//! rows), call the core with the interpreter released and catch panics ([`errors::run`]).
//!
//! Points with 1 to 4 coordinates are supported (the core's point types `f64`, `DVec2`,
//! `DVec3`, `DVec4`), as on the command line.

mod ct;
mod errors;
mod geometry;
mod json;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(geometry::tensor_eval, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::tensor_compose, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::tensor_compose_repeat, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::bspline_eval, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::triangle_eval, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::triangle_elevate, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::triangle_subdivide, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::triangle_blossom, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::triangle_compose, m)?)?;
    m.add_function(wrap_pyfunction!(json::run_cli, m)?)?;
    m.add_function(wrap_pyfunction!(json::render_scene, m)?)?;
    m.add_function(wrap_pyfunction!(json::panic_for_test, m)?)?;
    m.add_function(wrap_pyfunction!(ct::num_threads, m)?)?;
    m.add_class::<ct::CloughTocherCore>()?;
    Ok(())
}
