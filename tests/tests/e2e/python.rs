//! Through the official `iceoryx2` Python wheel: a Python publisher into the real daemon. (That the ctypes
//! mirror matches the contract is orr-msgs' `python_mirror` test; that `msgs layout` prints the contract is
//! `cli::msgs_layout_is_the_contract`.) Skipped, with the reason printed, without the interpreter or the
//! wheel, unless `ORR_REQUIRE_PYTHON=1` (set by scripts/test.sh): then they fail.

use std::process::Command;

use orr_tests::{Daemon, Peer, python_or_skip, unique_prefix, workspace_root};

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
