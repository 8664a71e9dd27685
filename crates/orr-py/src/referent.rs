//! `orr.Referent`: what the recogniser reports for one person at one tick.

use orr_core::Referent;
use pyo3::prelude::*;

/// The recogniser's report for one person at one tick (immutable).
#[pyclass(name = "Referent", module = "orr", frozen, eq)]
#[derive(PartialEq)]
pub struct PyReferent(pub(crate) Referent);

#[pymethods]
impl PyReferent {
    /// The person.
    #[getter]
    fn person_id(&self) -> u32 {
        self.0.person_id
    }

    /// `"idle"` (no active cue), `"tracking"` (cues, nothing recognised yet) or `"recognized"`.
    #[getter]
    fn state(&self) -> &'static str {
        self.0.state.as_str()
    }

    /// The recognised object's id, or None unless the state is `"recognized"`.
    #[getter]
    fn object_id(&self) -> Option<u32> {
        self.0.object_id
    }

    /// The object the field's peak selects this tick, if any.
    #[getter]
    fn candidate_id(&self) -> Option<u32> {
        self.0.candidate_id
    }

    /// The runner-up object, if any.
    #[getter]
    fn runner_up_id(&self) -> Option<u32> {
        self.0.runner_up_id
    }

    /// Consecutive ticks the candidate has been selected.
    #[getter]
    fn streak(&self) -> u32 {
        self.0.streak
    }

    /// Softmax mass (Eq. 7) of the field around the candidate, in [0, 1]; 0 without a candidate.
    #[getter]
    fn confidence(&self) -> f32 {
        self.0.confidence
    }

    /// The runner-up's softmax mass over the candidate's, in [0, 1]: 1 means "this one or that one?".
    #[getter]
    fn ambiguity(&self) -> f32 {
        self.0.ambiguity
    }

    /// "This one or that one?": `(candidate, runner_up)` once the two have stayed close in evidence for the
    /// configured time (`recognition.clarify_secs`), else None. A robot can ask instead of acting on a guess.
    #[getter]
    fn clarify(&self) -> Option<(u32, u32)> {
        self.0.clarify.map(|[a, b]| (a, b))
    }

    /// Centre `(x, y)` of the field's most active unit, metres (table frame).
    #[getter]
    fn peak(&self) -> (f64, f64) {
        (self.0.peak_x_m, self.0.peak_y_m)
    }

    /// Activation of the most active unit.
    #[getter]
    fn peak_value(&self) -> f32 {
        self.0.peak_u
    }

    /// Recogniser time of the tick, nanoseconds.
    #[getter]
    fn stamp_ns(&self) -> i64 {
        self.0.stamp_ns
    }

    /// Tick counter.
    #[getter]
    fn tick(&self) -> u64 {
        self.0.tick
    }

    fn __repr__(&self) -> String {
        let r = &self.0;
        let id = |v: Option<u32>| v.map_or_else(|| "None".to_owned(), |v| v.to_string());
        format!(
            "Referent(person_id={}, state='{}', object_id={}, candidate_id={}, streak={}, confidence={:.3}, \
             ambiguity={:.3}, clarify={}, peak=({:.3}, {:.3}))",
            r.person_id,
            r.state.as_str(),
            id(r.object_id),
            id(r.candidate_id),
            r.streak,
            r.confidence,
            r.ambiguity,
            r.clarify.map_or_else(|| "None".to_owned(), |[a, b]| format!("({a}, {b})")),
            r.peak_x_m,
            r.peak_y_m
        )
    }
}
