//! Settings of the analytic contact demonstration: the planes and the
//! demonstrator's habits (force range, strokes, wobble, rates, noise).

use super::contact_task::unit;
use crate::sim::environment::{TABLE_DAMPING, TABLE_FRICTION, TABLE_STIFFNESS};

/// A compliant plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point on the surface, m.
    pub point: [f64; 3],
    /// Unit normal pointing into free space.
    pub normal: [f64; 3],
    /// N/m.
    pub stiffness: f64,
    /// N·s/m.
    pub damping: f64,
    /// Coulomb coefficient μ.
    pub friction: f64,
}

impl Plane {
    /// A plane with the default table's contact parameters
    /// ([`TABLE_STIFFNESS`], [`TABLE_DAMPING`], [`TABLE_FRICTION`]).
    pub fn new(point: [f64; 3], normal: [f64; 3]) -> Self {
        Plane {
            point,
            normal: unit(normal),
            stiffness: TABLE_STIFFNESS,
            damping: TABLE_DAMPING,
            friction: TABLE_FRICTION,
        }
    }
}

/// Settings of [`contact_task`].
#[derive(Clone, Debug, PartialEq)]
pub struct ContactTaskConfig {
    /// One plane, or two (the tool pushed into their edge).
    pub surfaces: Vec<Plane>,
    /// Sample rate, Hz.
    pub rate: f64,
    /// Seed of the noise and of the profile phases.
    pub seed: u64,
    /// Force noise σ per axis, N.
    pub force_noise: f64,
    /// Position noise σ per axis, m.
    pub position_noise: f64,
    /// Constant sensor force bias, N.
    pub force_bias: [f64; 3],
    /// Range of the pressing force, N.
    pub force_range: [f64; 2],
    /// One-way wiping strokes per contact.
    pub strokes: usize,
    /// Stroke length, m, and duration, s.
    pub stroke_length: f64,
    /// Duration of one stroke, s.
    pub stroke_time: f64,
    /// Amplitude of the sideways wobble, m (default 2 mm on a plane, 0.1 mm in an edge).
    pub lateral_amplitude: Option<f64>,
    /// Stick–slip transition velocity of the friction, m/s.
    pub stick_velocity: f64,
    /// Start height above the contact point, m.
    pub approach_height: f64,
    /// Number of separate contacts (touch, wipe, lift).
    pub contacts: usize,
    /// With two surfaces: press on the first only, slide into the second
    /// after one stroke, wipe along their edge, slide back out one stroke
    /// before the end (needs `strokes ≥ 4`). Otherwise the tool is pushed
    /// into the edge along the bisector throughout.
    pub slide_into_second: bool,
}

impl Default for ContactTaskConfig {
    /// A horizontal table at z = 0.12 m, 1 kHz, σf = 0.05 N, σp = 2 µm.
    fn default() -> Self {
        ContactTaskConfig {
            surfaces: vec![Plane::new([0.45, 0.0, 0.12], [0.0, 0.0, 1.0])],
            rate: 1000.0,
            seed: 0,
            force_noise: 0.05,
            position_noise: 2e-6,
            force_bias: [0.0; 3],
            force_range: [5.0, 15.0],
            strokes: 4,
            stroke_length: 0.1,
            stroke_time: 1.0,
            lateral_amplitude: None,
            stick_velocity: 1e-3,
            approach_height: 0.08,
            contacts: 1,
            slide_into_second: false,
        }
    }
}
