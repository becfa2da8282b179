//! [`TaskProgram::validate`]: every invariant an executor relies on, with
//! errors that name the offending field (`segments[2].normal`).

use super::types::{
    ContactData, ExitCondition, ForceProfile, NormalPath, Path, Segment, SegmentKind, TaskProgram, MODELS,
};
use crate::error::{CoreError, Result};

/// Largest accepted deviation of a "unit" vector's norm from 1.
pub const UNIT_TOL: f64 = 1e-6;

fn bad(field: &str, reason: impl Into<String>) -> CoreError {
    CoreError::data(field, None, reason)
}

fn finite(field: &str, x: f64) -> Result<()> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(bad(field, format!("non-finite value {x}")))
    }
}

fn nonneg(field: &str, x: f64) -> Result<()> {
    finite(field, x)?;
    if x >= 0.0 {
        Ok(())
    } else {
        Err(bad(field, format!("must be >= 0, got {x}")))
    }
}

fn unit(field: &str, v: &[f64; 3]) -> Result<()> {
    for x in v {
        finite(field, *x)?;
    }
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if (norm - 1.0).abs() <= UNIT_TOL {
        Ok(())
    } else {
        Err(bad(field, format!("must be a unit vector, has norm {norm}")))
    }
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn times(field: &str, t: &[f64], t_start: f64, t_end: f64) -> Result<()> {
    if t.is_empty() {
        return Err(bad(field, "empty"));
    }
    let slack = 1e-9 * (1.0 + t_end.abs());
    for (i, &x) in t.iter().enumerate() {
        if !x.is_finite() {
            return Err(CoreError::data(field, Some(i), format!("non-finite time {x}")));
        }
        if i > 0 && x <= t[i - 1] {
            return Err(CoreError::data(field, Some(i), "times not strictly increasing"));
        }
        if x < t_start - slack || x > t_end + slack {
            return Err(CoreError::data(
                field,
                Some(i),
                format!("time {x} outside the segment [{t_start}, {t_end}]"),
            ));
        }
    }
    Ok(())
}

fn path(field: &str, p: &Path, t_start: f64, t_end: f64) -> Result<()> {
    times(&format!("{field}.t"), &p.t, t_start, t_end)?;
    if p.p.len() != p.t.len() {
        return Err(bad(
            &format!("{field}.p"),
            format!("{} positions for {} times", p.p.len(), p.t.len()),
        ));
    }
    for (i, q) in p.p.iter().enumerate() {
        if q.iter().any(|x| !x.is_finite()) {
            return Err(CoreError::data(format!("{field}.p"), Some(i), "non-finite position"));
        }
    }
    Ok(())
}

fn force_profile(field: &str, fp: &ForceProfile, n_dirs: usize, t_start: f64, t_end: f64) -> Result<()> {
    times(&format!("{field}.t"), &fp.t, t_start, t_end)?;
    if fp.force.len() != fp.t.len() {
        return Err(bad(
            &format!("{field}.force"),
            format!("{} forces for {} times", fp.force.len(), fp.t.len()),
        ));
    }
    forces(&format!("{field}.force"), &fp.force)?;
    if fp.directions.len() != n_dirs {
        return Err(bad(
            &format!("{field}.directions"),
            format!("{} rows for {} constrained directions", fp.directions.len(), n_dirs),
        ));
    }
    for (c, row) in fp.directions.iter().enumerate() {
        let f_row = format!("{field}.directions[{c}]");
        if row.len() != fp.t.len() {
            return Err(bad(&f_row, format!("{} forces for {} times", row.len(), fp.t.len())));
        }
        forces(&f_row, row)?;
    }
    if fp.directions.first().is_some_and(|r| r != &fp.force) {
        return Err(bad(
            &format!("{field}.directions[0]"),
            "must equal force (the normal comes first)",
        ));
    }
    Ok(())
}

fn normal_path(field: &str, np: &NormalPath, normal: &[f64; 3], t_start: f64, t_end: f64) -> Result<()> {
    times(&format!("{field}.t"), &np.t, t_start, t_end)?;
    if np.t.len() < 2 {
        return Err(bad(
            &format!("{field}.t"),
            format!("needs at least 2 times, got {}", np.t.len()),
        ));
    }
    let f_n = format!("{field}.n");
    if np.n.len() != np.t.len() {
        return Err(bad(&f_n, format!("{} normals for {} times", np.n.len(), np.t.len())));
    }
    for (i, n) in np.n.iter().enumerate() {
        let norm = n.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm.is_finite() && (norm - 1.0).abs() <= UNIT_TOL) {
            return Err(CoreError::data(
                f_n.clone(),
                Some(i),
                format!("must be a unit vector, has norm {norm}"),
            ));
        }
        if dot(n, normal) <= 0.0 {
            return Err(CoreError::data(
                f_n.clone(),
                Some(i),
                "points into the surface (against the segment's normal)",
            ));
        }
    }
    Ok(())
}

fn forces(field: &str, v: &[f64]) -> Result<()> {
    for (i, &x) in v.iter().enumerate() {
        if !(x.is_finite() && x >= 0.0) {
            return Err(CoreError::data(
                field.to_string(),
                Some(i),
                format!("must be finite and >= 0, got {x}"),
            ));
        }
    }
    Ok(())
}

fn exit(field: &str, e: &ExitCondition) -> Result<()> {
    match e {
        ExitCondition::ForceAbove { threshold, direction } => {
            nonneg(&format!("{field}.threshold"), *threshold)?;
            unit(&format!("{field}.direction"), direction)
        }
        ExitCondition::ForceBelow { threshold, dwell } => {
            nonneg(&format!("{field}.threshold"), *threshold)?;
            nonneg(&format!("{field}.dwell"), *dwell)
        }
        ExitCondition::PathEnd => Ok(()),
        ExitCondition::Time { duration } => {
            finite(&format!("{field}.duration"), *duration)?;
            if *duration > 0.0 {
                Ok(())
            } else {
                Err(bad(
                    &format!("{field}.duration"),
                    format!("must be > 0 s, got {duration}"),
                ))
            }
        }
    }
}

fn contact(field: &str, c: &ContactData, seg: &Segment) -> Result<()> {
    unit(&format!("{field}.normal"), &c.normal)?;
    let dirs = &c.constrained_directions;
    let f_dirs = format!("{field}.constrained_directions");
    if dirs.is_empty() || dirs.len() > 3 {
        return Err(bad(&f_dirs, format!("expected 1 to 3 directions, got {}", dirs.len())));
    }
    for (i, d) in dirs.iter().enumerate() {
        unit(&format!("{f_dirs}[{i}]"), d)?;
        for (j, e) in dirs.iter().enumerate().take(i) {
            if dot(d, e).abs() > 1e-6 {
                return Err(bad(
                    &format!("{f_dirs}[{i}]"),
                    format!("not orthogonal to direction {j}"),
                ));
            }
        }
    }
    if dot(&dirs[0], &c.normal) < 1.0 - 1e-9 {
        return Err(bad(&f_dirs, "the first direction must be the normal"));
    }
    nonneg(&format!("{field}.stiffness_estimate"), c.stiffness_estimate)?;
    if c.direction_stiffness.len() != dirs.len() {
        return Err(bad(
            &format!("{field}.direction_stiffness"),
            format!("{} values for {} directions", c.direction_stiffness.len(), dirs.len()),
        ));
    }
    for (i, &k) in c.direction_stiffness.iter().enumerate() {
        nonneg(&format!("{field}.direction_stiffness[{i}]"), k)?;
    }
    if let Some(se) = c.normal_std_err_deg {
        nonneg(&format!("{field}.normal_std_err_deg"), se)?;
        if se > 90.0 {
            return Err(bad(
                &format!("{field}.normal_std_err_deg"),
                format!("must be <= 90, got {se}"),
            ));
        }
    }
    if let Some([lo, hi]) = c.stiffness_interval {
        let f = format!("{field}.stiffness_interval");
        nonneg(&f, lo)?;
        nonneg(&f, hi)?;
        if lo > hi {
            return Err(bad(&f, format!("low {lo} above high {hi}")));
        }
    }
    if c.identified && c.unidentified_reason.is_some() {
        let f = format!("{field}.unidentified_reason");
        return Err(bad(&f, "given for an identified constraint"));
    }
    force_profile(
        &format!("{field}.force_profile"),
        &c.force_profile,
        dirs.len(),
        seg.t_start,
        seg.t_end,
    )?;
    path(
        &format!("{field}.tangential_path"),
        &c.tangential_path,
        seg.t_start,
        seg.t_end,
    )?;
    match &c.normal_path {
        Some(np) => normal_path(&format!("{field}.normal_path"), np, &c.normal, seg.t_start, seg.t_end),
        None => Ok(()),
    }
}

impl TaskProgram {
    /// Checks the program: at least one segment; finite, increasing,
    /// non-overlapping time spans; non-empty paths inside their span; unit
    /// normals and orthonormal constrained directions; non-negative
    /// stiffness and forces; valid exit conditions and analysis parameters.
    pub fn validate(&self) -> Result<()> {
        if self.segments.is_empty() {
            return Err(bad("segments", "a program needs at least one segment"));
        }
        for x in self.start_pose {
            finite("start_pose", x)?;
        }
        let a = &self.analysis;
        for (name, v) in [
            ("analysis.f_on", a.f_on),
            ("analysis.f_off", a.f_off),
            ("analysis.dwell", a.dwell),
            ("analysis.window", a.window),
            ("analysis.constrained_ratio", a.constrained_ratio),
            ("analysis.min_segment", a.min_segment),
            ("analysis.onset_sigmas", a.onset_sigmas),
            ("analysis.force_noise", a.force_noise),
            ("analysis.sample_rate", a.sample_rate),
            ("analysis.path_rate", a.path_rate),
        ] {
            nonneg(name, v)?;
        }
        if a.f_off >= a.f_on {
            return Err(bad(
                "analysis.f_off",
                format!("must be < f_on = {}, got {}", a.f_on, a.f_off),
            ));
        }
        for x in a.force_bias {
            finite("analysis.force_bias", x)?;
        }
        if let Some(d) = &a.stream_delay {
            finite("analysis.stream_delay.delay", d.delay)?;
            if let Some(se) = d.std_err {
                nonneg("analysis.stream_delay.std_err", se)?;
            }
        }
        if !MODELS.contains(&a.model.as_str()) {
            return Err(bad(
                "analysis.model",
                format!("expected one of {}, got {:?}", MODELS.join(", "), a.model),
            ));
        }
        let mut prev_end = f64::NEG_INFINITY;
        for (i, s) in self.segments.iter().enumerate() {
            let field = format!("segments[{i}]");
            finite(&format!("{field}.t_start"), s.t_start)?;
            finite(&format!("{field}.t_end"), s.t_end)?;
            if s.t_end <= s.t_start {
                return Err(bad(
                    &format!("{field}.t_end"),
                    format!("must be > t_start = {}, got {}", s.t_start, s.t_end),
                ));
            }
            if s.t_start < prev_end {
                return Err(bad(
                    &format!("{field}.t_start"),
                    format!("overlaps the previous segment (ends at {prev_end})"),
                ));
            }
            prev_end = s.t_end;
            path(&format!("{field}.path"), &s.path, s.t_start, s.t_end)?;
            exit(&format!("{field}.exit"), &s.exit)?;
            match (s.kind, &s.contact) {
                (SegmentKind::Contact, Some(c)) => contact(&field, c, s)?,
                (SegmentKind::Free, None) => {}
                (SegmentKind::Contact, None) => return Err(bad(&field, "a contact segment needs its constraint data")),
                (SegmentKind::Free, Some(_)) => return Err(bad(&field, "a free segment has no constraint data")),
            }
        }
        Ok(())
    }
}
