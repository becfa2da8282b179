//! Shared set-up of the closed-loop (`rollout_*`) tests: the planar2 plant,
//! controllers, the apparent tip inertia including the rotors, and a
//! guarded-approach-then-press [`Supervisor`] (what a program replay does
//! for one contact segment). Include with
//! `#[path = "support/rollout_setup.rs"] mod rollout_setup;`.
#![allow(dead_code)]

use nalgebra::{DMatrix, Matrix3, SymmetricEigen, Vector3};
use segreplay::control::{
    ArmController, CartesianImpedance, ContactMode, Hysteresis, ImpedanceGains, Safety, SafetyLimits, TorqueFeedback,
};
use segreplay::model::{ArmModel, JointVector};
use segreplay::rollout::{run, Command, Flow, Observation, RunEnd, Supervisor, Trace};
use segreplay::sim::{Environment, MotorParams, Plant, PlantConfig, Surface};

/// Elbow up, tip at (0.476, 0, 0.081): 8.1 cm above the default table.
pub const Q0: [f64; 2] = [0.3, -1.6];

pub fn q0(arm: &ArmModel) -> JointVector {
    arm.joint_vector("q0", &Q0).unwrap()
}

/// A planar2 plant at rest at [`Q0`] with `motor` on both joints.
pub fn plant(motor: MotorParams, environment: Environment) -> Plant {
    let arm = ArmModel::planar2();
    let config = PlantConfig {
        motors: vec![motor; 2],
        environment,
        ..PlantConfig::new(2)
    };
    let mut plant = Plant::new(arm.clone(), config).unwrap();
    plant.reset(&q0(&arm), &JointVector::zeros()).unwrap();
    plant
}

/// The tip's apparent inertia `Λ = (J (M + B)⁻¹ Jᵀ)⁻¹` with the reflected
/// rotor inertias `B` on the diagonal (below the joint resonance the rotor
/// moves with the link), as `Λ⁻¹` (3×3; planar2's y row is zero).
pub fn apparent_inertia_inverse(arm: &ArmModel, q: &JointVector, rotor: f64) -> Matrix3<f64> {
    let n = arm.n();
    let k = arm.kinematics(q);
    let m = arm.mass_matrix(&k);
    let mb = DMatrix::from_fn(n, n, |i, j| m[(i, j)] + if i == j { rotor } else { 0.0 });
    let inv = mb.try_inverse().unwrap();
    let jac = k.jacobian();
    let j = DMatrix::from_fn(3, n, |r, c| jac[(r, c)]);
    let l = &j * inv * j.transpose();
    Matrix3::from_fn(|r, c| l[(r, c)])
}

/// `Λ`'s principal frame (a rotation) and the apparent mass along each of
/// its axes (0 along an axis the arm cannot move in).
pub fn principal_frame(lambda_inv: &Matrix3<f64>) -> (Matrix3<f64>, [f64; 3]) {
    let eig = SymmetricEigen::new(*lambda_inv);
    let mut frame = eig.eigenvectors;
    if frame.determinant() < 0.0 {
        frame.column_mut(2).neg_mut();
    }
    let norm = lambda_inv.norm();
    let mass = std::array::from_fn(|i| {
        let mu = eig.eigenvalues[i];
        if mu > 1e-9 * norm {
            1.0 / mu
        } else {
            0.0
        }
    });
    (frame, mass)
}

/// The apparent mass along the unit vector `u`: `1 / (uᵀ Λ⁻¹ u)`.
pub fn mass_along(lambda_inv: &Matrix3<f64>, u: &Vector3<f64>) -> f64 {
    1.0 / (u.transpose() * lambda_inv * u)[0]
}

/// A controller for planar2 with `gains`, torque feedback `B₀ = B / ratio`
/// (`ratio = 1`: off) and no limits.
pub fn controller(gains: ImpedanceGains, rotor: f64, ratio: f64) -> ArmController {
    let arm = ArmModel::planar2();
    let feedback = if ratio == 1.0 {
        TorqueFeedback::off(2)
    } else {
        TorqueFeedback::try_new(&[rotor; 2], &[rotor / ratio; 2]).unwrap()
    };
    let safety = Safety::try_new(SafetyLimits::unlimited(), 2).unwrap();
    ArmController::try_new(CartesianImpedance::new(arm, gains), feedback, safety).unwrap()
}

/// Mode labels of [`GuardedPress`].
pub const APPROACH: u32 = 0;
pub const PRESS: u32 = 1;

/// One contact segment of a program: approach the surface along `−n` at
/// `speed` under position control (`approach` gains) until the measured
/// normal force passes `f_on` (a [`Hysteresis`]); then press with force
/// control along `n` (`press` gains: zero normal stiffness, the tangential
/// position held where the touch happened) following `force(t − t_touch)`.
pub struct GuardedPress<F: Fn(f64) -> f64> {
    pub normal: Vector3<f64>,
    pub speed: f64,
    pub approach: ImpedanceGains,
    pub press: ImpedanceGains,
    pub force: F,
    pub switch: Hysteresis,
    pub start: Option<Vector3<f64>>,
    pub touch: Option<(f64, Vector3<f64>)>,
}

impl<F: Fn(f64) -> f64> GuardedPress<F> {
    pub fn new(normal: Vector3<f64>, speed: f64, approach: ImpedanceGains, press: ImpedanceGains, force: F) -> Self {
        GuardedPress {
            normal,
            speed,
            approach,
            press,
            force,
            switch: Hysteresis::try_new(1.0, 0.3, 0.05).unwrap(),
            start: None,
            touch: None,
        }
    }
}

impl<F: Fn(f64) -> f64> Supervisor for GuardedPress<F> {
    fn tick(&mut self, obs: &Observation, cmd: &mut Command<'_>) -> Flow {
        let n = self.normal;
        let start = *self.start.get_or_insert(obs.tip);
        if obs.tick == 0 {
            cmd.controller.impedance_mut().set_gains(self.approach);
        }
        // The measured force on the environment pushes along −n.
        let pressing = -obs.state.force.dot(&n);
        let dt = if obs.tick == 0 { 0.0 } else { 1e-3 };
        if self.switch.update(dt, pressing) == Some(ContactMode::Contact) && self.touch.is_none() {
            self.touch = Some((obs.t, obs.tip));
            cmd.controller.impedance_mut().set_gains(self.press);
        }
        match self.touch {
            None => {
                cmd.mode = APPROACH;
                cmd.setpoint.position = start - n * (self.speed * obs.t);
                cmd.setpoint.velocity = -n * self.speed;
                cmd.setpoint.force = Vector3::zeros();
            }
            Some((t_touch, at)) => {
                cmd.mode = PRESS;
                cmd.setpoint.position = at;
                cmd.setpoint.velocity = Vector3::zeros();
                cmd.setpoint.force = -n * (self.force)(obs.t - t_touch);
            }
        }
        Flow::Continue
    }
}

/// A task frame whose third axis is the unit `normal` (first axis in the
/// X–Z plane for planar2's table).
pub fn contact_frame(normal: &Vector3<f64>) -> Matrix3<f64> {
    let t = if normal.cross(&Vector3::y()).norm() > 1e-6 {
        Vector3::y().cross(normal).normalize()
    } else {
        Vector3::x()
    };
    let b = normal.cross(&t);
    Matrix3::from_columns(&[t, b, *normal])
}

pub struct Press {
    pub trace: Trace,
    pub first_touch: usize,
    pub d_n: f64,
}

/// Approach, touch and press along the table normal with `force(t)` after
/// the touch, for `seconds` in all, with `motor` on both joints and torque
/// feedback `B₀ = B / ratio` (see `rollout_force_setpoint.rs` for the gains).
pub fn press(seconds: f64, motor: MotorParams, ratio: f64, force: impl Fn(f64) -> f64) -> Press {
    let arm = ArmModel::planar2();
    let q0 = q0(&arm);
    let lambda_inv = apparent_inertia_inverse(&arm, &q0, motor.rotor_inertia);
    let Surface::Plane {
        normal,
        stiffness,
        damping,
        ..
    } = Surface::table()
    else {
        unreachable!("the table is a plane")
    };
    let frame = contact_frame(&normal);
    let m: [f64; 3] = std::array::from_fn(|i| {
        let u = frame.column(i).into_owned();
        if i == 1 {
            0.0
        } else {
            mass_along(&lambda_inv, &u)
        }
    });
    let k_pos = 1000.0;
    let approach = ImpedanceGains::critically_damped(frame, [k_pos; 3], m).unwrap();
    let d_n = 2.0 * 0.7 * (stiffness * m[2]).sqrt() - damping;
    let d_t = ImpedanceGains::damping_for_ratio(k_pos, 1.0, m[0]);
    let press_gains = ImpedanceGains::try_new(frame, [k_pos, k_pos, 0.0], [d_t, 0.0, d_n]).unwrap();
    let mut ctrl = controller(approach, motor.rotor_inertia, ratio);
    let mut plant = plant(motor, Environment::default());
    let mut sup = GuardedPress::new(normal, 0.1, approach, press_gains, force);
    let ticks = (seconds / 1e-3) as usize;
    let mut trace = Trace::with_capacity(2, ticks);
    assert_eq!(
        run(&mut plant, &mut ctrl, &mut sup, &mut trace).unwrap(),
        RunEnd::Horizon
    );
    let first_touch = trace
        .penetration
        .iter()
        .position(|&p| p > 0.0)
        .expect("the tip touches the table");
    Press {
        trace,
        first_touch,
        d_n,
    }
}

/// The true normal force on the table (N, ≥ 0) at row `i`.
pub fn normal_force(trace: &Trace, i: usize) -> f64 {
    -Trace::row3(&trace.force_true, i).dot(&Vector3::z())
}
