//! The person: a stepping model that turns "refer to object k from now on" into timed gaze and pointing cues.

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::cue::{
    ArmKeypoints, Glance, GroundTruth, HeadPose, RawObservation, Reference, SimCue, SimModality,
    yaw_pitch_from_direction,
};
use crate::noise::DriftJitter;
use crate::{PersonParams, Scene, SimError};

/// How the person refers to objects (the paper's gesture modality, Table II).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GestureModality {
    /// The person points with the right arm and looks: both cue streams.
    PointingAndGazing,
    /// The person only turns the head: gaze cues only.
    Gazing,
}

/// Random stream ids within one seed, so that each stream's draws do not depend on the others.
const GAZE_STREAM: u64 = 1;
const POINTING_STREAM: u64 = 2;
const BEHAVIOUR_STREAM: u64 = 3;

pub(crate) fn secs_to_ns(secs: f64) -> i64 {
    (secs * 1e9).round() as i64
}

/// Minimum-jerk profile on [0, 1].
fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

fn lerp(a: f64, b: f64, s: f64) -> f64 {
    a + s * (b - a)
}

/// One decision of the person: from `onset_ns` on, move toward `target` (or back to the robot) and stay.
#[derive(Debug, Clone)]
struct Gesture {
    /// Index into the scene's objects, `None` for "look at the robot, arm down".
    target: Option<usize>,
    /// Whether the arm points (modality pointing-and-gazing).
    pointing: bool,
    onset_ns: i64,
    arrive_ns: i64,
    /// Ideal (eye) gaze yaw and pitch at onset, where the movement starts.
    from_gaze: (f64, f64),
    /// Pointing aim point on the table at onset, if the arm was up.
    from_aim: Option<[f64; 2]>,
}

/// A frame clock with a random phase: frame k is at `phase + round(k * period)`.
#[derive(Debug, Clone)]
struct FrameClock {
    phase_ns: i64,
    period_ns: f64,
    index: i64,
}

impl FrameClock {
    fn new<R: Rng>(rng: &mut R, rate_hz: f64) -> Self {
        let period_ns = 1e9 / rate_hz;
        let phase_ns = (rng.random::<f64>() * period_ns).floor() as i64;
        Self { phase_ns, period_ns, index: 0 }
    }

    fn next_ns(&self) -> i64 {
        self.phase_ns + (self.index as f64 * self.period_ns).round() as i64
    }
}

/// The glance schedule of the gesture that is being held.
#[derive(Debug, Clone)]
struct GlanceState {
    /// Index of the gesture this schedule belongs to.
    gesture: usize,
    /// Start of the next glance.
    next_ns: Option<i64>,
    /// The glance under way: object index and end.
    current: Option<(usize, i64)>,
}

/// A simulated person at the table who refers to objects by gaze and pointing.
///
/// Time is simulated, in nanoseconds from 0, and only moves forward: [`Person::poll`] produces every frame due up to
/// `now_ns` in time order, [`Person::set_target`] and [`Person::clear_target`] take effect after the reaction time.
/// The output depends only on the parameters, the scene, the seed and the calls with their times; not on how
/// often `poll` is called. A live publisher passes nanoseconds since it started.
#[derive(Debug, Clone)]
pub struct Person {
    params: PersonParams,
    scene: Scene,
    modality: GestureModality,
    eye: Vector3<f64>,
    shoulder: Vector3<f64>,
    /// Yaw and pitch toward the robot's face: the straight-ahead the head undershoots toward.
    neutral: (f64, f64),
    gestures: Vec<Gesture>,
    /// The latest time handed in by any call.
    now_ns: i64,
    gaze_rng: ChaCha8Rng,
    gaze_clock: FrameClock,
    gaze_noise: [DriftJitter; 3],
    pointing_rng: ChaCha8Rng,
    pointing_clock: FrameClock,
    pointing_noise: [DriftJitter; 2],
    behaviour_rng: ChaCha8Rng,
    glance: GlanceState,
    glances: Vec<Glance>,
}

impl Person {
    /// A person in `scene` looking at the robot with the arm down, modality pointing-and-gazing.
    ///
    /// # Errors
    /// The first rule that `params` or `scene` breaks ([`PersonParams::validate`], [`Scene::validate`]).
    pub fn new(params: PersonParams, scene: Scene, seed: u64) -> Result<Self, SimError> {
        params.validate()?;
        scene.validate()?;
        Ok(Self::new_unchecked(params, scene, seed))
    }

    /// [`Person::new`] for inputs already validated.
    pub(crate) fn new_unchecked(params: PersonParams, scene: Scene, seed: u64) -> Self {
        let stream = |id| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(id);
            rng
        };
        let mut gaze_rng = stream(GAZE_STREAM);
        let mut pointing_rng = stream(POINTING_STREAM);
        let gaze_clock = FrameClock::new(&mut gaze_rng, params.gaze_rate_hz);
        let gaze_noise = [(); 3].map(|()| DriftJitter::new(&mut gaze_rng));
        let pointing_clock = FrameClock::new(&mut pointing_rng, params.pointing_rate_hz);
        let pointing_noise = [(); 2].map(|()| DriftJitter::new(&mut pointing_rng));
        let eye = Vector3::new(scene.person_x_m, scene.person_y_m, params.eye_height_m - params.table_height_m);
        let shoulder = Vector3::new(
            scene.person_x_m + params.shoulder_offset_m,
            scene.person_y_m,
            params.shoulder_height_m - params.table_height_m,
        );
        let robot = Vector3::from(scene.robot_face_m);
        let neutral = yaw_pitch_from_direction((robot - eye).into());
        let rest = Gesture {
            target: None,
            pointing: false,
            onset_ns: i64::MIN,
            arrive_ns: i64::MIN,
            from_gaze: neutral,
            from_aim: None,
        };
        Self {
            params,
            scene,
            modality: GestureModality::PointingAndGazing,
            eye,
            shoulder,
            neutral,
            gestures: vec![rest],
            now_ns: 0,
            gaze_rng,
            gaze_clock,
            gaze_noise,
            pointing_rng,
            pointing_clock,
            pointing_noise,
            behaviour_rng: stream(BEHAVIOUR_STREAM),
            glance: GlanceState { gesture: 0, next_ns: None, current: None },
            glances: Vec::new(),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &PersonParams {
        &self.params
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The modality used by the next `set_target`.
    pub fn modality(&self) -> GestureModality {
        self.modality
    }

    /// Sets the modality for the following `set_target` calls; the gesture under way keeps its own.
    pub fn set_modality(&mut self, modality: GestureModality) {
        self.modality = modality;
    }

    /// Head (eye) position, table frame, metres.
    pub fn eye_position(&self) -> [f64; 3] {
        self.eye.into()
    }

    /// Right-shoulder position, table frame, metres.
    pub fn shoulder_position(&self) -> [f64; 3] {
        self.shoulder.into()
    }

    /// The person decides at `now_ns` to refer to `object_id`: after the reaction time the head (and, with
    /// pointing, the arm) moves there over the movement time and stays until the next decision.
    /// A `now_ns` earlier than a time already handed in counts as that time.
    ///
    /// # Errors
    /// [`SimError::UnknownObject`] if the scene has no such object; nothing changes then.
    pub fn set_target(&mut self, object_id: u32, now_ns: i64) -> Result<(), SimError> {
        let index =
            self.scene.objects.iter().position(|o| o.id == object_id).ok_or(SimError::UnknownObject { object_id })?;
        self.push_gesture(Some(index), now_ns);
        Ok(())
    }

    /// The person decides at `now_ns` to stop referring: after the reaction time the arm drops and the head
    /// turns back to the robot.
    pub fn clear_target(&mut self, now_ns: i64) {
        self.push_gesture(None, now_ns);
    }

    pub(crate) fn set_target_index(&mut self, index: usize, now_ns: i64) {
        self.push_gesture(Some(index), now_ns);
    }

    fn push_gesture(&mut self, target: Option<usize>, now_ns: i64) {
        self.now_ns = self.now_ns.max(now_ns);
        let previous_onset = self.gestures.last().map_or(i64::MIN, |g| g.onset_ns);
        let onset_ns = (self.now_ns + secs_to_ns(self.params.reaction_secs)).max(previous_onset);
        let current = self.gesture_at(onset_ns);
        let gesture = Gesture {
            target,
            pointing: self.modality == GestureModality::PointingAndGazing,
            onset_ns,
            arrive_ns: onset_ns + secs_to_ns(self.params.movement_secs),
            from_gaze: self.ideal_gaze(current, onset_ns),
            from_aim: self.aim_point(current, onset_ns),
        };
        self.gestures.push(gesture);
    }

    /// Appends every cue due up to and including `now_ns` to `out`, in time order; returns how many.
    /// Dropped frames are not appended. Times before the latest one handed in produce nothing.
    pub fn poll(&mut self, now_ns: i64, out: &mut Vec<SimCue>) -> usize {
        self.now_ns = self.now_ns.max(now_ns);
        let before = out.len();
        loop {
            let gaze_ns = self.gaze_clock.next_ns();
            let pointing_ns = self.pointing_clock.next_ns();
            if gaze_ns.min(pointing_ns) > now_ns {
                break;
            }
            if gaze_ns <= pointing_ns {
                self.gaze_clock.index += 1;
                if let Some(cue) = self.gaze_frame(gaze_ns) {
                    out.push(cue);
                }
            } else {
                self.pointing_clock.index += 1;
                if let Some(cue) = self.pointing_frame(pointing_ns) {
                    out.push(cue);
                }
            }
        }
        out.len() - before
    }

    /// The ground truth so far, with open spans closed at `until_ns` and nothing after it.
    pub fn ground_truth(&self, until_ns: i64) -> GroundTruth {
        let mut references: Vec<Reference> = Vec::new();
        for (i, g) in self.gestures.iter().enumerate() {
            let end_ns = self.gestures.get(i + 1).map_or(until_ns, |n| n.onset_ns).min(until_ns);
            let Some(target) = g.target else { continue };
            if g.onset_ns >= end_ns {
                continue;
            }
            let object_id = self.scene.objects[target].id;
            match references.last_mut() {
                Some(last) if last.object_id == object_id && last.end_ns == g.onset_ns => last.end_ns = end_ns,
                _ => references.push(Reference { object_id, start_ns: g.onset_ns, end_ns }),
            }
        }
        let glances = self
            .glances
            .iter()
            .filter(|gl| gl.start_ns < until_ns)
            .map(|gl| {
                let next_onset =
                    self.gestures.iter().map(|g| g.onset_ns).find(|&o| o > gl.start_ns).unwrap_or(i64::MAX);
                Glance { end_ns: gl.end_ns.min(next_onset).min(until_ns), ..*gl }
            })
            .collect();
        GroundTruth { references, glances }
    }

    /// Index of the gesture in force at `t_ns`.
    fn gesture_at(&self, t_ns: i64) -> usize {
        self.gestures.iter().rposition(|g| g.onset_ns <= t_ns).unwrap_or(0)
    }

    fn object_centre(&self, index: usize) -> Vector3<f64> {
        let o = &self.scene.objects[index];
        Vector3::new(o.x_m, o.y_m, 0.0)
    }

    fn gaze_angles_to(&self, index: usize) -> (f64, f64) {
        yaw_pitch_from_direction((self.object_centre(index) - self.eye).into())
    }

    /// Eye-gaze yaw and pitch at `t_ns` under gesture `gi`, without glances.
    fn ideal_gaze(&self, gi: usize, t_ns: i64) -> (f64, f64) {
        let g = &self.gestures[gi];
        let dest = g.target.map_or(self.neutral, |i| self.gaze_angles_to(i));
        if t_ns >= g.arrive_ns {
            return dest;
        }
        let s = min_jerk((t_ns - g.onset_ns) as f64 / (g.arrive_ns - g.onset_ns) as f64);
        (lerp(g.from_gaze.0, dest.0, s), lerp(g.from_gaze.1, dest.1, s))
    }

    /// Where the arm points on the table at `t_ns` under gesture `gi`; `None` while the arm is down or rising.
    fn aim_point(&self, gi: usize, t_ns: i64) -> Option<[f64; 2]> {
        let g = &self.gestures[gi];
        let target = g.target.filter(|_| g.pointing)?;
        let o = &self.scene.objects[target];
        let dest = [o.x_m, o.y_m];
        if t_ns >= g.arrive_ns {
            return Some(dest);
        }
        let from = g.from_aim?;
        let s = min_jerk((t_ns - g.onset_ns) as f64 / (g.arrive_ns - g.onset_ns) as f64);
        Some([lerp(from[0], dest[0], s), lerp(from[1], dest[1], s)])
    }

    /// The object (index) glanced at at `t_ns`, advancing the glance schedule of gesture `gi`.
    fn glance_at(&mut self, gi: usize, t_ns: i64) -> Option<usize> {
        if self.glance.gesture != gi {
            let g = &self.gestures[gi];
            let can_glance = g.target.is_some()
                && self.scene.objects.len() >= 2
                && self.params.glance_rate_hz > 0.0
                && self.params.glance_secs > 0.0;
            let arrive_ns = g.arrive_ns;
            let next_ns = if can_glance { Some(arrive_ns + self.glance_interval_ns()) } else { None };
            self.glance = GlanceState { gesture: gi, next_ns, current: None };
        }
        let target = self.gestures[gi].target;
        while let Some(start_ns) = self.glance.next_ns
            && start_ns <= t_ns
        {
            // Uniform over the objects other than the target.
            let others = self.scene.objects.len() - 1;
            let mut pick = self.behaviour_rng.random_range(0..others);
            if target.is_some_and(|t| pick >= t) {
                pick += 1;
            }
            let end_ns = start_ns + secs_to_ns(self.params.glance_secs);
            self.glance.current = Some((pick, end_ns));
            self.glances.push(Glance { object_id: self.scene.objects[pick].id, start_ns, end_ns });
            self.glance.next_ns = Some(start_ns + self.glance_interval_ns());
        }
        match self.glance.current {
            Some((object, end_ns)) if t_ns < end_ns => Some(object),
            _ => None,
        }
    }

    /// An exponential waiting time between glance starts (a Poisson process), at least 1 ns.
    fn glance_interval_ns(&mut self) -> i64 {
        let u: f64 = self.behaviour_rng.random();
        secs_to_ns(-(1.0 - u).ln() / self.params.glance_rate_hz).max(1)
    }

    fn gaze_frame(&mut self, t_ns: i64) -> Option<SimCue> {
        let p = &self.params;
        let (share, tau) = (p.drift_share, p.drift_tau_secs);
        let sigmas = [p.head_yaw_sigma_rad, p.head_pitch_sigma_rad, p.head_roll_sigma_rad];
        let mut err = [0.0; 3];
        for ((e, noise), sigma) in err.iter_mut().zip(&mut self.gaze_noise).zip(sigmas) {
            *e = noise.sample(&mut self.gaze_rng, t_ns, sigma, share, tau);
        }
        let keep = self.gaze_rng.random::<f64>() < self.params.keep_probability;

        let gi = self.gesture_at(t_ns);
        let glance = self.glance_at(gi, t_ns);
        let ideal = glance.map_or_else(|| self.ideal_gaze(gi, t_ns), |o| self.gaze_angles_to(o));
        let g = &self.gestures[gi];
        let aim = glance.or(g.target.filter(|_| t_ns >= g.arrive_ns));
        if !keep {
            return None;
        }
        let p = &self.params;
        let yaw_rad = lerp(self.neutral.0, ideal.0, p.head_yaw_ratio) + err[0] + p.gaze_bias_left_rad;
        let pitch_rad = lerp(self.neutral.1, ideal.1, p.head_pitch_ratio) + err[1] + p.gaze_bias_up_rad;
        let head = HeadPose { position: self.eye.into(), yaw_rad, pitch_rad, roll_rad: err[2] };
        Some(SimCue {
            stamp_ns: t_ns,
            modality: SimModality::Gaze,
            origin: head.position,
            direction: head.direction(),
            raw: RawObservation::Head(head),
            aim_object_id: aim.map(|i| self.scene.objects[i].id),
        })
    }

    fn pointing_frame(&mut self, t_ns: i64) -> Option<SimCue> {
        let p = &self.params;
        let (share, tau) = (p.drift_share, p.drift_tau_secs);
        let sigma = p.pointing_sigma_rad;
        let err_right = self.pointing_noise[0].sample(&mut self.pointing_rng, t_ns, sigma, share, tau);
        let err_up = self.pointing_noise[1].sample(&mut self.pointing_rng, t_ns, sigma, share, tau);
        let keep = self.pointing_rng.random::<f64>() < self.params.keep_probability;

        let gi = self.gesture_at(t_ns);
        let aim = self.aim_point(gi, t_ns)?;
        if !keep {
            return None;
        }
        let p = &self.params;
        let to_aim = Vector3::new(aim[0], aim[1], 0.0) - self.shoulder;
        let ideal = to_aim.try_normalize(f64::EPSILON).unwrap_or_else(Vector3::y);
        let wrist = self.shoulder + p.reach_m * ideal;
        // A frame perpendicular to the ideal ray: `right` horizontal, `up` in the vertical plane of the ray.
        let right = ideal.cross(&Vector3::z()).try_normalize(f64::EPSILON).unwrap_or_else(Vector3::x);
        let up = right.cross(&ideal);
        let a = err_right - p.pointing_bias_left_rad;
        let b = err_up + p.pointing_bias_up_rad;
        let theta = a.hypot(b);
        let forearm =
            if theta > 0.0 { theta.cos() * ideal + theta.sin() / theta * (a * right + b * up) } else { ideal };
        let elbow = wrist - p.forearm_m * forearm;
        let g = &self.gestures[gi];
        Some(SimCue {
            stamp_ns: t_ns,
            modality: SimModality::Pointing,
            origin: wrist.into(),
            direction: (wrist - elbow).into(),
            raw: RawObservation::Arm(ArmKeypoints { elbow: elbow.into(), wrist: wrist.into() }),
            aim_object_id: g.target.filter(|_| t_ns >= g.arrive_ns).map(|i| self.scene.objects[i].id),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_jerk_runs_from_zero_to_one_monotonically() {
        assert_eq!(min_jerk(0.0), 0.0);
        assert_eq!(min_jerk(1.0), 1.0);
        assert!((min_jerk(0.5) - 0.5).abs() < 1e-12);
        let xs: Vec<f64> = (0..=100).map(|k| min_jerk(f64::from(k) / 100.0)).collect();
        assert!(xs.windows(2).all(|w| w[1] >= w[0]));
    }

    #[test]
    fn frame_clock_does_not_drift() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut clock = FrameClock::new(&mut rng, 15.0);
        let start = clock.next_ns();
        clock.index = 15_000;
        assert_eq!(clock.next_ns() - start, 1_000_000_000_000);
    }
}
