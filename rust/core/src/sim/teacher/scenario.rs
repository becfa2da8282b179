//! The teacher's scenes: which arm, which surfaces, where the person starts
//! and where they wipe.
//!
//! | scenario | arm | surfaces (index: role) | wipe |
//! |---|---|---|---|
//! | `wipe` (default) | `planar2` | 0: the table `z = 0` (+z) | along x, pressing down |
//! | `tilted` | `planar2` | 0: the table tilted [`TILT_DEG`] about +y through `(0.45, 0, 0)` | along the slope in the X–Z plane |
//! | `wall` | `spatial3` | 0: a wall `x = 0.55` (normal −x); 1: the table, not touched | along y, pressing into the wall at `z ≈ 0.17` |
//! | `edge` | `spatial3` | 0: the table; 1: a wall `x = 0.50` (normal −x) | along the edge (y), pressing into both |
//! | `curved` | `planar2` | 0: the outside of a cylinder along y, radius [`CURVED_RADIUS`], its top at `(0.40, 0, 0)` | across its side in the X–Z plane, the normal turning with the wipe |
//!
//! The person presses into the first [`pressed_surfaces`](Scenario::pressed_surfaces)
//! surfaces; every surface has the default table's contact parameters
//! ([`TABLE_STIFFNESS`](crate::sim::environment::TABLE_STIFFNESS), damping, friction).

use crate::error::{CoreError, Result};
use crate::model::{ArmModel, JointVector};
use crate::sim::{ContactParams, Environment, Side, Surface};
use nalgebra::Vector3;

/// Tilt of the `tilted` scenario's table about the base y axis, degrees.
pub const TILT_DEG: f64 = 10.0;

/// Radius of the `curved` scenario's cylinder, m.
pub const CURVED_RADIUS: f64 = 0.15;

/// A demonstration scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Scenario {
    /// `planar2` wiping the flat table (the embedded default).
    #[default]
    Wipe,
    /// `planar2` wiping a table tilted by [`TILT_DEG`] about y.
    Tilted,
    /// `spatial3` pressing into a vertical wall while wiping along it.
    Wall,
    /// `spatial3` pressing into the edge where a wall meets the table.
    Edge,
    /// `planar2` wiping across the side of a cylinder (a fender, a pipe).
    Curved,
}

impl Scenario {
    /// Every scenario.
    pub const ALL: [Scenario; 5] = [
        Scenario::Wipe,
        Scenario::Tilted,
        Scenario::Wall,
        Scenario::Edge,
        Scenario::Curved,
    ];

    /// The scenario called `name` (`"wipe"`, `"tilted"`, `"wall"`, `"edge"`, `"curved"`).
    pub fn parse(name: &str) -> Result<Scenario> {
        Scenario::ALL.into_iter().find(|s| s.name() == name).ok_or_else(|| {
            CoreError::data(
                "scenario",
                None,
                format!("unknown scenario {name:?} (expected one of wipe, tilted, wall, edge, curved)"),
            )
        })
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Wipe => "wipe",
            Scenario::Tilted => "tilted",
            Scenario::Wall => "wall",
            Scenario::Edge => "edge",
            Scenario::Curved => "curved",
        }
    }

    /// Whether the arm is `planar2` (else `spatial3`).
    pub fn planar(self) -> bool {
        matches!(self, Scenario::Wipe | Scenario::Tilted | Scenario::Curved)
    }

    /// The arm's preset name.
    pub fn arm_name(self) -> &'static str {
        if self.planar() {
            "planar2"
        } else {
            "spatial3"
        }
    }

    /// The arm.
    pub fn arm(self) -> ArmModel {
        if self.planar() {
            ArmModel::planar2()
        } else {
            ArmModel::spatial3()
        }
    }

    /// The scene's surfaces (see the module table).
    pub fn environment(self) -> Environment {
        let table = Surface::table();
        let ContactParams {
            stiffness,
            damping,
            friction,
        } = table.contact();
        let plane = |point: Vector3<f64>, normal: Vector3<f64>| Surface::Plane {
            point,
            normal,
            stiffness,
            damping,
            friction,
        };
        let wall = |x: f64| plane(Vector3::new(x, 0.0, 0.0), -Vector3::x());
        let surfaces = match self {
            Scenario::Wipe => vec![table],
            Scenario::Tilted => {
                let (s, c) = TILT_DEG.to_radians().sin_cos();
                vec![plane(Vector3::new(0.45, 0.0, 0.0), Vector3::new(s, 0.0, c))]
            }
            Scenario::Wall => vec![wall(0.55), table],
            Scenario::Edge => vec![table, wall(0.50)],
            Scenario::Curved => vec![Surface::Cylinder {
                center: Vector3::new(0.40, 0.0, -CURVED_RADIUS),
                axis: Vector3::y(),
                radius: CURVED_RADIUS,
                side: Side::Outside,
                stiffness,
                damping,
                friction,
            }],
        };
        Environment { surfaces }
    }

    /// How many of the first surfaces the person presses into (1, or 2 for `edge`).
    pub fn pressed_surfaces(self) -> usize {
        if self == Scenario::Edge {
            2
        } else {
            1
        }
    }

    /// The resting posture: the tip at about `(0.44, 0, 0.32)`, elbow up.
    pub fn rest_q(self) -> JointVector {
        let mut q = JointVector::zeros();
        let k = usize::from(!self.planar());
        (q[k], q[k + 1]) = (0.9, -1.9);
        q
    }

    /// Where the person would like to start wiping; the start actually used
    /// is the nearest point on the pressed surfaces (and, for `planar2`, in
    /// its X–Z plane).
    pub(crate) fn work_point(self) -> Vector3<f64> {
        match self {
            Scenario::Wipe | Scenario::Tilted => Vector3::new(0.36, 0.0, 0.0),
            // 25° before the cylinder's top: the strokes cross it.
            Scenario::Curved => Vector3::new(0.33, 0.0, 0.0),
            Scenario::Wall => Vector3::new(0.55, -0.06, 0.17),
            Scenario::Edge => Vector3::new(0.50, -0.06, 0.0),
        }
    }

    /// The preferred wiping direction before it is made tangent to the
    /// pressed surfaces.
    pub(crate) fn wipe_hint(self) -> Vector3<f64> {
        if self.planar() {
            Vector3::x()
        } else {
            Vector3::y()
        }
    }
}
