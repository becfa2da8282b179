//! Estimation: Savitzky–Golay derivatives and rolling weighted least squares
//! (in progress).
