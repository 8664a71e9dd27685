//! The shipped `configs/tuned.toml` is exactly the evaluated `presets::tuned()`.

use orr_core::RecognizerConfig;
use orr_eval::presets;

const TUNED_TOML: &str = include_str!("../../../configs/tuned.toml");

#[test]
fn shipped_tuned_toml_equals_the_tuned_preset() {
    let parsed = RecognizerConfig::from_toml_str(TUNED_TOML).unwrap();
    assert_eq!(parsed, presets::tuned());
    assert_ne!(parsed, presets::paper(), "the tuned preset differs from the paper's");
}

#[test]
fn shipped_tuned_toml_has_only_a_recognizer_table() {
    let doc: Vec<&str> = TUNED_TOML
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with('[') && !l.starts_with("[recognizer"))
        .filter(|l| !l.starts_with("[[recognizer"))
        .collect();
    assert!(doc.is_empty(), "tables other than [recognizer]: {doc:?}");
}
