//! The field presets compared and the list of methods of the main evaluation.

use dnf_core::{KernelSpec, Length};
use orr_core::{GAZE, POINTING, RecognizerConfig, VarianceMode};

use crate::MethodSpec;

/// The paper preset as `orr-core` ships it (Table I and the choices of docs/MODEL.md).
pub fn paper() -> RecognizerConfig {
    RecognizerConfig::paper()
}

/// The preset the sweep recommends (see docs/EVALUATION.md for the evidence): the paper preset with
///
/// - the variances swapped to the text's reading (gaze 0.06 m^2, broader than pointing 0.03 m^2) and used as floors
///   under the variance derived from each ray's length and incidence (`variance_mode = "derived"`);
/// - a slower, more integrating field: `tau_secs` 0.5 (paper 0.2), `c_mem` 0.5 (paper 0.2);
/// - the Eq. 2 kernel at sigma = 1.0 cells (paper 0.7);
/// - object map amplitude 1.25 (paper 1.0), so a gaze hit that lands beyond the object still lifts the field over
///   its threshold (1.5 is too much: the peak then spills onto a neighbour 5 cm away even without noise).
///
/// Chosen on the sweep's trials (seed 2), reported on the run's (seed 1).
pub fn tuned() -> RecognizerConfig {
    let mut c = RecognizerConfig::paper();
    c.modalities[GAZE].variance_m2 = 0.06;
    c.modalities[POINTING].variance_m2 = 0.03;
    for m in &mut c.modalities {
        m.variance_mode = VarianceMode::Derived;
    }
    c.field.tau_secs = 0.5;
    c.field.c_mem = 0.5;
    c.kernel = KernelSpec::PaperEq2 { sigma: Length::Cells(1.0) };
    c.objects.amplitude = 1.25;
    c
}

/// The methods of the main evaluation, in table order: the field with the paper and the tuned presets, then the
/// four baselines.
pub fn compared_methods() -> Vec<MethodSpec> {
    let mut m = vec![MethodSpec::field("field (paper)", paper()), MethodSpec::field("field (tuned)", tuned())];
    m.extend(MethodSpec::baselines());
    m
}
