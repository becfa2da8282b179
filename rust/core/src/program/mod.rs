//! Task programs: cutting a demonstration into free and contact segments
//! ([`segment`]) and the program types the executor replays
//! (DESIGN.md § Segmentation, § Task program): [`types`] is the program file
//! format, [`format`] reads and writes it and generates its JSON Schema,
//! [`validate`] checks its invariants.

pub mod build;
pub mod config;
pub mod constraints;
pub mod contact;
pub mod format;
pub mod path;
pub mod pooled;
pub mod segment;
mod segment_serde;
pub mod types;
pub mod validate;

pub use config::{Analysis, SegmentConfig};
pub use segment::{analyze, segment};
pub use types::{
    AnalysisParams, ContactData, ExitCondition, ForceProfile, Path, Segment, SegmentKind, Source, TaskProgram, MODELS,
};
