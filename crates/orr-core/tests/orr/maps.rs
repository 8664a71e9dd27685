//! The paper preset really forms peaks: the interaction does its work instead of low-pass filtering the input.

use orr_core::{Cue, GAZE, Object, POINTING, Recognizer, RecognizerConfig};

#[test]
fn the_preset_forms_a_self_excited_peak_that_inhibits_its_neighbours() {
    let mut rec = Recognizer::new(RecognizerConfig::paper()).unwrap();
    rec.set_objects(&[Object::new(1, 1.025, 0.525, 0.04)]).unwrap();
    for _ in 0..20 {
        let t = rec.now_ns();
        rec.observe(Cue::point(POINTING, 1.025, 0.525).at(t)).unwrap();
        rec.observe(Cue::point(GAZE, 1.025, 0.525).at(t)).unwrap();
        rec.step();
    }
    let grid = *rec.grid();
    let field = rec.field(0).unwrap();
    let stimulus = rec.attention(0).unwrap();
    let h = rec.config().field.h as f32;
    let (row, col) = grid.cell_at(1.025, 0.525).unwrap();
    let at = |r: usize, c: usize| r * grid.cols + c;
    let centre = at(row, col);
    // At rest under a constant input the field would sit at h + S. The peak rises far above (self-excitation),
    // and the next cells sit below their own h + S (lateral inhibition), although their input is supra-threshold.
    assert!(stimulus[centre] > 0.9, "object and gesture peak together: S = {}", stimulus[centre]);
    assert!(field.u()[centre] > h + stimulus[centre] + 0.5, "self-excitation: u = {}", field.u()[centre]);
    assert!(field.output()[centre] > 0.99);
    for (dr, dc) in [(0_isize, 1_isize), (1, 0), (0, -1), (-1, 0), (1, 1)] {
        let n = at((row as isize + dr) as usize, (col as isize + dc) as usize);
        assert!(stimulus[n] > 0.1, "the neighbour gets input: {}", stimulus[n]);
        assert!(
            field.u()[n] < h + stimulus[n] - 0.2,
            "neighbour inhibited: u = {} < h + S = {}",
            field.u()[n],
            h + stimulus[n]
        );
    }
    assert!(field.lateral()[centre] > 0.5, "lateral input at the peak is excitatory: {}", field.lateral()[centre]);
}

#[test]
fn the_gesture_map_is_normalised_and_zero_without_cues() {
    let mut rec = Recognizer::new(RecognizerConfig::paper()).unwrap();
    rec.set_objects(&[Object::new(1, 0.525, 0.525, 0.04)]).unwrap();
    rec.observe(Cue::point(POINTING, 0.525, 0.525)).unwrap();
    rec.step();
    let one = rec.attention(0).unwrap().iter().cloned().fold(0.0, f32::max);
    rec.observe(Cue::point(GAZE, 0.525, 0.525).at(rec.now_ns())).unwrap();
    rec.observe(Cue::point(POINTING, 0.525, 0.525).at(rec.now_ns())).unwrap();
    rec.step();
    let two = rec.attention(0).unwrap().iter().cloned().fold(0.0, f32::max);
    // Weighted mean: two agreeing modalities are not twice as salient as one; the peak stays <= the object map's.
    assert!((one - two).abs() < 1e-6 && one <= 1.0 && one > 0.9, "{one} vs {two}");
    // Past the timeout, no cue: the stimulus is exactly zero (no division by zero).
    for _ in 0..15 {
        rec.step();
    }
    assert!(rec.attention(0).unwrap().iter().all(|&s| s == 0.0));
}
