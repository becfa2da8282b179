//! The person's hand on the tool: a virtual spring–damper to where the hand
//! is (the hand leads, the tool follows), and, along the normals of the
//! surfaces being pressed, a push the person regulates by feel.
//!
//! With `P_N` the projector onto the pressed normals' span and `w ∈ [0, 1]`
//! how far the person has switched from following the path to pushing,
//!
//! `F = (I − w P_N) [K_h (x_h − x) + D_h (ẋ_h − ẋ)] + w (−Σₛ Pₛ nₛ − D_n (P_N ẋ − Σₛ vₛ nₛ))`
//!
//! is the force **on the tool** (base frame). The arm is gravity-compensated
//! and back-drivable, so at rest the tool passes the push on to the surface:
//! the felt force is the contact force. The normal damping `D_n` is the
//! person's arm lowering the tool onto the surface and damping any rebound;
//! while sinking, the person, who sees the gap `dₛ` to each surface, lets
//! the tool approach at `vₛ = −min(r dₛ, 4 cm/s)` on top of the push's own terminal speed
//! `Pₛ/D_n` (about 1 cm/s: slow enough that even a stiff, lightly damped
//! table does not bounce the tool off — the contact never chatters).

use nalgebra::Vector3;

/// The fastest the person lets the tool close a seen gap, m/s.
const MAX_SINK_SPEED: f64 = 0.04;

/// Where the hand is and how hard it pushes, at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HandTarget {
    /// The hand's position `x_h` (base frame), m.
    pub position: Vector3<f64>,
    /// Its velocity `ẋ_h`, m/s.
    pub velocity: Vector3<f64>,
    /// `w`: 0 = following the path in every direction, 1 = pushing along the normals.
    pub weight: f64,
    /// The push `Pₛ` into each pressed surface, N.
    pub push: [f64; 2],
    /// `r`: how fast the person closes the seen gap while sinking, 1/s (0 otherwise).
    pub sink_rate: f64,
}

impl HandTarget {
    /// Holding still at `position`, not pushing.
    pub(crate) fn at(position: Vector3<f64>) -> HandTarget {
        HandTarget {
            position,
            velocity: Vector3::zeros(),
            weight: 0.0,
            push: [0.0; 2],
            sink_rate: 0.0,
        }
    }
}

/// The hand's impedance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hand {
    /// Spring `K_h` between hand and tool, N/m (a relaxed human arm: 200–1000).
    pub stiffness: f64,
    /// Damper `D_h`, N·s/m.
    pub damping: f64,
    /// Damping `D_n` along the pressed normals while pushing, N·s/m.
    pub push_damping: f64,
}

impl Default for Hand {
    /// `K_h = 600` N/m, `D_h = 50` N·s/m, `D_n = 300` N·s/m.
    fn default() -> Self {
        Hand {
            stiffness: 600.0,
            damping: 50.0,
            push_damping: 300.0,
        }
    }
}

impl Hand {
    /// The force on the tool at `x` moving at `v`; `normals` are the pressed
    /// surfaces' normals, `basis` an orthonormal basis of their span and
    /// `gaps` the tip's heights above them, m.
    pub(crate) fn force(
        &self,
        target: &HandTarget,
        normals: &[Vector3<f64>],
        basis: &[Vector3<f64>],
        gaps: &[f64],
        x: &Vector3<f64>,
        v: &Vector3<f64>,
    ) -> Vector3<f64> {
        let spring = (target.position - x) * self.stiffness + (target.velocity - v) * self.damping;
        let project = |u: &Vector3<f64>| basis.iter().fold(Vector3::zeros(), |acc, b| acc + b * b.dot(u));
        let w = target.weight;
        if w == 0.0 {
            return spring;
        }
        let mut push = -project(v) * self.push_damping;
        for ((n, p), gap) in normals.iter().zip(&target.push).zip(gaps) {
            let approach = (target.sink_rate * gap.max(0.0)).min(MAX_SINK_SPEED);
            push -= n * (*p + self.push_damping * approach);
        }
        spring - project(&spring) * w + push * w
    }
}
