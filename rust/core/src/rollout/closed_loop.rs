//! The closed loop over a whole horizon: per tick, measure → observe →
//! supervise → control → record → command. Nothing here allocates; with an
//! allocation-free driver and supervisor the whole tick is allocation-free.

use super::driver::{Driver, Measurement};
use super::supervisor::{Command, Flow, Observation, Supervisor};
use super::trace::{Row, RunEnd, Trace};
use crate::control::{ArmController, ArmState, ControlOutput, Setpoint};
use crate::error::{CoreError, Result};

/// Runs `controller` on `driver` under `supervisor` from the driver's current
/// state for at most `trace.capacity()` ticks, recording every tick into
/// `trace` (cleared first; `trace.end` is set too).
///
/// The first tick's set-point, before the supervisor writes one, holds the
/// measured tip. The run ends at the horizon, when the supervisor returns
/// [`Flow::Finish`] (that tick is neither commanded nor recorded), or when
/// the controller's safety latches a stop (that tick is recorded and its
/// holding torque commanded). Fails on mismatched joint counts, or when the
/// driver refuses a command (the trace keeps the rows so far).
pub fn run<D, S>(
    driver: &mut D,
    controller: &mut ArmController,
    supervisor: &mut S,
    trace: &mut Trace,
) -> Result<RunEnd>
where
    D: Driver + ?Sized,
    S: Supervisor + ?Sized,
{
    let n = controller.impedance().model().n();
    for (field, got) in [("driver", driver.joints()), ("trace", trace.joints())] {
        if got != n {
            return Err(CoreError::shape(field, format!("{n} joints"), format!("{got} joints")));
        }
    }
    trace.clear();
    let mut m = Measurement::default();
    let mut out = ControlOutput::default();
    driver.measure(&mut m);
    let model = controller.impedance().model();
    let mut setpoint = Setpoint::at(model.tip_position(&m.q));
    let mut mode = 0;
    let mut end = RunEnd::Horizon;
    for tick in 0..trace.capacity() {
        if tick > 0 {
            driver.measure(&mut m);
        }
        let state = ArmState {
            q: m.q,
            qd: m.qd,
            tau_j: m.tau_j,
            force: m.force,
        };
        let k = controller.impedance().model().kinematics(&m.q);
        let obs = Observation {
            t: m.t,
            tick,
            state,
            tip: k.tip(),
            tip_velocity: k.tip_velocity(&m.qd),
        };
        let mut cmd = Command {
            setpoint,
            mode,
            controller: &mut *controller,
        };
        let flow = supervisor.tick(&obs, &mut cmd);
        (setpoint, mode) = (cmd.setpoint, cmd.mode);
        if let Flow::Finish(why) = flow {
            end = RunEnd::Finished(why);
            break;
        }
        controller.step(&state, &setpoint, &mut out);
        let truth = driver.truth();
        trace.push(&Row {
            measurement: &m,
            truth: &truth,
            output: &out,
            setpoint: &setpoint,
            mode,
        });
        driver.command(&out.tau_motor)?;
        if let Some(stop) = out.stop {
            end = RunEnd::Safety(stop);
            break;
        }
    }
    trace.end = end;
    Ok(end)
}
