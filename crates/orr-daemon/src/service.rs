//! The service: iceoryx2 ports around the [`Pipeline`], a WaitSet that sleeps until there is input or a
//! tick is due, the status and summary, the recording, and a clean stop on SIGTERM or SIGINT.

use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetRunResult;
use orr_msgs::{
    CUES_SETTINGS, Cue, FIELD_SETTINGS, FieldInfo, INPUT_EVENT_SETTINGS, OBJECTS_SETTINGS, ObjectList,
    REFERENTS_SETTINGS, Referent, STATE_RECOGNIZED, STATUS_SETTINGS, Services, Status,
};

use crate::clock::realtime_ns;
use crate::config::{Config, TickMode};
use crate::foxglove::{self, GridGeometry, SceneObject};
use crate::live::{Frame, LiveServer};
use crate::pipeline::{CueView, Pipeline};
use crate::ratelimit::RejectLog;
use crate::reconfigure::{Change, Changes, Reload};
use crate::record::Recorder;

/// How often one reason may be logged.
const REJECT_LOG_PERIOD: Duration = Duration::from_secs(5);

/// How often the running daemon removes the resources of peers that died (a killed perception process leaves
/// its publisher port, its node and its segments behind; until they are removed the port counts against the
/// service's `max_publishers`).
pub const DEAD_NODE_CLEANUP_PERIOD: Duration = Duration::from_secs(2);

/// Removes the resources that dead iceoryx2 nodes (crashed earlier runs, killed peers) left behind; returns how
/// many dead nodes were cleaned up.
pub fn cleanup_dead_nodes() -> u32 {
    let (mut cleaned, mut failed, mut other) = (0u32, 0u32, 0u32);
    let listed = Node::<ipc::Service>::list(iceoryx2::config::Config::global_config(), |state| {
        match state {
            NodeState::Dead(view) => match view.try_remove_stale_resources() {
                Ok(_) => cleaned += 1,
                Err(e) => {
                    failed += 1;
                    tracing::debug!("could not clean up a dead node: {e:?}");
                }
            },
            NodeState::Alive(_) => {}
            state => {
                other += 1;
                tracing::debug!("node in state {state:?} left alone");
            }
        }
        CallbackProgression::Continue
    });
    tracing::debug!(cleaned, failed, other, "dead node cleanup");
    if let Err(e) = listed {
        tracing::warn!("could not list iceoryx2 nodes to clean up dead ones: {e:?}");
    }
    if cleaned > 0 || failed > 0 {
        tracing::info!(cleaned, failed, "removed stale iceoryx2 resources of dead nodes");
    }
    cleaned
}

/// What `run` adds to the config: the live server and what SIGHUP re-reads.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Serve the live view and parameters to Foxglove on this address.
    pub foxglove: Option<SocketAddr>,
    /// What SIGHUP re-reads (none: SIGHUP only logs that there is no file to re-read).
    pub reload: Option<Reload>,
}

/// Runs the service until SIGTERM or SIGINT, recording to the config's `record` path if it has one, serving
/// Foxglove if asked, and re-reading the config file on SIGHUP.
///
/// # Errors
/// When the services cannot be opened, the live server cannot listen or the WaitSet fails; bad input never is
/// an error.
pub fn run(config: &Config, options: &RunOptions) -> anyhow::Result<()> {
    let services = Services::new(&config.daemon.service_prefix)?;
    cleanup_dead_nodes();
    let node = NodeBuilder::new()
        .name(&NodeName::new("orr-daemon").context("node name")?)
        .create::<ipc::Service>()
        .context("creating the iceoryx2 node")?;

    let service_name = |name: &str| ServiceName::new(name).with_context(|| format!("service name {name:?}"));
    let cues_name = service_name(services.cues())?;
    let objects_name = service_name(services.objects())?;
    let open = |what: &str| format!("opening {what} (is another peer using other settings or types?)");
    let cues = CUES_SETTINGS
        .apply(node.service_builder(&cues_name).publish_subscribe::<Cue>())
        .open_or_create()
        .with_context(|| open(services.cues()))?;
    let cues_event = INPUT_EVENT_SETTINGS
        .apply(node.service_builder(&cues_name).event())
        .open_or_create()
        .with_context(|| open("the cues event service"))?;
    let objects = OBJECTS_SETTINGS
        .apply(node.service_builder(&objects_name).publish_subscribe::<ObjectList>())
        .open_or_create()
        .with_context(|| open(services.objects()))?;
    let objects_event = INPUT_EVENT_SETTINGS
        .apply(node.service_builder(&objects_name).event())
        .open_or_create()
        .with_context(|| open("the objects event service"))?;
    let referents = REFERENTS_SETTINGS
        .apply(node.service_builder(&service_name(services.referents())?).publish_subscribe::<Referent>())
        .enable_safe_overflow(true)
        .open_or_create()
        .with_context(|| open(services.referents()))?;
    let field = FIELD_SETTINGS
        .apply(
            node.service_builder(&service_name(services.field())?)
                .publish_subscribe::<[f32]>()
                .user_header::<FieldInfo>(),
        )
        .enable_safe_overflow(true)
        .open_or_create()
        .with_context(|| open(services.field()))?;
    let status = STATUS_SETTINGS
        .apply(node.service_builder(&service_name(services.status())?).publish_subscribe::<Status>())
        .enable_safe_overflow(true)
        .open_or_create()
        .with_context(|| open(services.status()))?;

    let cue_sub = cues.subscriber_builder().create().context("cue subscriber")?;
    let cue_listener = cues_event.listener_builder().create().context("cue listener")?;
    let object_sub = objects.subscriber_builder().create().context("object subscriber")?;
    let object_listener = objects_event.listener_builder().create().context("object listener")?;
    // A stalled or crashed subscriber must never block the daemon: the output services are opened with safe
    // overflow (the subscriber's oldest sample is replaced), and should a peer have created one without it,
    // the open above fails instead; the publishers discard rather than retry on a full buffer besides.
    let referent_pub = referents
        .publisher_builder()
        .backpressure_strategy(BackpressureStrategy::DiscardData)
        .create()
        .context("referent publisher")?;
    let mut pipeline = Pipeline::new(config).context("building the recogniser")?;
    let grid = *pipeline.recognizer().grid();
    let geometry = GridGeometry { rows: grid.rows, cols: grid.cols, cell_size_m: grid.cell_size_m };
    let field_pub = field
        .publisher_builder()
        .initial_max_slice_len(grid.cells())
        .backpressure_strategy(BackpressureStrategy::DiscardData)
        .create()
        .context("field publisher")?;
    let status_pub = status
        .publisher_builder()
        .backpressure_strategy(BackpressureStrategy::DiscardData)
        .create()
        .context("status publisher")?;

    let mut recorder = match &config.daemon.record {
        Some(path) => Some(Recorder::create(path, config)?),
        None => None,
    };
    // Config changes (Foxglove parameters, SIGHUP) are checked where they arrive and applied between ticks.
    let (changes, change_queue) = Changes::new(config);
    let hangup = Arc::new(AtomicBool::new(false));
    signal_hook::flag::register(signal_hook::consts::SIGHUP, Arc::clone(&hangup))
        .context("installing the SIGHUP handler")?;
    let live = match options.foxglove {
        Some(addr) => {
            let server = LiveServer::start(addr, changes.clone())?;
            tracing::info!(addr = %server.addr(), "Foxglove live server listening on ws://{}", server.addr());
            Some(server)
        }
        None => None,
    };

    let waitset = WaitSetBuilder::new().create::<ipc::Service>().context("creating the WaitSet")?;
    let _cue_guard = waitset.attach_notification(&cue_listener).context("attaching the cue listener")?;
    let _object_guard = waitset.attach_notification(&object_listener).context("attaching the object listener")?;
    let period = config.daemon.tick_period();
    let event_mode = config.daemon.tick_mode == TickMode::Event;
    // Fixed mode ticks on the WaitSet's interval. Event mode has no interval: it waits with a timeout until the
    // next tick is due (one period after the last tick, or the minimum spacing after it when cues are waiting).
    let tick_guard =
        if event_mode { None } else { Some(waitset.attach_interval(period).context("attaching the tick interval")?) };
    let min_interval = Duration::from_secs_f64(config.daemon.event_min_interval_secs);

    let started = Instant::now();
    let field_every = if config.daemon.field_rate_hz > 0.0 {
        Some(((config.daemon.rate_hz / config.daemon.field_rate_hz).round() as u64).max(1))
    } else {
        None
    };
    // Event mode ticks irregularly, so the field goes out by tick time rather than every k-th tick.
    let field_period_ns = (config.daemon.field_rate_hz > 0.0).then(|| (1e9 / config.daemon.field_rate_hz) as i64);
    let mut next_field_ns = i64::MIN;
    // Event mode: an accepted cue is waiting for a tick (deferred by the minimum spacing).
    let mut cue_pending = false;
    let status_period = Duration::from_secs_f64(1.0 / config.daemon.status_rate_hz);
    let summary_period = Duration::from_secs_f64(config.daemon.summary_secs);
    let flush_period = Duration::from_secs_f64(config.daemon.record_flush_secs);
    let (mut next_status, mut next_summary, mut next_flush) =
        (started, started + summary_period, started + flush_period);
    let mut next_cleanup = started + DEAD_NODE_CLEANUP_PERIOD;
    let mut last_tick: Option<Instant> = None;
    let mut reject_log = RejectLog::new(REJECT_LOG_PERIOD);
    let rest_u = config.recognizer.field.h as f32;
    let rest_field = vec![rest_u; grid.cells()];
    let field_person = config.daemon.field_person_id;
    let mut publish_errors = 0u64;

    tracing::info!(
        prefix = services.prefix(),
        rate_hz = config.daemon.rate_hz,
        tick_mode = config.daemon.tick_mode.name(),
        field_rate_hz = config.daemon.field_rate_hz,
        record = ?recorder.as_ref().and_then(|r| r.path()).map(|p| p.display().to_string()),
        "orr-daemon running"
    );

    let outcome = loop {
        let mut tick_due = false;
        let result = match &tick_guard {
            Some(guard) => waitset.wait_and_process_once(|id| {
                if id.has_event_from(guard) {
                    tick_due = true;
                }
                CallbackProgression::Continue
            }),
            None => {
                let wait = if cue_pending { min_interval } else { period };
                let deadline = last_tick.unwrap_or(started) + wait;
                let timeout = deadline.saturating_duration_since(Instant::now());
                waitset.wait_and_process_once_with_timeout(|_| CallbackProgression::Continue, timeout)
            }
        };
        // SIGHUP interrupts the wait: re-read the config file (the change is queued like a parameter set).
        let hung_up = hangup.swap(false, Ordering::Relaxed);
        if hung_up {
            reload(&changes, options.reload.as_ref());
        }
        // Drain every listener on every wake-up: an undrained one wakes the WaitSet again at once.
        for listener in [&cue_listener, &object_listener] {
            if let Err(e) = listener.try_wait(|_| {}) {
                tracing::warn!("listener error: {e:?}");
            }
        }
        // Objects first: a cue refers to the scene it was made in.
        loop {
            match object_sub.receive() {
                Ok(Some(sample)) => {
                    let list: ObjectList = *sample;
                    drop(sample);
                    let recv_ns = realtime_ns();
                    let outcome = pipeline.on_objects(&list, recv_ns);
                    if let Err(r) = &outcome {
                        reject_log.warn(r.reason, &r.detail);
                    }
                    record(&mut recorder, |rec| rec.objects(&list, recv_ns, &outcome));
                }
                Ok(None) => break,
                Err(e) => {
                    tracing::warn!("receiving object lists failed: {e:?}");
                    break;
                }
            }
        }
        loop {
            match cue_sub.receive() {
                Ok(Some(sample)) => {
                    let cue: Cue = *sample;
                    drop(sample);
                    let recv_ns = realtime_ns();
                    let outcome = pipeline.on_cue(&cue, recv_ns);
                    match &outcome {
                        Ok(()) => cue_pending = event_mode,
                        Err(r) => reject_log.warn(r.reason, &r.detail),
                    }
                    record(&mut recorder, |rec| rec.cue(&cue, recv_ns, &outcome));
                }
                Ok(None) => break,
                Err(e) => {
                    tracing::warn!("receiving cues failed: {e:?}");
                    break;
                }
            }
        }

        // Between two ticks: the config changes accepted since the last turn, in the order they were accepted.
        for mut change in change_queue.drain() {
            apply(&mut pipeline, &mut recorder, live.as_ref(), &mut change);
        }

        if event_mode {
            let since = Instant::now().saturating_duration_since(last_tick.unwrap_or(started));
            tick_due = (cue_pending && since >= min_interval) || since >= period;
        }
        if tick_due {
            cue_pending = false;
            let mono = Instant::now();
            if last_tick.is_some_and(|t| mono.duration_since(t) > period.mul_f64(1.5)) {
                pipeline.status_mut().tick_overruns += 1;
            }
            last_tick = Some(mono);
            let (now_ns, refs) = pipeline.tick(realtime_ns());
            let refs: Vec<Referent> = refs.to_vec();
            let tick = pipeline.tick_count();
            for r in &refs {
                match referent_pub.send_copy(*r) {
                    Ok(_) => pipeline.status_mut().referents_published += 1,
                    Err(e) => {
                        publish_errors += 1;
                        tracing::debug!("publishing a referent failed: {e:?}");
                    }
                }
            }
            if recorder.is_some() || live.is_some() {
                let labelled: Vec<(Referent, Option<String>)> = refs
                    .iter()
                    .map(|r| (*r, r.object().and_then(|id| pipeline.label(id)).map(str::to_owned)))
                    .collect();
                record(&mut recorder, |rec| rec.tick(tick, now_ns, &labelled));
                if let Some(live) = &live {
                    live.publish(Frame::Referents(labelled));
                }
            }
            let field_due = if event_mode {
                field_period_ns.is_some_and(|p| {
                    let due = now_ns >= next_field_ns;
                    if due {
                        next_field_ns = now_ns.saturating_add(p);
                    }
                    due
                })
            } else {
                field_every.is_some_and(|k| tick % k == 0)
            };
            if field_due {
                let values = pipeline.recognizer().field(field_person).map_or(rest_field.as_slice(), |f| f.u());
                let info = FieldInfo {
                    stamp_ns: now_ns,
                    tick,
                    rows: grid.rows as u32,
                    cols: grid.cols as u32,
                    cell_size_m: grid.cell_size_m,
                    origin_x_m: 0.0,
                    origin_y_m: 0.0,
                };
                let sent = field_pub.loan_slice_uninit(values.len()).map(|mut sample| {
                    *sample.user_header_mut() = info;
                    sample.write_from_fn(|i| values[i])
                });
                let visuals = recorder.is_some().then(|| {
                    let (objects, cues) = scene_parts(&pipeline, &refs);
                    (foxglove::grid(now_ns, geometry, values), foxglove::scene(now_ns, &objects, &cues))
                });
                if let Some(live) = &live {
                    let (objects, cues) = scene_parts(&pipeline, &refs);
                    live.publish(Frame::Visuals { stamp_ns: now_ns, geometry, values: values.to_vec(), objects, cues });
                }
                match sent.map(|s| s.send()) {
                    Ok(Ok(_)) => pipeline.status_mut().fields_published += 1,
                    other => {
                        publish_errors += 1;
                        tracing::debug!("publishing the field failed: {other:?}");
                    }
                }
                if let Some((grid_json, scene_json)) = visuals {
                    record(&mut recorder, |rec| rec.visuals(now_ns, &grid_json, &scene_json));
                }
            }
        }

        let mono = Instant::now();
        if mono >= next_status {
            next_status = mono + status_period;
            let s = {
                let s = pipeline.status_mut();
                s.stamp_ns = realtime_ns();
                s.uptime_ns = u64::try_from(started.elapsed().as_nanos()).unwrap_or(u64::MAX);
                *s
            };
            if let Err(e) = status_pub.send_copy(s) {
                tracing::debug!("publishing the status failed: {e:?}");
            }
            record(&mut recorder, |rec| rec.status(&s));
            if let Some(live) = &live {
                live.publish(Frame::Status(s));
            }
        }
        if mono >= next_flush {
            next_flush = mono + flush_period;
            record(&mut recorder, |rec| rec.flush_and_rotate());
        }
        if mono >= next_cleanup {
            next_cleanup = mono + DEAD_NODE_CLEANUP_PERIOD;
            cleanup_dead_nodes();
        }
        if mono >= next_summary {
            next_summary = mono + summary_period;
            let s = pipeline.status();
            tracing::info!(
                ticks = s.ticks,
                cues = s.received_cues,
                objects = s.received_objects,
                rejected = s.rejected_total,
                persons = pipeline.recognizer().persons().count(),
                overruns = s.tick_overruns,
                publish_errors,
                live_dropped = live.as_ref().map_or(0, LiveServer::dropped),
                "summary"
            );
        }

        match result {
            // iceoryx2 reports a signal that interrupted the wait as `Interrupt`, whichever it was.
            // SIGHUP interrupts the wait too; it was handled above and the service goes on.
            Ok(WaitSetRunResult::Interrupt) if hung_up => {}
            Ok(WaitSetRunResult::TerminationRequest | WaitSetRunResult::Interrupt) => break Ok(()),
            Ok(_) => {}
            Err(e) => break Err(anyhow::anyhow!("the WaitSet failed: {e:?}")),
        }
    };
    if let Some(live) = live {
        live.stop();
    }
    let finished = recorder.map(Recorder::finish).transpose();
    let s = pipeline.status();
    match &outcome {
        Ok(()) => tracing::info!(
            ticks = s.ticks,
            cues = s.received_cues,
            rejected = s.rejected_total,
            referents = s.referents_published,
            "orr-daemon stopped on SIGTERM or SIGINT"
        ),
        Err(e) => tracing::error!("{e:#}"),
    }
    finished.context("finishing the recording")?;
    outcome
}

/// Runs one recording step; a write error stops the recording (with a log line), never the service.
fn record(recorder: &mut Option<Recorder>, step: impl FnOnce(&mut Recorder) -> anyhow::Result<()>) {
    if let Some(Err(e)) = recorder.as_mut().map(step) {
        tracing::error!("recording stopped after a write error: {e:#}");
        *recorder = None;
    }
}

/// Re-reads the config file on SIGHUP and queues the change; a bad file changes nothing (logged).
fn reload(changes: &Changes, reload: Option<&Reload>) {
    let Some(reload) = reload else {
        tracing::warn!("SIGHUP: the daemon runs without --config, there is no file to re-read; nothing changed");
        return;
    };
    match changes.submit_file(&reload.path, |c| reload.apply_overrides(c)) {
        Ok(changed) => tracing::info!(file = %reload.path.display(), ?changed, "SIGHUP: config re-read"),
        Err(e) => tracing::error!(file = %reload.path.display(), "SIGHUP: config refused, nothing changed: {e}"),
    }
}

/// Applies one checked config change between two ticks: the recogniser takes it, the log and the recording
/// say so, and the Foxglove clients hear of it.
fn apply(pipeline: &mut Pipeline, recorder: &mut Option<Recorder>, live: Option<&LiveServer>, change: &mut Change) {
    if let Err(e) = pipeline.reconfigure(&change.config.recognizer) {
        // Checked against the same config when it was accepted, so this is not expected.
        tracing::error!(source = change.source.name(), "config change not applied: {e}");
        crate::live::refuse(
            change,
            &Config { recognizer: pipeline.recognizer().config().clone(), ..change.config.clone() },
        );
        return;
    }
    let now_ns = realtime_ns();
    tracing::info!(source = change.source.name(), changed = ?change.changed, "config changed");
    let (config, changed, source) = (&change.config, &change.changed, change.source.name());
    record(recorder, |rec| rec.config_change(now_ns, config, changed, source));
    if let Some(live) = live {
        live.announce(change);
    }
}

fn scene_parts(pipeline: &Pipeline, refs: &[Referent]) -> (Vec<SceneObject>, Vec<CueView>) {
    let objects: Vec<SceneObject> = pipeline
        .recognizer()
        .objects()
        .map(|o| SceneObject {
            id: o.id,
            x_m: o.x_m,
            y_m: o.y_m,
            radius_m: o.radius_m,
            label: o.label.clone(),
            recognized: refs.iter().any(|r| r.state == STATE_RECOGNIZED && r.object() == Some(o.id)),
        })
        .collect();
    let cues: Vec<CueView> = pipeline.cue_views().copied().collect();
    (objects, cues)
}
