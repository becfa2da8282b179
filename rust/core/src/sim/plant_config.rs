//! How a [`Plant`](super::Plant) is built: motors, environment, sensors,
//! the control period and the substeps.

use super::environment::Environment;
use super::motor::MotorParams;
use super::sensors::SensorConfig;

/// How the plant is built (see [`Plant::new`](super::Plant::new)).
#[derive(Clone, Debug, PartialEq)]
pub struct PlantConfig {
    /// One motor per joint, base to tip.
    pub motors: Vec<MotorParams>,
    /// The surfaces the tool can touch.
    pub environment: Environment,
    /// Sensor noise and bias.
    pub sensors: SensorConfig,
    /// The control period, s (default 1e-3).
    pub dt: f64,
    /// rapier steps per `dt` (≥ 1, default 1).
    pub link_substeps: usize,
    /// Motor substeps per rapier step (≥ 1, default 10).
    pub motor_substeps: usize,
    /// rapier's own solver substeps per rapier step, which integrate the
    /// links (1 ..= 16, default 4). The cost of a step grows about linearly
    /// with them and the integration error falls as 1/substeps: at 1 ms,
    /// planar2 keeps the energy within 2.7 % of the peak kinetic energy over
    /// 10 s with 4, 3.5 % with 3, 5.3 % with 2 and 10.6 % with 1.
    pub solver_substeps: usize,
}

impl PlantConfig {
    /// Default motors ([`MotorParams::default`]) for `n` joints, the default
    /// table, ideal sensors, 1 ms steps.
    pub fn new(n: usize) -> PlantConfig {
        PlantConfig {
            motors: vec![MotorParams::default(); n],
            environment: Environment::default(),
            sensors: SensorConfig::default(),
            dt: 1e-3,
            link_substeps: 1,
            motor_substeps: 10,
            solver_substeps: 4,
        }
    }
}
