//! The command line: help and exit codes, config show and check, the shipped preset, the layout.

use orr_tests::{run_cli, workspace_root};

use crate::tmp_dir;

#[test]
fn help_lists_the_subcommands_and_usage_errors_exit_2() {
    let out = run_cli(&["--help"]);
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout);
    for sub in ["run", "demo", "replay", "config", "msgs"] {
        assert!(help.contains(sub), "{help}");
    }
    assert_eq!(run_cli(&["no-such-command"]).status.code(), Some(2));
    assert_eq!(run_cli(&["run", "--no-such-flag"]).status.code(), Some(2));
    assert_eq!(run_cli(&["run", "--service-prefix", "bad/"]).status.code(), Some(2));
}

#[test]
fn config_check_on_a_bad_file_exits_2_naming_the_key() {
    let dir = tmp_dir();
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let cases = [
        ("unknown-key", "[daemon]\nrate_hertz = 10.0\n", "rate_hertz"),
        ("bad-value", "[daemon]\nfield_rate_hz = -2.0\n", "daemon.field_rate_hz"),
        ("bad-recognizer", "[recognizer.field]\ntau_secs = 0.0\n", "recognizer.field.tau_secs"),
        ("rate-vs-dt", "[recognizer]\ndt_secs = 0.05\n[daemon]\nrate_hz = 10.0\n", "daemon.rate_hz"),
    ];
    for (name, text, key) in cases {
        let path = dir.join(format!("{name}-{}.toml", std::process::id()));
        std::fs::write(&path, text).expect("write");
        let out = run_cli(&["config", "check", path.to_str().expect("utf-8")]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert!(stderr.contains(key), "{name}: the error should name {key}: {stderr}");
        // `run` refuses the same file the same way, before touching any service.
        let out = run_cli(&["run", "--config", path.to_str().expect("utf-8"), "--service-prefix", "orr-test-never"]);
        assert_eq!(out.status.code(), Some(2), "run {name}");
    }
    let out = run_cli(&["config", "check", "/nonexistent/orr.toml"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn shipped_paper_toml_equals_the_default_and_config_show() {
    let path = workspace_root().join("configs/paper.toml");
    let shipped = orr_daemon::config::Config::from_file(&path).expect("configs/paper.toml is valid");
    assert_eq!(shipped.daemon, orr_daemon::config::DaemonConfig::default());
    assert_eq!(shipped.recognizer, orr_core::RecognizerConfig::paper());
    let out = run_cli(&["config", "check", path.to_str().expect("utf-8")]);
    assert!(out.status.success());
    let out = run_cli(&["config", "show"]);
    assert!(out.status.success());
    let shown =
        orr_daemon::config::Config::from_toml_str(&String::from_utf8_lossy(&out.stdout)).expect("config show parses");
    // `config show` without --config is the default: the daemon's defaults and the recommended recogniser preset.
    assert_eq!(shown, orr_daemon::config::Config::default());
    assert_eq!(shown.daemon, shipped.daemon);
    assert_eq!(shown.recognizer, orr_core::RecognizerConfig::recommended());
}

#[test]
fn msgs_layout_is_the_contract() {
    let out = run_cli(&["msgs", "layout"]);
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout), orr_msgs::layout_json());
}

#[test]
fn demo_runs_the_service_with_the_given_config_and_refuses_a_bad_one_before_starting() {
    let dir = tmp_dir();
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let bad = dir.join(format!("demo-bad-{}.toml", std::process::id()));
    std::fs::write(&bad, "[recognizer.field]\ntau_secs = 0.0\n").expect("write");
    let out = run_cli(&["demo", "--config", bad.to_str().expect("utf-8")]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("recognizer.field.tau_secs"), "{stderr}");
    assert!(out.stdout.is_empty(), "nothing started: {}", String::from_utf8_lossy(&out.stdout));

    // The accurate preset through the real daemon in real time: every reference is followed.
    let accurate = workspace_root().join("configs/accurate.toml");
    let out = run_cli(&["demo", "--config", accurate.to_str().expect("utf-8")]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains(&format!("with {}", accurate.display())), "{stdout}");
    assert!(stdout.contains("4 of 4 references recognized correctly"), "{stdout}");
    assert!(stdout.contains("daemon stopped cleanly"), "{stdout}");
}
