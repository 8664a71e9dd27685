//! The cue stream every method sees: the simulator's rays with their table hit points.

use orr_core::{GAZE, Object, POINTING, Ray, RecognizerConfig};
use orr_sim::{Scene, SimCue, SimModality, Trial};

/// One cue as every method gets it: the ray and where it meets the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvalCue {
    /// When it was observed, nanoseconds of simulated time.
    pub stamp_ns: i64,
    /// [`GAZE`] or [`POINTING`].
    pub modality: usize,
    /// Ray origin, table frame, metres.
    pub origin: [f64; 3],
    /// Ray direction, table frame (any length).
    pub direction: [f64; 3],
    /// Hit point x on the table, metres.
    pub x_m: f64,
    /// Hit point y on the table, metres.
    pub y_m: f64,
}

impl EvalCue {
    /// A cue from a hit point alone (for hand-made tests): a vertical ray from 1 m above the point.
    pub fn point(stamp_ns: i64, modality: usize, x_m: f64, y_m: f64) -> Self {
        Self { stamp_ns, modality, origin: [x_m, y_m, 1.0], direction: [0.0, 0.0, -1.0], x_m, y_m }
    }
}

/// The modality index of a simulator cue in the paper preset.
pub fn modality_index(m: SimModality) -> usize {
    match m {
        SimModality::Gaze => GAZE,
        SimModality::Pointing => POINTING,
    }
}

/// The cues of a trial that meet the table within the paper preset's off-table margin, in time order.
///
/// Rays that miss (the person looks at the robot) or land farther off the table than the recogniser accepts are
/// dropped for every method alike, so all methods see the same stream. The second value counts the dropped cues.
pub fn table_cues(cues: &[SimCue], width_m: f64, depth_m: f64) -> (Vec<EvalCue>, usize) {
    let margin = RecognizerConfig::paper().off_table_margin_m;
    let mut out = Vec::with_capacity(cues.len());
    for c in cues {
        let Ok(ray) = Ray::new(c.origin, c.direction) else { continue };
        let Ok(hit) = ray.hit_table() else { continue };
        let inside =
            hit.x_m >= -margin && hit.y_m >= -margin && hit.x_m <= width_m + margin && hit.y_m <= depth_m + margin;
        if inside {
            out.push(EvalCue {
                stamp_ns: c.stamp_ns,
                modality: modality_index(c.modality),
                origin: c.origin,
                direction: c.direction,
                x_m: hit.x_m,
                y_m: hit.y_m,
            });
        }
    }
    let dropped = cues.len() - out.len();
    (out, dropped)
}

/// The recogniser's objects for a simulator scene.
pub fn scene_objects(scene: &Scene) -> Vec<Object> {
    scene
        .objects
        .iter()
        .map(|o| Object { id: o.id, x_m: o.x_m, y_m: o.y_m, radius_m: o.radius_m, label: o.label.clone() })
        .collect()
}

/// The table cues of a trial and its objects.
pub fn trial_inputs(trial: &Trial) -> (Vec<EvalCue>, Vec<Object>) {
    let scene = &trial.spec.scene;
    let (cues, _) = table_cues(&trial.cues, scene.width_m, scene.depth_m);
    (cues, scene_objects(scene))
}
