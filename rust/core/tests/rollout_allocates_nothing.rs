//! The loop's own part of a tick allocates nothing: `run` over 2000 ticks
//! with a preallocated trace, an [`ArraySetpoints`] supervisor and an
//! allocation-free driver (a rigid planar2 integrated by the model's RK4,
//! standing in for a real robot's driver) makes zero allocations. The
//! rapier plant's own allocations are measured in `sim_step_allocations.rs`.

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

use nalgebra::Vector3;
use segreplay::control::{ArmController, CartesianImpedance, ImpedanceGains, Safety, SafetyLimits, TorqueFeedback};
use segreplay::model::{ArmModel, JointVector};
use segreplay::rollout::{run, ArraySetpoints, Driver, Measurement, RunEnd, Trace};
use segreplay::Result;

struct RigidArm {
    arm: ArmModel,
    q: JointVector,
    qd: JointVector,
    t: f64,
}

impl Driver for RigidArm {
    fn joints(&self) -> usize {
        self.arm.n()
    }
    fn period(&self) -> f64 {
        1e-3
    }
    fn measure(&self, out: &mut Measurement) {
        *out = Measurement {
            t: self.t,
            q: self.q,
            qd: self.qd,
            theta: self.q,
            tau_j: JointVector::zeros(),
            force: Vector3::zeros(),
        };
    }
    fn command(&mut self, tau: &JointVector) -> Result<()> {
        self.arm.rk4_step(&mut self.q, &mut self.qd, tau, 1e-3);
        self.t += 1e-3;
        Ok(())
    }
}

#[test]
fn run_allocates_nothing() {
    let arm = ArmModel::planar2();
    let q = arm.joint_vector("q0", &[0.3, -1.6]).unwrap();
    let tip = arm.tip_position(&q);
    let mut driver = RigidArm {
        arm: arm.clone(),
        q,
        qd: JointVector::zeros(),
        t: 0.0,
    };
    let gains = ImpedanceGains::isotropic(1000.0, 60.0).unwrap();
    let safety = Safety::try_new(SafetyLimits::unlimited(), 2).unwrap();
    let mut ctrl = ArmController::try_new(CartesianImpedance::new(arm, gains), TorqueFeedback::off(2), safety).unwrap();
    let ticks = 2000;
    let positions: Vec<f64> = (0..ticks)
        .flat_map(|i| [tip.x + 0.02 * (i as f64 * 1e-3).sin(), 0.0, tip.z])
        .collect();
    let mut setpoints = ArraySetpoints::try_new(&positions, None, None).unwrap();
    let mut trace = Trace::with_capacity(2, ticks);
    let before = allocations();
    let end = run(&mut driver, &mut ctrl, &mut setpoints, &mut trace).unwrap();
    assert_eq!(allocations(), before, "run allocated");
    assert_eq!(end, RunEnd::Horizon);
    assert_eq!(trace.len(), ticks);
    let last = Trace::row3(&trace.tip, ticks - 1);
    assert!((last - Trace::row3(&trace.setpoint_position, ticks - 1)).norm() < 5e-3);
}
