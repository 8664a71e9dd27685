//! The Python mirror (`crates/orr-py/python/orr/msgs.py`) agrees with the Rust types: type names,
//! sizes, alignments, field names, types, offsets and sizes, plus the constants, reject reason
//! names and service settings. Skipped (with a message) when `python3` is not on PATH.

use std::path::PathBuf;
use std::process::Command;

use serde_json::{Value, json};

/// Imports msgs.py by path (no package install, no `__init__`) and prints its description in
/// the shape of `orr_msgs::layout_json()`.
const SCRIPT: &str = r#"
import ctypes, importlib.util, json, sys

spec = importlib.util.spec_from_file_location("orr_msgs_mirror", sys.argv[1])
m = importlib.util.module_from_spec(spec)
spec.loader.exec_module(m)

def type_desc(t):
    if isinstance(t, type) and issubclass(t, ctypes.Array):
        return "%s[%d]" % (type_desc(t._type_), t._length_)
    if isinstance(t, type) and issubclass(t, ctypes.Structure):
        return t.__name__
    code = t._type_
    bits = 8 * ctypes.sizeof(t)
    if code in "bhilq":
        return "i%d" % bits
    if code in "BHILQ":
        return "u%d" % bits
    if code == "f":
        return "f32"
    if code == "d":
        return "f64"
    return "unsupported:%s" % t.__name__

def describe(cls):
    fields = []
    for name, t in cls._fields_:
        d = getattr(cls, name)
        fields.append({"name": name, "type": type_desc(t), "offset": d.offset, "size": d.size})
    return {"name": cls.__name__, "type_name": cls.type_name(), "size": ctypes.sizeof(cls),
            "align": ctypes.alignment(cls), "fields": fields}

types = [m.Cue, m.Object, m.ObjectList, m.Referent, m.FieldInfo, m.Status]
names = m.services("<prefix>")
def service(name, payload, header, paired, s):
    d = {"name": name, "payload": payload, "user_header": header, "paired_event": paired}
    d.update(s._asdict())
    return d
services = {
    "objects": service(names.objects, m.ObjectList.type_name(), "()", True, m.OBJECTS_SETTINGS),
    "cues": service(names.cues, m.Cue.type_name(), "()", True, m.CUES_SETTINGS),
    "referents": service(names.referents, m.Referent.type_name(), "()", False, m.REFERENTS_SETTINGS),
    "field": service(names.field, "f32 (slice)", m.FieldInfo.type_name(), False, m.FIELD_SETTINGS),
    "status": service(names.status, m.Status.type_name(), "()", False, m.STATUS_SETTINGS),
    "input_events": m.INPUT_EVENT_SETTINGS._asdict(),
    "default_prefix": m.DEFAULT_PREFIX,
}
print(json.dumps({
    "types": [describe(t) for t in types],
    "constants": {k: v for k, v in vars(m).items() if k.isupper() and type(v) is int},
    "reject_reasons": [{"value": int(r), "name": r.reason_name} for r in m.RejectReason],
    "services": services,
}))
"#;

fn msgs_py() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../orr-py/python/orr/msgs.py")
}

/// Runs the script, or `None` if there is no `python3`.
fn python_description() -> Option<Value> {
    let output = match Command::new("python3").arg("-c").arg(SCRIPT).arg(msgs_py()).output() {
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
