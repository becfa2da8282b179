//! Estimation: Savitzky–Golay derivatives, rolling weighted least squares,
//! window excitation, and the impedance estimate built from them.

pub mod excitation;
pub mod impedance;
pub mod rolling_wls;
pub mod savgol;
