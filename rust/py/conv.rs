//! All conversions between Python and the core, one concept per file:
//! the mapping of [`CoreError`](segreplay::CoreError) onto the
//! `segreplay.errors` exception tree ([`errors`]), NumPy arrays in (checked
//! for dtype and shape, borrowed or made contiguous: [`arrays_in`]), NumPy
//! arrays out ([`arrays_out`]), a closed-loop run's trace as a dict of
//! arrays ([`trace_dict`]) and an arm named by a string ([`arm_name`]).
//! Integer arguments: [`ints`]. (Programs and environments cross as the core's own objects:
//! [`crate::file_formats`].) The binding files import everything from here.

pub mod ints;

pub mod arm_name;
pub mod arrays_in;
pub mod arrays_out;
pub mod errors;
pub mod trace_dict;

pub use arm_name::arm_model;
pub use arrays_in::{check_shape, demo_arrays, f64_array, fixed, matrix, opt_f64_array, shape_str};
pub use arrays_out::{flatten, flatten33, numpy_uninit, to_numpy, uninit_values};
pub use errors::{core_err, data_error, IntoPyResult};
pub use trace_dict::trace_dict;
