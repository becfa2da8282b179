//! Task programs: the types an executor replays (DESIGN.md § Task program):
//! [`types`] is the program file format, [`format`] reads and writes it and
//! generates its JSON Schema, [`validate`] checks its invariants. The
//! segmentation that makes programs from a demonstration is
//! [`crate::segmentation`]; an executor that only replays programs does not
//! pull in estimation.

pub mod format;
mod segment_serde;
pub mod types;
pub mod validate;

pub use types::{
    AnalysisParams, BiasSource, ContactData, ExitCondition, ForceProfile, NormalPath, Path, Segment, SegmentKind,
    Source, StreamDelay, TaskProgram, MODELS,
};
