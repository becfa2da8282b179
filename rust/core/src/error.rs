//! The one error type of the core. Every fallible public function returns
//! [`CoreError`]; the Python binding maps each variant onto one exception of
//! the `segreplay.SegreplayError` tree, so messages are written for users.

use std::fmt;

/// Everything that can go wrong in the core.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CoreError {
    /// Input data (an array, a parameter derived from data) is unusable.
    /// `field` names the argument or column, `index` the first bad sample.
    #[error("{field}: {reason}{}", AtIndex(*.index))]
    Data {
        /// The argument, column or parameter that is wrong (`"t"`, `"phi"`, `"window"`).
        field: String,
        /// The first offending sample (row), when there is one.
        index: Option<usize>,
        /// What is wrong, in words.
        reason: String,
    },
    /// An array has the wrong shape: `"phi: expected (N,k) with N = 100, got (99,10)"`.
    #[error("{field}: expected {expected}, got {got}")]
    Shape {
        /// The argument whose shape is wrong.
        field: String,
        /// The expected shape, in words.
        expected: String,
        /// The shape received.
        got: String,
    },
    /// A task program's path leaves the arm's well-conditioned workspace at
    /// its placement (`replay::check_reachable`): `"unreachable at t=3.511 s,
    /// (0.652, 0.000, -0.001) m: planar2 reaches 0.17–0.72 m from its
    /// shoulder at (0.000, 0.000, 0.300) m"`. Times and points are the
    /// program's.
    #[error("unreachable at t={t:.3} s, ({:.3}, {:.3}, {:.3}) m: {reason}", point[0], point[1], point[2])]
    Unreachable {
        /// Demonstration time of the first point out of reach, s.
        t: f64,
        /// That point, m, in the program's frame.
        point: [f64; 3],
        /// What the arm reaches instead, in words.
        reason: String,
    },
}

struct AtIndex(Option<usize>);

impl fmt::Display for AtIndex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(i) => write!(f, " (first bad index {i})"),
            None => Ok(()),
        }
    }
}

impl CoreError {
    /// A [`CoreError::Data`] about `field`, optionally at sample `index`.
    pub fn data(field: impl Into<String>, index: Option<usize>, reason: impl Into<String>) -> Self {
        CoreError::Data {
            field: field.into(),
            index,
            reason: reason.into(),
        }
    }

    /// A [`CoreError::Shape`] about `field`.
    pub fn shape(field: impl Into<String>, expected: impl Into<String>, got: impl Into<String>) -> Self {
        CoreError::Shape {
            field: field.into(),
            expected: expected.into(),
            got: got.into(),
        }
    }
}

/// The core's result type.
pub type Result<T> = std::result::Result<T, CoreError>;

/// Fails with a [`CoreError::Data`] at the first non-finite value of `values`,
/// reporting the row `index / row_len`.
pub fn check_finite(field: &str, values: &[f64], row_len: usize) -> Result<()> {
    const EXP: u64 = 0x7ff0_0000_0000_0000; // all exponent bits: inf or NaN
                                            // A branch-free scan per block (it vectorises); search only a bad block.
    for (b, block) in values.chunks(256).enumerate() {
        if block.iter().fold(false, |bad, v| bad | (v.to_bits() & EXP == EXP)) {
            let i = b * 256 + block.iter().position(|v| !v.is_finite()).unwrap_or(0);
            return Err(CoreError::data(
                field,
                Some(i / row_len.max(1)),
                format!("non-finite value {}", values[i]),
            ));
        }
    }
    Ok(())
}
