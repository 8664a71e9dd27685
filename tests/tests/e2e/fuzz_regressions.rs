//! The fuzz corpus without the fuzzer: every seed in `fuzz/corpus/<target>/` and every crash the fuzzer ever
//! found in `fuzz/regressions/<target>/` through the target's body (`orr_tests::fuzzing`). A body panics
//! exactly when it finds a bug, so a regression file fails here until its bug is fixed.

use std::path::PathBuf;

use orr_tests::workspace_root;

fn run_corpus(target: &str, body: fn(&[u8])) {
    let mut files: Vec<PathBuf> = Vec::new();
    for dir in ["corpus", "regressions"] {
        let dir = workspace_root().join("fuzz").join(dir).join(target);
        if let Ok(entries) = std::fs::read_dir(&dir) {
            files.extend(
                entries.filter_map(Result::ok).map(|e| e.path()).filter(|p| p.is_file() && !p.ends_with(".gitkeep")),
            );
        }
    }
    files.sort();
    let seeds = files.iter().filter(|f| f.components().any(|c| c.as_os_str() == "corpus")).count();
    assert!(seeds >= 3, "fuzz/corpus/{target}/ should hold a handful of seeds, found {seeds}");
    let mut failed = Vec::new();
    for file in &files {
        let data = std::fs::read(file).expect("a corpus file");
        if std::panic::catch_unwind(|| body(&data)).is_err() {
            failed.push(file.display().to_string());
        }
    }
    assert!(failed.is_empty(), "{target}: {} of {} inputs fail: {failed:#?}", failed.len(), files.len());
}

#[test]
fn fuzz_corpus_ingest() {
    run_corpus("ingest", orr_tests::fuzzing::ingest);
}

#[test]
fn fuzz_corpus_config() {
    run_corpus("config", orr_tests::fuzzing::config);
}

#[test]
fn fuzz_corpus_recognizer() {
    run_corpus("recognizer", orr_tests::fuzzing::recognizer);
}
