//! The Python mirror (`crates/orr-py/python/orr/msgs.py`) agrees with the Rust types: type names,
//! sizes, alignments, field names, types, offsets and sizes, plus the constants, reject reason
//! names and service settings. Skipped (with a message) when `python3` is not on PATH.

use std::path::PathBuf;
use std::process::Command;

use serde_json::{Value, json};

/// Imports msgs.py by path (no package install, no `__init__`) and prints its description in
/// the shape of `orr_msgs::layout_json()`; the end-to-end tests run the same script against the daemon's CLI.
fn script() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/python/describe_msgs.py")
}

fn msgs_py() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../orr-py/python/orr/msgs.py")
}

/// Runs the script, or `None` if there is no `python3`.
fn python_description() -> Option<Value> {
    let output = match Command::new("python3").arg(script()).arg(msgs_py()).output() {
        Ok(output) => output,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return None,
        Err(e) => panic!("could not run python3: {e}"),
    };
    assert!(
        output.status.success(),
        "python3 failed on {}:\n{}",
        msgs_py().display(),
        String::from_utf8_lossy(&output.stderr)
    );
    Some(serde_json::from_slice(&output.stdout).expect("the script prints JSON"))
}

/// The first place where `python` differs from `rust`, as a path and both values. Objects are
/// compared on the keys `rust` has (Python may have more), arrays element by element.
fn first_mismatch(path: &str, rust: &Value, python: &Value) -> Option<String> {
    match (rust, python) {
        (Value::Object(r), Value::Object(p)) => r.iter().find_map(|(key, rv)| match p.get(key) {
            Some(pv) => first_mismatch(&format!("{path}.{key}"), rv, pv),
            None => Some(format!("{path}.{key}: missing in Python (Rust: {rv})")),
        }),
        (Value::Array(r), Value::Array(p)) => {
            let found =
                r.iter().zip(p).enumerate().find_map(|(i, (rv, pv))| first_mismatch(&format!("{path}[{i}]"), rv, pv));
            found.or_else(|| {
                (r.len() != p.len()).then(|| format!("{path}: {} elements in Rust, {} in Python", r.len(), p.len()))
            })
        }
        (r, p) if r == p => None,
        (r, p) => Some(format!("{path}: Rust {r}, Python {p}")),
    }
}

fn rust_types() -> Value {
    Value::Array(
        orr_msgs::layout()
            .iter()
            .map(|t| {
                json!({
                    "name": t.name,
                    "type_name": t.type_name,
                    "size": t.size,
                    "align": t.align,
                    "fields": t.fields.iter().map(|f| json!({
                        "name": f.name, "type": f.ty, "offset": f.offset, "size": f.size,
                    })).collect::<Vec<_>>(),
                })
            })
            .collect(),
    )
}

#[test]
fn python_mirror_agrees_with_rust() {
    let Some(python) = python_description() else {
        println!("skipped: python3 is not on PATH");
        return;
    };

    // The types, against `layout()` itself.
    if let Some(m) = first_mismatch("types", &rust_types(), &python["types"]) {
        panic!("msgs.py disagrees with orr-msgs: {m}");
    }

    // Constants, reject reasons and service settings, against `layout_json()`.
    let rust: Value = serde_json::from_str(&orr_msgs::layout_json()).expect("valid JSON");
    for section in ["constants", "reject_reasons", "services"] {
        if let Some(m) = first_mismatch(section, &rust[section], &python[section]) {
            panic!("msgs.py disagrees with orr-msgs: {m}");
        }
    }
}

#[test]
fn mismatches_are_named() {
    let rust = json!({"types": [{"name": "Cue", "fields": [{"offset": 8}]}]});
    let python = json!({"types": [{"name": "Cue", "fields": [{"offset": 12}]}]});
    assert_eq!(first_mismatch("$", &rust, &python).as_deref(), Some("$.types[0].fields[0].offset: Rust 8, Python 12"));
    let python = json!({"types": [{"name": "Cue", "fields": []}]});
    assert_eq!(
        first_mismatch("$", &rust, &python).as_deref(),
        Some("$.types[0].fields: 1 elements in Rust, 0 in Python")
    );
    assert_eq!(first_mismatch("$", &rust, &rust), None);
}
