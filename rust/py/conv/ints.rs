//! Integer arguments: a Python `int` (or anything with `__index__`, such as
//! a NumPy integer) converted to the core's integer type, or a `DataError`
//! naming the argument and the range it must lie in. pyo3's own conversion
//! would raise `OverflowError` for `-1` as a `usize` and `TypeError` for `1.5`,
//! both outside the `segreplay` error tree.

use pyo3::prelude::*;
use pyo3::types::PyBool;

use super::data_error;

/// An integer type an argument converts to, with its range.
pub trait IntArg: TryFrom<i128> + Copy {
    /// Smallest value.
    const MIN: i128;
    /// Largest value.
    const MAX: i128;
}

macro_rules! int_arg {
    ($($t:ty),*) => {$(
        impl IntArg for $t {
            const MIN: i128 = <$t>::MIN as i128;
            const MAX: i128 = <$t>::MAX as i128;
        }
    )*};
}
int_arg!(u8, u16, u32, u64, usize, i32, i64);

/// `[0, 2**64)`, `[-2**63, 2**63)` or `[0, 255]`: a range as a user reads it.
fn range_text(min: i128, max: i128) -> String {
    let pow = |v: i128| -> Option<u32> { (v > 0 && v.count_ones() == 1 && v >= 1 << 16).then(|| v.trailing_zeros()) };
    match (min, pow(max + 1)) {
        (0, Some(k)) => format!("[0, 2**{k})"),
        (m, Some(k)) if m == -(1i128 << k) => format!("[-2**{k}, 2**{k})"),
        _ => format!("[{min}, {max}]"),
    }
}

/// `obj` as a `T`, or a `DataError` naming `field`: not an integer (a float,
/// a string, `None`, a `bool`), or outside `T`'s range.
pub fn int_arg<T: IntArg>(py: Python<'_>, obj: &Bound<'_, PyAny>, field: &str) -> PyResult<T> {
    let range = range_text(T::MIN, T::MAX);
    let refuse = |got: String| {
        data_error(
            py,
            format!("{field}: expected an integer in {range}, got {got}"),
            field,
            None,
        )
    };
    if obj.is_instance_of::<PyBool>() {
        return Err(refuse(format!(
            "bool {}",
            obj.str().map(|s| s.to_string()).unwrap_or_default()
        )));
    }
    let value = match obj.extract::<i128>() {
        Ok(v) => v,
        Err(_) => {
            let repr = obj.repr().map(|r| r.to_string()).unwrap_or_default();
            let shown: String = repr.chars().take(40).collect();
            let is_int = obj.call_method0("__index__").is_ok();
            let got = if is_int {
                shown
            } else {
                let ty = obj.get_type().name().map(|s| s.to_string()).unwrap_or_default();
                format!("{ty} {shown}")
            };
            return Err(refuse(got));
        }
    };
    T::try_from(value).map_err(|_| refuse(value.to_string()))
}
