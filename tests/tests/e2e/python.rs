//! Through the official `iceoryx2` Python wheel: a Python publisher into the real daemon, and the layout
//! the CLI prints against the ctypes mirror. Skipped, with the reason printed, without the interpreter or the
//! wheel, unless `ORR_REQUIRE_PYTHON=1` (set by scripts/test.sh): then they fail.

use std::process::Command;

use orr_tests::{Daemon, Peer, first_mismatch, python_or_skip, run_cli, unique_prefix, workspace_root};
use serde_json::Value;

use crate::tmp_dir;

fn msgs_py() -> std::path::PathBuf {
    workspace_root().join("crates/orr-py/python/orr/msgs.py")
}

#[test]
fn a_python_publisher_gets_its_object_recognised() {
    let Some(python) = python_or_skip() else {
        return;
    };
    let prefix = unique_prefix("python");
    let peer = Peer::new(&prefix);
    let mut daemon = Daemon::start(&prefix, &[], &tmp_dir());
    peer.wait_ready(&daemon);
    let out = Command::new(&python)
        .arg(workspace_root().join("tests/python/publish_into_daemon.py"))
        .args([prefix.as_str(), msgs_py().to_str().expect("utf-8")])
        .output()
        .expect("running the Python publisher");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "the Python publisher failed ({}):\n{stdout}\n{}\ndaemon log:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr),
        daemon.log_text()
    );
    assert!(stdout.contains("recognized object 3"), "{stdout}");
    assert!(daemon.terminate().success());
}

#[test]
fn msgs_layout_equals_the_python_mirror() {
    let Some(python) = python_or_skip() else {
        return;
    };
    let out = Command::new(&python)
        .arg(workspace_root().join("tests/python/describe_msgs.py"))
        .arg(msgs_py())
        .output()
        .expect("running describe_msgs.py");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mirror: Value = serde_json::from_slice(&out.stdout).expect("JSON from Python");
    let cli = run_cli(&["msgs", "layout"]);
    assert!(cli.status.success());
    let layout: Value = serde_json::from_slice(&cli.stdout).expect("JSON from orr-daemon msgs layout");
    if let Some(m) = first_mismatch("layout", &layout, &mirror) {
        panic!("`orr-daemon msgs layout` and msgs.py disagree: {m}");
    }
}
