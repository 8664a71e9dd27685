//! The sensitivity sweep: one parameter of the field at a time around the paper preset, and the simulator's noise
//! scale for every method.

use dnf_core::{KernelSpec, Length};
use indicatif::ProgressBar;
use orr_core::{GAZE, POINTING, RecognizerConfig};
use orr_sim::PersonParams;

use crate::{Cell, EvalError, Evaluation, MethodSpec, evaluate, presets};

/// One field variant of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Which parameter is varied: `kernel`, `n_consecutive`, `variances`, `cue_timeout`, `tuned`, `noise_scale`,
    /// `person`.
    pub group: &'static str,
    /// The value as a label, e.g. `sigma 0.7 cells`.
    pub label: String,
    /// The method run (for `noise_scale`, one of several methods).
    pub method: String,
    /// The person's noise scale.
    pub noise_scale: f64,
    /// Outcomes per condition, in [`orr_sim::conditions`] order.
    pub cells: Vec<Cell>,
}

impl Variant {
    /// Mean success rate over the four conditions.
    pub fn mean_success(&self) -> f64 {
        self.cells.iter().map(|c| c.success.p).sum::<f64>() / self.cells.len().max(1) as f64
    }
}

/// The field variants of the sweep: `(group, label, config)`, the paper preset's value marked `(paper)`.
pub fn field_variants() -> Vec<(&'static str, String, RecognizerConfig)> {
    let paper = RecognizerConfig::paper;
    let mut out = Vec::new();
    for (sigma, label) in [
        (Length::Cells(0.5), "0.5 cells".to_owned()),
        (Length::Cells(0.7), "0.7 cells (paper)".to_owned()),
        (Length::Cells(1.0), "1.0 cells".to_owned()),
        (Length::Cells(1.5), "1.5 cells".to_owned()),
        (Length::Cells(2.0), "2.0 cells".to_owned()),
        (Length::Metres(0.035), "0.035 m (= 0.7 cells)".to_owned()),
        (Length::Metres(0.7), "0.7 m".to_owned()),
    ] {
        let mut c = paper();
        c.kernel = KernelSpec::PaperEq2 { sigma };
        out.push(("kernel", format!("sigma {label}"), c));
    }
    for n in [1, 2, 3, 5, 8] {
        let mut c = paper();
        c.recognition.n_consecutive = n;
        let mark = if n == 3 { " (paper)" } else { "" };
        out.push(("n_consecutive", format!("n {n}{mark}"), c));
    }
    for (g, p) in [(0.03, 0.06), (0.06, 0.03), (0.01, 0.01), (0.03, 0.03), (0.06, 0.06), (0.12, 0.03), (0.12, 0.06)] {
        let mut c = paper();
        c.modalities[GAZE].variance_m2 = g;
        c.modalities[POINTING].variance_m2 = p;
        let mark = match (g, p) {
            (0.03, 0.06) => " (paper)",
            (0.06, 0.03) => " (swapped)",
            _ => "",
        };
        out.push(("variances", format!("gaze {g} / pointing {p}{mark}"), c));
    }
    for t in [0.25, 0.5, 1.0, 2.0] {
        let mut c = paper();
        c.cue_timeout_secs = t;
        let mark = if t == 1.0 { " (paper)" } else { "" };
        out.push(("cue_timeout", format!("timeout {t} s{mark}"), c));
    }
    out
}

/// The tuned preset and what each of its changes is worth: `(label, config)`.
pub fn tuned_variants() -> Vec<(String, RecognizerConfig)> {
    let t = presets::tuned;
    let mut out = vec![("tuned preset".to_owned(), t())];
    let mut c = t();
    c.objects.amplitude = 1.0;
    out.push(("tuned, amplitude 1.0".into(), c));
    let mut c = t();
    c.objects.amplitude = 1.5;
    out.push(("tuned, amplitude 1.5".into(), c));
    let mut c = t();
    c.kernel = KernelSpec::PaperEq2 { sigma: Length::Cells(0.7) };
    out.push(("tuned, kernel 0.7 cells".into(), c));
    let mut c = t();
    c.field.tau_secs = 0.2;
    c.field.c_mem = 0.2;
    out.push(("tuned, tau 0.2 s, c_mem 0.2".into(), c));
    let mut c = t();
    for m in &mut c.modalities {
        m.variance_mode = orr_core::VarianceMode::Fixed;
    }
    out.push(("tuned, fixed variances".into(), c));
    out
}

/// Noise scales of the sweep.
pub const NOISE_SCALES: [f64; 5] = [0.0, 0.5, 1.0, 1.5, 2.0];

/// Runs the sweep: every field variant on `trials` trials per condition at the calibrated noise level, then every
/// method of the main evaluation (paper and tuned field, the baselines) at each noise scale and for each of the
/// [`person_variants`].
///
/// # Errors
/// As [`evaluate`].
pub fn sweep(trials: usize, seed: u64, progress: &ProgressBar) -> Result<Vec<Variant>, EvalError> {
    let variants = field_variants();
    let mut specs: Vec<MethodSpec> = variants.iter().map(|(_, label, c)| MethodSpec::field(label, c.clone())).collect();
    let tuned = tuned_variants();
    specs.extend(tuned.iter().map(|(label, c)| MethodSpec::field(label, c.clone())));
    let eval = evaluate(&PersonParams::default(), &specs, trials, seed, progress)?;
    let groups =
        variants.iter().map(|(g, l, _)| (*g, l.clone())).chain(tuned.iter().map(|(l, _)| ("tuned", l.clone())));
    let mut out: Vec<Variant> = groups
        .enumerate()
        .map(|(m, (group, label))| Variant {
            group,
            label,
            method: "field".into(),
            noise_scale: 1.0,
            cells: cells_of(&eval, m),
        })
        .collect();
    let methods = presets::compared_methods();
    for scale in NOISE_SCALES {
        let eval = evaluate(&PersonParams::with_noise_scale(scale), &methods, trials, seed, progress)?;
        for (m, name) in eval.methods.iter().enumerate() {
            out.push(Variant {
                group: "noise_scale",
                label: format!("noise x{scale}"),
                method: name.clone(),
                noise_scale: scale,
                cells: cells_of(&eval, m),
            });
        }
    }
    for (label, person) in person_variants() {
        let eval = evaluate(&person, &methods, trials, seed, progress)?;
        for (m, name) in eval.methods.iter().enumerate() {
            out.push(Variant {
                group: "person",
                label: label.into(),
                method: name.clone(),
                noise_scale: 1.0,
                cells: cells_of(&eval, m),
            });
        }
    }
    Ok(out)
}

/// Diagnostic persons (not presets to tune toward): the calibrated person without the head's undershoot in pitch,
/// then in pitch and yaw, to show what the undershoot does to each method.
pub fn person_variants() -> Vec<(&'static str, PersonParams)> {
    let no_pitch = PersonParams { head_pitch_ratio: 1.0, ..PersonParams::default() };
    let none = PersonParams { head_yaw_ratio: 1.0, ..no_pitch.clone() };
    vec![("no head-pitch undershoot", no_pitch), ("no head undershoot", none)]
}

/// Trial-and-condition tasks the sweep runs, for a progress bar.
pub fn sweep_tasks(trials: usize) -> u64 {
    (trials * 4 * (1 + NOISE_SCALES.len() + person_variants().len())) as u64
}

fn cells_of(eval: &Evaluation, m: usize) -> Vec<Cell> {
    (0..4).filter_map(|c| eval.cell(m, c).cloned()).collect()
}
