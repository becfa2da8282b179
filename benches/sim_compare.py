"""Side-by-side speed of segreplay's simulated arm against MuJoCo, in one run.

Run: ``python benches/sim_compare.py [--quick]`` (``pip install .[bench]``:
it needs ``mujoco``; without it the script fails, it never skips).

The same two-link arm on both sides — planar2: shoulder 0.30 m above the
base, links 0.40 m (2.0 kg, COM 0.20 m, I = diag(0.0009, 0.027117,
0.027117) kg·m²) and 0.35 m (1.5 kg with the tool, COM 0.21 m,
I = diag(0.000375, 0.0197875, 0.0197875)), both joints about −y, rotor
inertia 0.05 kg·m² per joint (MuJoCo: joint armature) — starts 1 mm above a
table (2e4 N/m, 50 N·s/m, μ = 0.3; MuJoCo: ``solref = "-20000 -50"``) and
presses 10 N into it for N ticks of 1 ms.

- MuJoCo: ``mujoco.rollout`` (the whole horizon in C, no Python per step),
  gravity compensated (``gravcomp``) with a constant joint torque Jᵀ(0, 0, −10):
  the plant alone, with the cheapest possible controller.
- segreplay: ``segreplay.sim.run`` (the whole horizon in Rust): rapier
  links + motors + contact law + the full controller (Cartesian impedance,
  torque feedback, safety) every tick; rigid joints (the same model as
  MuJoCo's) and the default flexible joints (two more states per joint);
  each at the default 4 rapier solver substeps and at 3 (``solver_substeps``:
  ~17 % cheaper, planar2 still within the issue's accuracy bounds).

- segreplay: ``segreplay.simulate_demonstration`` (the default ``"wipe"``,
  seed 0: the arm guided by the simulated person, 9.2 s at 1 kHz, and the
  recording it leaves), called from Python as a user would; its real-time
  factor against MuJoCo's.

Prints steps/s (best CPU time of R runs), the ratio segreplay/MuJoCo and
× real time.
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

import segreplay as sr
from compare import cpu_name  # benches/compare.py, beside this script
from segreplay import sim

try:
    import mujoco
    from mujoco import rollout
except ImportError as e:  # fail loudly: the comparison is the point of this script
    raise SystemExit(
        "error: benches/sim_compare.py needs MuJoCo: pip install 'segreplay[bench]' (or pip install mujoco)"
    ) from e

Q0 = (0.10881, -1.47134)  # elbow up, tip 1 mm above the table at x = 0.47 m
PRESS = 10.0

MJCF = """
<mujoco model="planar2">
  <option timestep="0.001" gravity="0 0 -9.81" integrator="implicitfast"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    <geom name="table" type="plane" size="1 1 0.1" pos="0 0 -0.002" contype="1" conaffinity="1"
          friction="0.3 0.005 0.0001" solref="-20000 -50" condim="3"/>
    <body name="upper" pos="0 0 0.3" gravcomp="1">
      <joint name="shoulder" type="hinge" axis="0 -1 0" armature="0.05"/>
      <inertial pos="0.2 0 0" mass="2.0" diaginertia="0.0009 0.027117 0.027117"/>
      <body name="forearm" pos="0.4 0 0" gravcomp="1">
        <joint name="elbow" type="hinge" axis="0 -1 0" armature="0.05"/>
        <inertial pos="0.21 0 0" mass="1.5" diaginertia="0.000375 0.0197875 0.0197875"/>
        <geom name="tip" type="sphere" size="0.002" pos="0.35 0 0" contype="1" conaffinity="1"/>
        <site name="tip" pos="0.35 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="shoulder" gear="1"/>
    <motor joint="elbow" gear="1"/>
  </actuator>
</mujoco>
"""


def best_time(fn: Callable[[], object], repeats: int) -> float:
    """Best CPU time of ``fn`` (this process, s): both sides run on this one
    thread, and on a shared machine CPU time is what wall time would be on an
    idle one (the wall time is printed beside it)."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def mujoco_press(steps: int) -> tuple[Callable[[], object], Callable[[], float]]:
    model = mujoco.MjModel.from_xml_string(MJCF)
    data = mujoco.MjData(model)
    data.qpos[:] = Q0
    mujoco.mj_forward(model, data)
    jac = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jac, None, model.site("tip").id)
    tau = jac.T @ np.array([0.0, 0.0, -PRESS])
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    control = np.tile(tau, (1, steps, 1))
    out = np.zeros((1, steps, state.size))

    def run_once() -> object:
        return rollout.rollout(model, data, state[None], control, state=out)

    def tip_force() -> float:
        final = out[0, -1]
        mujoco.mj_setState(model, data, final, spec)
        mujoco.mj_forward(model, data)
        total = 0.0
        f6 = np.zeros(6)
        for i in range(data.ncon):
            mujoco.mj_contactForce(model, data, i, f6)
            total += f6[0]
        return total

    return run_once, tip_force


def segreplay_press(steps: int, rigid: bool, solver_substeps: int = 4) -> Callable[[], sim.SimResult]:
    arm = sim.Arm(rigid=rigid)  # default motor: B = 0.05 kg·m² (armature when rigid)
    tip = sim.tip_position(arm, Q0)
    ctrl = sim.Controller(stiffness=(1000.0, 0.0, 0.0), damping=(60.0, 0.0, 240.0))
    pos = np.tile(tip, (steps, 1))
    force = np.tile([0.0, 0.0, -PRESS], (steps, 1))
    env = sim.Environment()
    return lambda: sim.run(arm, env, ctrl, pos, force=force, q0=Q0, solver_substeps=solver_substeps)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats and steps (noisier)")
    args = ap.parse_args()
    repeats, steps = (3, 2000) if args.quick else (7, 5000)
    print(f"machine: {cpu_name()}, {os.cpu_count()} cores; load average {os.getloadavg()[0]:.1f}")
    print(f"mujoco {mujoco.__version__}; {steps} steps of 1 ms, best of {repeats}\n")

    mj_run, mj_force = mujoco_press(steps)
    mj_run()  # warm-up
    t_mj = best_time(mj_run, repeats)
    f_mj = mj_force()
    mj_rate = steps / t_mj
    label = "MuJoCo rollout (plant, constant torque)"
    print(f"{label:<52} {mj_rate:>10.0f} steps/s  {mj_rate / 1e3:>6.0f}x real time")
    print(f"{'':<52} final normal force {f_mj:.2f} N")
    for label, rigid, substeps in (
        ("segreplay sim.run, rigid joints (+ controller)", True, 4),
        ("segreplay sim.run, flexible joints (+ controller)", False, 4),
        ("  the same, rigid, solver_substeps=3", True, 3),
        ("  the same, flexible, solver_substeps=3", False, 3),
    ):
        fn = segreplay_press(steps, rigid, substeps)
        res = fn()
        f_n = -res.force_true[-1, 2]
        if abs(f_n - PRESS) > 1.0:
            raise SystemExit(f"error: segreplay did not press {PRESS} N ({f_n:.2f} N)")
        t = best_time(fn, repeats)
        rate = steps / t
        print(
            f"{label:<52} {rate:>10.0f} steps/s  {rate / 1e3:>6.0f}x real time"
            f"  ratio to MuJoCo {rate / mj_rate:.2f}  (final normal force {f_n:.2f} N)"
        )
    demo = sr.simulate_demonstration("wipe", seed=0)
    seconds = demo.t.size / demo.truth["rate"]
    t_demo = best_time(lambda: sr.simulate_demonstration("wipe", seed=0), repeats)
    factor, mj_factor = seconds / t_demo, mj_rate / 1e3  # MuJoCo steps 1 ms
    label = f"segreplay simulate_demonstration('wipe'), {seconds:.1f} s"
    print(
        f"{label:<52} {demo.t.size / t_demo:>10.0f} steps/s  {factor:>6.0f}x real time"
        f"  ratio to MuJoCo's real-time factor {factor / mj_factor:.2f}"
    )


if __name__ == "__main__":
    main()
