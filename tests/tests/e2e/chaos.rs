//! Chaos: random SIGKILL and SIGSTOP/SIGCONT of the publishers, the subscribers and the daemon, the daemon
//! restarted by a supervisor loop as systemd does it with `Restart=on-failure` (after `RestartSec=100ms`,
//! systemd's default). `chaos_for_60_s` runs in CI; `long_chaos_for_10_minutes` is ignored by default
//! (`ORR_CHAOS_SECS` sets its length). The faults are drawn from a seeded generator: the seed is printed, and
//! `ORR_CHAOS_SEED=N` draws the same faults again (the same schedule; the machine's timing is its own).
//!
//! The cast: three publisher processes (`orr-test-peer cues`, persons 0, 1 and 2 pointing at the left, middle and
//! right object at 50 Hz), two subscriber processes (`orr-test-peer read`), the daemon recording each life to a file
//! of its own, and this process, which publishes the object list (republished every 100 ms, with new ids every 3 s)
//! and reads every referent and status. The chaos loop never stops or kills the last running publisher (someone
//! must point for recognition to come back), and gives a daemon 2.5 s before its next fault, except for an early
//! kill now and then (from 0.3 s on: a daemon that dies while starting).
//!
//! The invariants, checked over everything seen in the run:
//! - after every restart, recognition is back within 1 s: from the restarted daemon's first tick (tick 1 in its
//!   recording, the daemon's own clock) to its first referent in state `recognized` (its stamp, the same clock).
//!   A life that ended less than 1 s after its first tick is not measured (and counted);
//! - no referent names an object (recognised, candidate or runner-up) that is not in the object list in force:
//!   exactly, from each life's recording, where every accepted list and every tick is logged in order; and live,
//!   against the lists this process had sent by the referent's stamp (the current one, or the one before it);
//! - status counters never run backwards within one daemon's life (a sample's life is when it started,
//!   `stamp_ns - uptime_ns`);
//! - every recording left behind is readable (the last one, finished on SIGTERM, has its summary) or recoverable
//!   (`orr-daemon recover` exits 0 and writes a finished file); a daemon killed before it opened its recording
//!   leaves none, and its log names none;
//! - no process of the run ever exits by itself, no daemon log has a panic;
//! - no iceoryx2 file created by a process of the run outlives it (after iceoryx2's dead-node cleanup, the
//!   same call the daemon makes), and no service of the prefix is left.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use orr_msgs::{Object, ObjectList, Referent, STATE_RECOGNIZED, Status};
use orr_tests::{
    Daemon, Peer, PeerProcess, iceoryx2_files_of, is_half_created_node, now_ns, percentile, run_cli, send_signal,
    services_with_prefix, unique_prefix, wait_until,
};
use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

use crate::{peer_bin, tmp_dir};

/// systemd's default `RestartSec`.
const RESTART_SEC: Duration = Duration::from_millis(100);
/// How long one object list (one set of ids) stays in force.
const GENERATION: Duration = Duration::from_secs(3);
/// How often the list is republished (a perception process republishes its list).
const LIST_PERIOD: Duration = Duration::from_millis(100);
/// Where the three objects are, and where the three publishers point.
const XS_M: [f64; 3] = [0.5, 1.0, 1.5];
/// The age a daemon reaches before its next fault, but for early kills.
const DAEMON_MIN_AGE: Duration = Duration::from_millis(2500);
/// An early kill: from this age.
const EARLY_KILL_AGE: Duration = Duration::from_millis(300);

/// The ids of generation `g`'s objects: new ones in every generation, never 0.
fn generation_ids(g: u64) -> [u32; 3] {
    let base = 10 * (u32::try_from(g).expect("few generations") + 1);
    [base + 1, base + 2, base + 3]
}

fn generation_list(g: u64, stamp_ns: i64) -> ObjectList {
    let ids = generation_ids(g);
    let objects: Vec<Object> = ids.iter().zip(XS_M).map(|(&id, x)| Object::new(id, x, 0.5, 0.04)).collect();
    ObjectList::from_objects(stamp_ns, &objects).expect("three objects fit")
}

/// What this process saw: every referent and status sample, the object lists' generations (when each was
/// first sent) and the lists that could not be sent.
#[derive(Debug, Default)]
struct Seen {
    referents: Vec<Referent>,
    statuses: Vec<Status>,
    generations: Vec<(u64, i64)>,
    send_errors: u64,
}

/// The observer thread: publishes the object list and reads referents and status until `stop`.
fn observe(prefix: String, stop: Arc<AtomicBool>, ready: std::sync::mpsc::Sender<()>) -> Seen {
    let peer = Peer::named(&prefix, &format!("{prefix}-observer"));
    let _ = ready.send(());
    let start = Instant::now();
    let mut seen = Seen::default();
    let mut next_list = start;
    while !stop.load(Ordering::Relaxed) {
        let now = Instant::now();
        if now >= next_list {
            let g = (now.duration_since(start).as_secs_f64() / GENERATION.as_secs_f64()) as u64;
            let stamp = now_ns();
            if seen.generations.last().map(|l| l.0) != Some(g) {
                seen.generations.push((g, stamp));
            }
            if peer.try_send_objects(generation_list(g, stamp)).is_err() {
                seen.send_errors += 1;
            }
            next_list = (next_list + LIST_PERIOD).max(now);
        }
        while let Ok(Some(r)) = peer.referents.receive() {
            seen.referents.push(*r);
        }
        while let Ok(Some(s)) = peer.status.receive() {
            seen.statuses.push(*s);
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    seen
}

/// One daemon process from start to exit.
#[derive(Debug)]
struct Life {
    record: PathBuf,
    log: PathBuf,
    pid: u32,
    started: Instant,
    started_ns: i64,
    ended_ns: Option<i64>,
    /// How it ended, as the supervisor saw it.
    exit: Option<std::process::ExitStatus>,
    /// Whether the chaos loop SIGKILLed it, or the run's end SIGTERMed it.
    killed: bool,
    terminated: bool,
    /// SIGSTOP to SIGCONT, `CLOCK_REALTIME` ns.
    stops: Vec<(i64, i64)>,
}

/// The supervisor: starts the daemon, reaps it when it exits and starts it again `RESTART_SEC` after a
/// failure (an exit other than 0, or a signal), as `Restart=on-failure` does.
struct Supervisor {
    prefix: String,
    dir: PathBuf,
    daemon: Option<Daemon>,
    lives: Vec<Life>,
    restart_at: Option<Instant>,
}

impl Supervisor {
    fn spawn(&mut self) {
        let n = self.lives.len();
        let record = self.dir.join(format!("life-{n:03}.mcap"));
        let log_dir = self.dir.join(format!("life-{n:03}"));
        let daemon = Daemon::start(&self.prefix, &["--record", record.to_str().expect("utf-8")], &log_dir);
        self.lives.push(Life {
            record,
            log: daemon.log.clone(),
            pid: daemon.pid(),
            started: Instant::now(),
            started_ns: now_ns(),
            ended_ns: None,
            exit: None,
            killed: false,
            terminated: false,
            stops: Vec::new(),
        });
        self.daemon = Some(daemon);
    }

    /// Reaps an exited daemon and restarts it when it is time.
    fn supervise(&mut self, now: Instant) {
        if let Some(status) = self.daemon.as_mut().and_then(|d| d.wait_exit(Duration::ZERO)) {
            self.daemon = None;
            let life = self.lives.last_mut().expect("a life");
            life.ended_ns = Some(now_ns());
            life.exit = Some(status);
            if !status.success() {
                self.restart_at = Some(now + RESTART_SEC);
            }
        }
        if self.daemon.is_none() && self.restart_at.is_some_and(|t| now >= t) {
            self.restart_at = None;
            self.spawn();
        }
    }

    /// The running daemon's life and age.
    fn running(&self) -> Option<(&Life, Duration)> {
        self.daemon.as_ref()?;
        self.lives.last().map(|l| (l, l.started.elapsed()))
    }
}

/// A peer process the chaos loop kills, stops and starts again.
struct Chaotic {
    args: Vec<String>,
    what: String,
    process: Option<PeerProcess>,
    starts: u32,
    stopped_until: Option<Instant>,
    respawn_at: Option<Instant>,
}

impl Chaotic {
    fn new(what: &str, args: &[&str]) -> Self {
        Self {
            args: args.iter().map(|a| (*a).to_owned()).collect(),
            what: what.to_owned(),
            process: None,
            starts: 0,
            stopped_until: None,
            respawn_at: None,
        }
    }

    fn start(&mut self, prefix: &str, pids: &mut Vec<u32>) {
        let name = format!("{prefix}-{}-{}", self.what, self.starts);
        let args: Vec<&str> = self.args.iter().map(String::as_str).collect();
        let p = PeerProcess::start(&peer_bin(), prefix, &name, &args);
        pids.push(p.pid());
        self.process = Some(p);
        self.starts += 1;
    }

    /// Alive and not stopped.
    fn running(&self) -> bool {
        self.process.is_some() && self.stopped_until.is_none()
    }
}

/// What the chaos loop did.
#[derive(Debug, Default)]
struct Faults {
    kills: BTreeMap<&'static str, u32>,
    stops: BTreeMap<&'static str, u32>,
    /// Peer processes that exited without being killed.
    peer_exits: Vec<String>,
}

/// Everything a chaos run produced, for the checks.
struct Run {
    seed: u64,
    secs: f64,
    lives: Vec<Life>,
    seen: Seen,
    faults: Faults,
    pids: Vec<u32>,
    prefix: String,
    files_while_running: usize,
}

fn chaos_run(name: &str, secs: f64) -> Run {
    let seed = std::env::var("ORR_CHAOS_SEED")
        .ok()
        .map(|s| s.parse().unwrap_or_else(|_| panic!("ORR_CHAOS_SEED={s:?} is not a u64")))
        .unwrap_or_else(|| now_ns().unsigned_abs());
    eprintln!("chaos {name}: seed {seed} (rerun with ORR_CHAOS_SEED={seed}), {secs} s");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let prefix = unique_prefix(name);
    let dir = tmp_dir().join(&prefix);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");

    let stop = Arc::new(AtomicBool::new(false));
    let (ready_tx, ready_rx) = std::sync::mpsc::channel();
    let observer = {
        let (prefix, stop) = (prefix.clone(), Arc::clone(&stop));
        std::thread::spawn(move || observe(prefix, stop, ready_tx))
    };
    ready_rx.recv().expect("the observer's ports");
    let mut pids = Vec::new();
    let mut supervisor =
        Supervisor { prefix: prefix.clone(), dir: dir.clone(), daemon: None, lives: Vec::new(), restart_at: None };
    supervisor.spawn();
    let mut publishers: Vec<Chaotic> = (0..3)
        .map(|p: usize| {
            let (person, x) = (p.to_string(), XS_M[p].to_string());
            Chaotic::new(&format!("pub{p}"), &["cues", "50", &person, "1", &x, "0.5"])
        })
        .collect();
    let mut readers: Vec<Chaotic> = (0..2).map(|r| Chaotic::new(&format!("read{r}"), &["read"])).collect();
    for c in publishers.iter_mut().chain(readers.iter_mut()) {
        c.start(&prefix, &mut pids);
    }

    let mut faults = Faults::default();
    let start = Instant::now();
    let mut next_fault = start + Duration::from_secs(1);
    let mut daemon_stopped_until: Option<Instant> = None;
    while start.elapsed().as_secs_f64() < secs {
        let now = Instant::now();
        supervisor.supervise(now);
        // Resume what was stopped, start again what was killed.
        if daemon_stopped_until.is_some_and(|t| now >= t) {
            daemon_stopped_until = None;
            if let Some((life, _)) = supervisor.running() {
                send_signal(life.pid, libc::SIGCONT);
            }
            if let Some(s) = supervisor.lives.last_mut().and_then(|l| l.stops.last_mut()) {
                s.1 = now_ns();
            }
        }
        for c in publishers.iter_mut().chain(readers.iter_mut()) {
            if c.stopped_until.is_some_and(|t| now >= t) {
                c.stopped_until = None;
                send_signal(c.process.as_ref().expect("stopped one").pid(), libc::SIGCONT);
            }
            if c.respawn_at.is_some_and(|t| now >= t) {
                c.respawn_at = None;
                c.start(&prefix, &mut pids);
            }
            if c.process.as_mut().is_some_and(|p| !p.is_running()) {
                faults.peer_exits.push(format!("{} (start {}) exited by itself", c.what, c.starts));
                c.process = None;
                c.respawn_at = Some(now + Duration::from_millis(500));
            }
        }
        if now >= next_fault {
            next_fault = now + Duration::from_secs_f64(rng.random_range(0.2..0.8));
            let kill = rng.random_bool(0.5);
            let pause = Duration::from_secs_f64(rng.random_range(0.2..1.5));
            let respawn = Duration::from_secs_f64(rng.random_range(0.3..2.0));
            match rng.random_range(0..4u32) {
                0 => {
                    // The daemon: killed (then restarted by the supervisor) or stopped for a while.
                    let early = rng.random_bool(0.15);
                    let min_age = if early && kill { EARLY_KILL_AGE } else { DAEMON_MIN_AGE };
                    let due = supervisor.running().filter(|(_, age)| *age >= min_age).map(|(l, _)| l.pid);
                    if let (Some(pid), None) = (due, daemon_stopped_until) {
                        let life = supervisor.lives.last_mut().expect("life");
                        if kill {
                            life.killed = true;
                            send_signal(pid, libc::SIGKILL);
                            *faults.kills.entry("daemon").or_default() += 1;
                        } else {
                            life.stops.push((now_ns(), i64::MAX));
                            send_signal(pid, libc::SIGSTOP);
                            daemon_stopped_until = Some(now + pause);
                            *faults.stops.entry("daemon").or_default() += 1;
                        }
                    }
                }
                1 | 2 => {
                    // A publisher, as long as another one keeps pointing.
                    let running: Vec<usize> = (0..publishers.len()).filter(|&i| publishers[i].running()).collect();
                    if running.len() >= 2 {
                        let c = &mut publishers[running[rng.random_range(0..running.len())]];
                        fault(c, kill, now, pause, respawn, "publisher", &mut faults);
                    }
                }
                _ => {
                    let running: Vec<usize> = (0..readers.len()).filter(|&i| readers[i].running()).collect();
                    if !running.is_empty() {
                        let c = &mut readers[running[rng.random_range(0..running.len())]];
                        fault(c, kill, now, pause, respawn, "subscriber", &mut faults);
                    }
                }
            }
        }
        std::thread::sleep(Duration::from_millis(10));
    }

    // The end: everything resumed, the daemon up and stopped with SIGTERM (its recording finished), the peers
    // killed, the observer's node dropped, then iceoryx2's dead-node cleanup.
    if daemon_stopped_until.take().is_some() {
        if let Some((life, _)) = supervisor.running() {
            send_signal(life.pid, libc::SIGCONT);
        }
        if let Some(s) = supervisor.lives.last_mut().and_then(|l| l.stops.last_mut()) {
            s.1 = now_ns();
        }
    }
    for c in publishers.iter_mut().chain(readers.iter_mut()) {
        if c.stopped_until.take().is_some() {
            send_signal(c.process.as_ref().expect("stopped one").pid(), libc::SIGCONT);
        }
    }
    let up = wait_until(Duration::from_secs(10), || {
        supervisor.supervise(Instant::now());
        supervisor.running().is_some_and(|(_, age)| age >= DAEMON_MIN_AGE)
    });
    assert!(up, "the supervisor has no daemon running at the end");
    pids.extend(supervisor.lives.iter().map(|l| l.pid));
    // The files of the run's processes while they run: what the check after the cleanup must no longer find.
    let files_while_running = iceoryx2_files_of(&pids).len();
    let mut daemon = supervisor.daemon.take().expect("running");
    let status = daemon.terminate();
    let life = supervisor.lives.last_mut().expect("life");
    (life.ended_ns, life.exit, life.terminated) = (Some(now_ns()), Some(status), true);
    stop.store(true, Ordering::Relaxed);
    let seen = observer.join().expect("the observer thread");
    for c in publishers.iter_mut().chain(readers.iter_mut()) {
        if let Some(mut p) = c.process.take() {
            p.kill();
        }
    }
    Run { seed, secs, lives: supervisor.lives, seen, faults, pids, prefix, files_while_running }
}

fn fault(
    c: &mut Chaotic,
    kill: bool,
    now: Instant,
    pause: Duration,
    respawn: Duration,
    what: &'static str,
    f: &mut Faults,
) {
    let pid = c.process.as_ref().expect("running").pid();
    if kill {
        if let Some(mut p) = c.process.take() {
            p.kill();
        }
        c.respawn_at = Some(now + respawn);
        *f.kills.entry(what).or_default() += 1;
    } else {
        send_signal(pid, libc::SIGSTOP);
        c.stopped_until = Some(now + pause);
        *f.stops.entry(what).or_default() += 1;
    }
}

/// A life's recording as the checks need it: whether it was finished, how many messages could be read, the
/// first tick's time, and the object-list violations found in it.
#[derive(Debug)]
struct RecordingCheck {
    complete: bool,
    messages: u64,
    first_tick_ns: Option<i64>,
    first_recognized_ns: Option<i64>,
    /// Object ids named by referents and checked against the list in force.
    named: u64,
    violations: Vec<String>,
}

/// Reads a life's recording (through `orr-daemon recover` when it was cut short) and checks, in the order the
/// daemon logged them, that every referent names only objects of the list in force.
fn check_recording(path: &Path) -> Result<RecordingCheck, String> {
    let buf = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let complete = mcap::Summary::read(&buf).ok().flatten().is_some();
    let buf = if complete {
        buf
    } else {
        let recovered = path.with_extension("recovered.mcap");
        let out = run_cli(&["recover", path.to_str().expect("utf-8"), recovered.to_str().expect("utf-8")]);
        if !out.status.success() {
            return Err(format!(
                "{} ({} bytes) is not recoverable: `orr-daemon recover` {}: {}{}",
                path.display(),
                buf.len(),
                out.status,
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        let rbuf = std::fs::read(&recovered).map_err(|e| format!("{}: {e}", recovered.display()))?;
        if mcap::Summary::read(&rbuf).ok().flatten().is_none() {
            return Err(format!("the recovered {} has no summary", recovered.display()));
        }
        rbuf
    };
    let mut check = RecordingCheck {
        complete,
        messages: 0,
        first_tick_ns: None,
        first_recognized_ns: None,
        named: 0,
        violations: Vec::new(),
    };
    let mut in_force: BTreeSet<u64> = BTreeSet::new();
    let stream = mcap::MessageStream::new(&buf).map_err(|e| format!("{}: {e}", path.display()))?;
    for message in stream {
        let message = message.map_err(|e| format!("{}: {e}", path.display()))?;
        check.messages += 1;
        let v: Value = serde_json::from_slice(&message.data).map_err(|e| format!("{}: {e}", path.display()))?;
        match message.channel.topic.as_str() {
            "/orr/objects" if v["accepted"] == true => {
                in_force =
                    v["list"]["objects"].as_array().into_iter().flatten().filter_map(|o| o["id"].as_u64()).collect();
            }
            "/orr/ticks" if v["tick"] == 1 => check.first_tick_ns = v["now_ns"].as_i64(),
            "/orr/referents" => {
                if check.first_recognized_ns.is_none() && v["state"] == "recognized" {
                    check.first_recognized_ns = v["stamp_ns"].as_i64();
                }
                for key in ["object_id", "candidate_id", "runner_up_id"] {
                    check.named += u64::from(v[key].is_u64());
                    if let Some(id) = v[key].as_u64().filter(|id| !in_force.contains(id)) {
                        check.violations.push(format!(
                            "{}: tick {} person {}: {key} {id} is not in the list in force {in_force:?}",
                            path.display(),
                            v["tick"],
                            v["person_id"]
                        ));
                    }
                }
            }
            _ => {}
        }
    }
    Ok(check)
}

/// The status counters that must never go down within a life, by name.
fn counters(s: &Status) -> Vec<(String, u64)> {
    let mut c: Vec<(String, u64)> = [
        ("uptime_ns", s.uptime_ns),
        ("received_cues", s.received_cues),
        ("received_objects", s.received_objects),
        ("accepted_cues", s.accepted_cues),
        ("accepted_objects", s.accepted_objects),
        ("rejected_total", s.rejected_total),
        ("referents_published", s.referents_published),
        ("fields_published", s.fields_published),
        ("ticks", s.ticks),
        ("tick_overruns", s.tick_overruns),
        ("live_dropped", s.live_dropped),
    ]
    .into_iter()
    .map(|(n, v)| (n.to_owned(), v))
    .collect();
    c.extend(s.rejected_by_reason.iter().enumerate().map(|(i, v)| (format!("rejected_by_reason[{i}]"), *v)));
    c
}

fn check_chaos(run: Run) {
    let Run { seed, secs, lives, seen, faults, pids, prefix, files_while_running } = run;
    let mut problems: Vec<String> = Vec::new();
    let again = format!("(seed {seed}: ORR_CHAOS_SEED={seed})");

    // How each life ended, and its log.
    for (n, life) in lives.iter().enumerate() {
        let log = std::fs::read_to_string(&life.log).unwrap_or_default();
        let exit = life.exit.map_or_else(|| "still running".to_owned(), |e| e.to_string());
        let expected = (life.killed && life.exit.is_some_and(|e| !e.success()))
            || (life.terminated && life.exit.is_some_and(|e| e.success()));
        if !expected {
            problems.push(format!("life {n} ended by itself or badly ({exit}); its log:\n{log}"));
        }
        if log.contains("panicked") {
            problems.push(format!("life {n}'s log has a panic:\n{log}"));
        }
    }
    problems.extend(faults.peer_exits.iter().cloned());
    if seen.send_errors > 0 {
        problems.push(format!("{} object lists could not be sent", seen.send_errors));
    }

    // Recordings: readable or recoverable; the lists in force; the first tick of each life.
    let (mut complete, mut recovered, mut messages, mut named) = (0, 0, 0u64, 0u64);
    let mut checks = Vec::new();
    let mut never_recorded = 0;
    for (n, life) in lives.iter().enumerate() {
        // A daemon killed while it starts may die before it opens its recording: then there is none, and its log
        // says so by not naming one.
        let log = std::fs::read_to_string(&life.log).unwrap_or_default();
        if !life.record.exists() && !log.contains("recording path=") {
            never_recorded += 1;
            checks.push(None);
            continue;
        }
        match check_recording(&life.record) {
            Ok(c) => {
                if c.complete {
                    complete += 1;
                } else {
                    recovered += 1;
                }
                messages += c.messages;
                named += c.named;
                problems.extend(c.violations.iter().take(5).cloned());
                checks.push(Some(c));
            }
            Err(e) => {
                problems.push(format!("life {n}: {e}"));
                checks.push(None);
            }
        }
    }
    if named == 0 {
        problems.push("no referent in the recordings named an object: nothing was checked".to_owned());
    }
    if lives.last().is_some_and(|_| checks.last().and_then(Option::as_ref).is_none_or(|c| !c.complete)) {
        problems.push("the last life's recording, finished on SIGTERM, has no summary".to_owned());
    }

    // Recognition back after every restart, from the life's first tick.
    let (mut back_secs, mut not_measured) = (Vec::new(), Vec::new());
    for (n, (life, check)) in lives.iter().zip(&checks).enumerate().skip(1) {
        let first_tick = check.as_ref().and_then(|c| c.first_tick_ns);
        let end = life.ended_ns.unwrap_or(i64::MAX);
        let Some(t1) = first_tick else {
            not_measured.push(format!("life {n}: no tick recorded (ended {:.2} s after its start)", lived(life)));
            continue;
        };
        if end < t1 + 1_000_000_000 {
            not_measured.push(format!("life {n}: ended {:.2} s after its first tick", (end - t1) as f64 * 1e-9));
            continue;
        }
        if life.stops.iter().any(|&(a, b)| a < t1 + 1_000_000_000 && b > t1) {
            not_measured.push(format!("life {n}: stopped within its first second"));
            continue;
        }
        let live = seen
            .referents
            .iter()
            .filter(|r| r.stamp_ns >= t1 && r.stamp_ns < end && r.state == STATE_RECOGNIZED)
            .map(|r| r.stamp_ns)
            .min();
        let recorded = check.as_ref().and_then(|c| c.first_recognized_ns);
        match live.into_iter().chain(recorded).min() {
            Some(t) => {
                let secs = (t - t1) as f64 * 1e-9;
                back_secs.push(secs);
                if secs > 1.0 {
                    problems.push(format!("life {n}: recognition back {secs:.3} s after its first tick"));
                }
            }
            None => problems.push(format!(
                "life {n}: no recognition in its {:.1} s after the first tick",
                (end.min(now_ns()) - t1) as f64 * 1e-9
            )),
        }
    }

    // Live: every referent names objects of the list in force by its stamp, or of the one before.
    let mut live_violations = 0;
    for r in &seen.referents {
        let g = seen.generations.iter().rev().find(|(_, sent)| *sent <= r.stamp_ns).map(|(g, _)| *g);
        let allowed: Vec<u32> = g.map_or_else(Vec::new, |g| {
            let mut ids = generation_ids(g).to_vec();
            if g > 0 {
                ids.extend(generation_ids(g - 1));
            }
            ids
        });
        for (what, id) in [("object", r.object()), ("candidate", r.candidate()), ("runner-up", r.runner_up())] {
            if let Some(id) = id.filter(|id| !allowed.contains(id)) {
                live_violations += 1;
                if live_violations <= 5 {
                    problems.push(format!("referent {r:?}: {what} {id} is not in the lists in force {allowed:?}"));
                }
            }
        }
    }

    // Status counters within each life (told by its start, stamp - uptime, within 50 ms).
    let mut by_life: Vec<(i64, Vec<&Status>)> = Vec::new();
    for s in &seen.statuses {
        let started = s.stamp_ns - i64::try_from(s.uptime_ns).unwrap_or(i64::MAX);
        match by_life.iter_mut().find(|(t, _)| (started - *t).abs() < 50_000_000) {
            Some((_, v)) => v.push(s),
            None => by_life.push((started, vec![s])),
        }
    }
    let mut backwards = 0;
    for (_, samples) in &by_life {
        for w in samples.windows(2) {
            for ((name, a), (_, b)) in counters(w[0]).iter().zip(counters(w[1])) {
                if b < *a {
                    backwards += 1;
                    if backwards <= 5 {
                        problems.push(format!("status {name} ran backwards within a life: {a} -> {b}"));
                    }
                }
            }
        }
    }
    if by_life.len() > lives.len() {
        problems.push(format!("{} lives in the status samples, {} daemons started", by_life.len(), lives.len()));
    }

    // Shared memory: after iceoryx2's dead-node cleanup, nothing of the run's processes is left (and while they
    // ran, their files were found by the same means).
    if files_while_running == 0 {
        problems.push("no iceoryx2 file of the run's processes was found while they ran".to_owned());
    }
    // Nodes killed while iceoryx2 created them are left by iceoryx2 itself (`is_half_created_node`): counted and
    // named in the summary, not a problem; every other file is.
    let split = || -> (Vec<String>, Vec<String>) {
        iceoryx2_files_of(&pids).into_iter().partition(|f| is_half_created_node(f))
    };
    let clean = wait_until(Duration::from_secs(10), || {
        orr_daemon::service::cleanup_dead_nodes();
        split().1.is_empty() && services_with_prefix(&prefix).is_empty()
    });
    let (half_created, left) = split();
    if !clean {
        problems.push(format!("left after the run: files {left:?}, services {:?}", services_with_prefix(&prefix)));
    }
    let left_after = left.len();

    let ms: Vec<f64> = back_secs.iter().map(|s| s * 1e3).collect();
    eprintln!(
        "chaos {secs:.0} s {again}: {} daemon lives; kills {:?}, stops {:?}; {} referents and {} status samples seen \
         ({} lives in them); {files_while_running} iceoryx2 files of its processes before the end, {left_after} after (and {} \
         half-created nodes {half_created:?}); recordings {complete} finished + {recovered} recovered ({never_recorded} lives killed before they opened one), {messages} messages ({named} object ids named, each in the list in force); recognition \
         back after {} restarts: min {:.0} / p50 {:.0} / p90 {:.0} / max {:.0} ms; not measured: {not_measured:?}",
        lives.len(),
        faults.kills,
        faults.stops,
        seen.referents.len(),
        seen.statuses.len(),
        by_life.len(),
        half_created.len(),
        ms.len(),
        percentile(&ms, 0.0),
        percentile(&ms, 50.0),
        percentile(&ms, 90.0),
        percentile(&ms, 100.0),
    );
    assert!(problems.is_empty(), "chaos {again}: {} problems:\n{}", problems.len(), problems.join("\n"));
    assert!(lives.len() >= 2, "the daemon was never restarted {again}");
    assert!(!ms.is_empty(), "no restart could be measured {again}: {not_measured:?}");
}

/// How long a life lasted, s.
fn lived(life: &Life) -> f64 {
    life.ended_ns.map_or(f64::NAN, |end| (end - life.started_ns) as f64 * 1e-9)
}

#[test]
fn chaos_for_60_s() {
    check_chaos(chaos_run("chaos", 60.0));
}

#[test]
#[ignore = "long (10 minutes; ORR_CHAOS_SECS sets it): cargo test -p orr-tests --test e2e -- --ignored long_chaos"]
fn long_chaos_for_10_minutes() {
    let secs = std::env::var("ORR_CHAOS_SECS").ok().and_then(|s| s.parse().ok()).unwrap_or(600.0);
    check_chaos(chaos_run("chaos-long", secs));
}
