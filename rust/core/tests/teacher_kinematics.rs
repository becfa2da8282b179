//! The demonstration's positions are the arm's: `p` matches the forward
//! kinematics of the recorded `q` to within the position noise (σ = 2e-6 m
//! by default; exactly without noise), and the recorded force is the true
//! force plus noise of σ = 0.05 N.

use segreplay::model::JointVector;
use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};

fn residual_std(run: &segreplay::sim::teacher::TeacherRun, scenario: Scenario) -> (f64, f64) {
    let arm = scenario.arm();
    let n = run.n_joints;
    let (mut sum, mut worst) = (0.0, 0.0_f64);
    for (i, p) in run.p.iter().enumerate() {
        let mut q = JointVector::zeros();
        q.as_mut_slice()[..n].copy_from_slice(&run.q[i * n..(i + 1) * n]);
        let tip = arm.tip_position(&q);
        for a in 0..3 {
            let e = p[a] - tip[a];
            sum += e * e;
            worst = worst.max(e.abs());
        }
    }
    ((sum / (3 * run.p.len()) as f64).sqrt(), worst)
}

#[test]
fn positions_are_forward_kinematics_of_q_within_noise() {
    for scenario in [Scenario::Wipe, Scenario::Wall] {
        let run = run_teacher(&TeacherConfig::new(scenario, 1)).unwrap();
        let (std, worst) = residual_std(&run, scenario);
        eprintln!("{scenario:?}: |p − FK(q)| rms {std:.3e} m, max {worst:.3e} m");
        assert!((std / 2e-6 - 1.0).abs() < 0.05, "{std}");
        assert!(worst < 6.0 * 2e-6);
        let mut sum = 0.0;
        for (f, ft) in run.f.iter().zip(&run.force_true) {
            sum += (0..3).map(|a| (f[a] - ft[a]).powi(2)).sum::<f64>();
        }
        let f_std = (sum / (3 * run.f.len()) as f64).sqrt();
        assert!((f_std / 0.05 - 1.0).abs() < 0.05, "{f_std}");
    }
    let mut config = TeacherConfig::new(Scenario::Wipe, 1);
    config.noise.position_std = 0.0;
    let run = run_teacher(&config).unwrap();
    assert!(residual_std(&run, Scenario::Wipe).1 < 1e-12);
}
