//! `ArmModel::try_new` and the `with_` setters reject non-finite or
//! non-positive masses, non-unit axes, non-PSD or unphysical inertias, bad
//! link counts, non-finite tips, bases and gravity, naming the field.

use nalgebra::{Isometry3, Matrix3, Vector3};
use segreplay::model::{ArmModel, Link, RigidBody};
use segreplay::CoreError;

fn link() -> Link {
    Link {
        axis: Vector3::y(),
        offset: Vector3::new(0.0, 0.0, 0.3),
        body: RigidBody::cylinder_x(1.0, 0.4, 0.02),
    }
}

fn build(links: &[Link]) -> segreplay::Result<ArmModel> {
    ArmModel::try_new(
        links,
        Vector3::new(0.4, 0.0, 0.0),
        Isometry3::identity(),
        Vector3::new(0.0, 0.0, -9.81),
    )
}

fn field_of(r: segreplay::Result<ArmModel>) -> String {
    match r {
        Err(CoreError::Data { field, index: None, .. }) => field,
        other => panic!("expected a data error, got {other:?}"),
    }
}

#[test]
fn accepts_the_presets_and_a_valid_arm() {
    assert!(ArmModel::planar2().validate().is_ok());
    assert!(ArmModel::spatial3().validate().is_ok());
    assert_eq!(build(&[link(), link()]).unwrap().n(), 2);
}

#[test]
fn rejects_bad_links() {
    let with = |f: &dyn Fn(&mut Link)| {
        let mut l = link();
        f(&mut l);
        field_of(build(&[link(), l]))
    };
    assert_eq!(with(&|l| l.body.mass = 0.0), "links[1].body.mass");
    assert_eq!(with(&|l| l.body.mass = -1.0), "links[1].body.mass");
    assert_eq!(with(&|l| l.body.mass = f64::NAN), "links[1].body.mass");
    assert_eq!(with(&|l| l.axis = Vector3::new(0.0, 1.1, 0.0)), "links[1].axis");
    assert_eq!(with(&|l| l.axis = Vector3::zeros()), "links[1].axis");
    assert_eq!(with(&|l| l.offset.x = f64::INFINITY), "links[1].offset");
    assert_eq!(with(&|l| l.body.com.z = f64::NAN), "links[1].body.com");
    assert_eq!(
        with(&|l| l.body.inertia = Matrix3::from_diagonal(&Vector3::new(1e-3, -1e-3, 1e-3))),
        "links[1].body.inertia"
    );
    assert_eq!(with(&|l| l.body.inertia[(0, 1)] = 1e-3), "links[1].body.inertia"); // not symmetric
    assert_eq!(
        with(&|l| l.body.inertia = Matrix3::from_diagonal(&Vector3::new(1e-3, 1e-3, 3e-3))),
        "links[1].body.inertia"
    ); // I1 + I2 < I3
    assert_eq!(with(&|l| l.body.inertia[(2, 2)] = f64::NAN), "links[1].body.inertia");
}

#[test]
fn rejects_bad_arm_fields() {
    assert_eq!(field_of(build(&[])), "links");
    assert_eq!(field_of(build(&[link(); 7])), "links");
    let bad_tip = ArmModel::try_new(
        &[link()],
        Vector3::new(f64::NAN, 0.0, 0.0),
        Isometry3::identity(),
        Vector3::zeros(),
    );
    assert_eq!(field_of(bad_tip), "tool_tip");
    assert_eq!(
        field_of(ArmModel::planar2().with_gravity(Vector3::new(0.0, f64::NAN, 0.0))),
        "gravity"
    );
    let base = Isometry3::translation(f64::INFINITY, 0.0, 0.0);
    assert_eq!(field_of(ArmModel::planar2().with_base(base)), "base");
    let err = build(&[
        link(),
        Link {
            axis: Vector3::x() * 2.0,
            ..link()
        },
    ])
    .unwrap_err();
    assert!(
        err.to_string().starts_with("links[1].axis: must be a unit vector"),
        "{err}"
    );
}

#[test]
fn joint_vector_checks_length_and_finiteness() {
    let arm = ArmModel::planar2();
    assert_eq!(
        arm.joint_vector("q", &[0.1, 0.2]).unwrap().as_slice(),
        &[0.1, 0.2, 0.0, 0.0, 0.0, 0.0]
    );
    assert!(matches!(arm.joint_vector("q", &[0.1]), Err(CoreError::Shape { .. })));
    assert!(matches!(
        arm.joint_vector("q", &[0.1, f64::NAN]),
        Err(CoreError::Data { index: Some(1), .. })
    ));
}
