//! What is measured on a decision timeline, and the confidence intervals of the aggregates.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The outcome of one reference (one referenced object over its time span) for one method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// The decision at the last tick at or before the reference's end (the end of its hold) is the referenced
    /// object.
    pub success: bool,
    /// The first object recognised during the reference is the referenced one (the robot of the paper turns to
    /// the first object it recognises); false if nothing is recognised.
    pub first_correct: bool,
    /// Seconds from the reference's onset to the first tick whose decision is the referenced object; `None` if
    /// that never happens before the reference ends.
    pub time_to_recognition_secs: Option<f64>,
    /// Ticks during the reference where the decision changes to a wrong object (from nothing, the right object or
    /// another wrong one): the wrong recognitions.
    pub wrong_switches: u32,
    /// The method asked "this one or that one?" at some tick of the reference.
    pub asked: bool,
    /// Wrong recognitions at a tick where the method asked then or earlier in the reference: a robot that asks
    /// instead of acting would not have acted on them.
    pub wrong_prevented: u32,
}

/// Scores one reference, `target` held from `start_ns` (movement onset) to `end_ns` (the next onset, exclusive),
/// on a timeline of `(tick time, decision)` in increasing time.
///
/// Ticks in `[start_ns, end_ns)` belong to the reference; the decision before its first tick is that of the last
/// earlier tick (none if there is none). `asks[i]` says whether the method asked at tick `i` (missing: no).
pub fn score(timeline: &[(i64, Option<u32>)], asks: &[bool], target: u32, start_ns: i64, end_ns: i64) -> Outcome {
    score_with(timeline, asks, target, start_ns, end_ns, false)
}

/// Scores a later reference of a trial, a switch from the previous object to `target`, as [`score`] but with
/// `first_correct` meaning the **first new recognition** is right: the first object recognised during the reference
/// other than the one still recognised at its onset (the previous reference's) is `target`. If the decision at the
/// onset already is `target`, the first recognition in the reference counts as for [`score`]. Success, time to
/// recognition (here the time to switch) and wrong recognitions are defined as for [`score`].
pub fn score_switch(
    timeline: &[(i64, Option<u32>)],
    asks: &[bool],
    target: u32,
    start_ns: i64,
    end_ns: i64,
) -> Outcome {
    score_with(timeline, asks, target, start_ns, end_ns, true)
}

fn score_with(
    timeline: &[(i64, Option<u32>)],
    asks: &[bool],
    target: u32,
    start_ns: i64,
    end_ns: i64,
    skip_held: bool,
) -> Outcome {
    // The decision in force at the onset: the last tick before it.
    let held = timeline.iter().take_while(|(t, _)| *t < start_ns).last().and_then(|&(_, d)| d);
    let skip = held.filter(|&id| skip_held && id != target);
    let mut asked = false;
    let mut wrong_prevented = 0;
    let mut previous = None;
    let mut last = None;
    let mut first_recognised = None;
    let mut ttr = None;
    let mut wrong_switches = 0;
    for (i, &(t, d)) in timeline.iter().enumerate() {
        if t < start_ns {
            previous = d;
            continue;
        }
        if t >= end_ns {
            break;
        }
        asked |= asks.get(i).copied().unwrap_or(false);
        if d != previous && d.is_some_and(|id| id != target) {
            wrong_switches += 1;
            wrong_prevented += u32::from(asked);
        }
        if first_recognised.is_none() && d.is_some() && d != skip {
            first_recognised = d;
        }
        if ttr.is_none() && d == Some(target) {
            ttr = Some((t - start_ns) as f64 * 1e-9);
        }
        previous = d;
        last = Some(d);
    }
    Outcome {
        success: last.flatten() == Some(target),
        first_correct: first_recognised == Some(target),
        time_to_recognition_secs: ttr,
        wrong_switches,
        asked,
        wrong_prevented,
    }
}

/// The two-sided 95 % z value.
pub const Z95: f64 = 1.959_963_984_540_054;

/// Wilson score interval of `successes` out of `n` at normal quantile `z`; `(0, 1)` for `n = 0`.
pub fn wilson(successes: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n_f = n as f64;
    let p = successes as f64 / n_f;
    let z2 = z * z;
    let denom = 1.0 + z2 / n_f;
    let centre = (p + z2 / (2.0 * n_f)) / denom;
    let half = z / denom * (p * (1.0 - p) / n_f + z2 / (4.0 * n_f * n_f)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The `q` quantile (0..=1) of sorted values by linear interpolation between order statistics (R's type 7);
/// `None` for no values.
pub fn quantile_sorted(sorted: &[f64], q: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let h = (n - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

/// The `q` quantile of unsorted values (see [`quantile_sorted`]).
pub fn quantile(values: &[f64], q: f64) -> Option<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    quantile_sorted(&v, q)
}

/// Mean; `None` for no values.
pub fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// Percentile bootstrap 95 % interval of `statistic` over `resamples` resamples drawn with a ChaCha8 stream seeded
/// by `seed`; `None` for no values.
pub fn bootstrap_ci(
    values: &[f64],
    statistic: impl Fn(&[f64]) -> Option<f64>,
    resamples: usize,
    seed: u64,
) -> Option<(f64, f64)> {
    if values.is_empty() || resamples == 0 {
        return None;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut sample = vec![0.0; values.len()];
    let mut stats = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        for s in &mut sample {
            *s = values[rng.random_range(0..values.len())];
        }
        if let Some(v) = statistic(&sample) {
            stats.push(v);
        }
    }
    stats.sort_by(f64::total_cmp);
    Some((quantile_sorted(&stats, 0.025)?, quantile_sorted(&stats, 0.975)?))
}
