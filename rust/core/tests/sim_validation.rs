//! Bad plant configurations and inputs are errors naming the field, never
//! panics: motor count, motor parameters, surfaces, sensors, dt, substeps,
//! a too-stiff joint for the link step, non-finite states and torques.

use nalgebra::Vector3;
use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{Environment, MotorParams, Plant, PlantConfig, Surface};
use segreplay::CoreError;

fn field(r: Result<Plant, CoreError>) -> String {
    match r {
        Err(CoreError::Data { field, .. }) => field,
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("accepted"),
    }
}

fn with(f: impl FnOnce(&mut PlantConfig)) -> Result<Plant, CoreError> {
    let mut c = PlantConfig::new(2);
    f(&mut c);
    Plant::new(ArmModel::planar2(), c)
}

#[test]
fn bad_configurations_name_the_field() {
    assert_eq!(field(with(|c| c.motors.pop().map(|_| ()).unwrap_or(()))), "motors");
    assert_eq!(
        field(with(|c| c.motors[1].rotor_inertia = 0.0)),
        "motors[1].rotor_inertia"
    );
    assert_eq!(field(with(|c| c.motors[0].stiffness = f64::NAN)), "motors[0].stiffness");
    assert_eq!(
        field(with(|c| c.motors[0].stiction = 0.1 + c.motors[0].coulomb - 0.2)),
        "motors[0].stiction"
    );
    assert_eq!(field(with(|c| c.motors[1].stiffness = 1e9)), "motors[1]");
    let tilted = Surface::Plane {
        point: Vector3::zeros(),
        normal: Vector3::new(0.0, 0.0, 2.0),
        stiffness: 1e4,
        damping: 0.0,
        friction: 0.3,
    };
    assert_eq!(
        field(with(|c| c.environment = Environment {
            surfaces: vec![Surface::table(), tilted]
        })),
        "surfaces[1].normal"
    );
    assert_eq!(field(with(|c| c.sensors.force_noise = -1.0)), "sensors.force_noise");
    assert_eq!(field(with(|c| c.dt = 0.0)), "dt");
    assert_eq!(field(with(|c| c.link_substeps = 0)), "link_substeps");
    assert_eq!(field(with(|c| c.motor_substeps = 0)), "motor_substeps");
    assert_eq!(field(with(|c| c.solver_substeps = 0)), "solver_substeps");
    assert_eq!(field(with(|c| c.solver_substeps = 17)), "solver_substeps");
    // A rigid joint may have no rotor inertia; a flexible one may not.
    assert!(with(|c| c.motors = vec![MotorParams::ideal(); 2]).is_ok());
}

#[test]
fn non_finite_inputs_are_errors() {
    let mut plant = with(|_| ()).unwrap();
    let mut bad = JointVector::zeros();
    bad[1] = f64::INFINITY;
    assert!(plant.reset(&bad, &JointVector::zeros()).is_err());
    assert!(plant.set_motor_state(&JointVector::zeros(), &bad).is_err());
    let before = *plant.readings();
    assert!(matches!(plant.step(&bad), Err(CoreError::Data { index: Some(1), .. })));
    assert_eq!(*plant.readings(), before, "a refused step changes nothing");
}
