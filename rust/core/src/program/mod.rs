//! Task programs: the types an executor replays (DESIGN.md § Task program)
//! and their validation. The segmentation that makes them from a
//! demonstration is [`crate::segmentation`]; an executor that only replays
//! programs does not pull in estimation.

pub mod types;
pub mod validate;

pub use types::{
    AnalysisParams, ContactData, ExitCondition, ForceProfile, Path, Segment, SegmentKind, Source, TaskProgram,
};
