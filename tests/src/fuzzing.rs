//! The bodies of the fuzz targets in `fuzz/` (cargo-fuzz), as plain functions, so that the regression corpus
//! (`fuzz/corpus/<target>/` and `fuzz/regressions/<target>/`) also runs in the normal test suite without the
//! fuzzer (`tests/tests/e2e/fuzz_regressions.rs`). Each body panics exactly when it finds a bug.
//!
//! - [`ingest`]: arbitrary bytes reinterpreted as `Cue` and `ObjectList` wire payloads (plain data: every bit
//!   pattern is a valid value) through [`Pipeline`], the daemon's real ingestion path, with ticks in between.
//!   Every message must be accepted or rejected with a named reason (never `other`), every counter must add
//!   up, a rejection must leave the recogniser's state untouched, and every referent must be finite.
//! - [`config`]: arbitrary UTF-8 through the daemon's config parse and validation; a config that passes must
//!   validate again, render to TOML that parses back to the same config, and (when its grid is small enough to
//!   be quick) build a pipeline that ticks.
//! - [`recognizer`]: `orr-core`'s recogniser fed an arbitrary sequence of object lists, cues (points and rays,
//!   wild and sane values) and steps, decoded from the bytes with `arbitrary`; every referent must be finite and
//!   consistent (state, object, candidate and streak agree; one per tracked person, by id; the field is finite).

use arbitrary::{Arbitrary, Unstructured};
use orr_core::{Cue as CoreCue, Object as CoreObject, Ray, Recognizer, RecognizerConfig, State};
use orr_msgs::{Cue, ObjectList, RejectReason, Status, WireBytes, from_bytes};

use orr_daemon::config::Config;
use orr_daemon::pipeline::Pipeline;

/// The daemon's clock at the start of an [`ingest`] run (an arbitrary fixed moment, 2023-11-14).
pub const T0_NS: i64 = 1_700_000_000_000_000_000;

/// Grids larger than this are not built by [`config`] (a valid config may ask for a big field; building it
/// would only make the fuzzer slow, not find more).
pub const CONFIG_FUZZ_MAX_CELLS: usize = 1 << 14;

fn take<T: WireBytes + Default>(data: &[u8], at: &mut usize) -> T {
    let n = size_of::<T>();
    let end = (*at + n).min(data.len());
    let mut buf = vec![0u8; n];
    buf[..end - *at].copy_from_slice(&data[*at..end]);
    *at = end;
    from_bytes(&buf).unwrap_or_default()
}

fn check_counters(s: &Status) {
    let by_reason: u64 = s.rejected_by_reason.iter().sum();
    assert_eq!(s.rejected_total, by_reason, "rejected_total is the sum over reasons: {s:?}");
    assert_eq!(
        s.received_cues + s.received_objects,
        s.accepted_cues + s.accepted_objects + s.rejected_total,
        "received = accepted + rejected: {s:?}"
    );
}

fn check_wire_referents(refs: &[orr_msgs::Referent], now_ns: i64) {
    let mut last_person = None;
    for r in refs {
        assert!(last_person < Some(r.person_id), "referents by person id, one each: {refs:?}");
        last_person = Some(r.person_id);
        assert_eq!(r.stamp_ns, now_ns);
        assert!((0.0..=1.0).contains(&r.confidence), "confidence {r:?}");
        assert!((0.0..=1.0).contains(&r.ambiguity), "ambiguity {r:?}");
        assert!(r.peak_x_m.is_finite() && r.peak_y_m.is_finite() && r.peak_u.is_finite(), "peak {r:?}");
        assert!(r.state_name().is_some(), "state {r:?}");
        assert_eq!(r.state == orr_msgs::STATE_RECOGNIZED, r.has_object == 1, "object iff recognised: {r:?}");
        assert_eq!(r.has_candidate == 0, r.streak == 0, "a streak iff a candidate: {r:?}");
    }
}

/// The `ingest` target. The input is a sequence of records, each a tag byte and a payload:
///
/// - tag `% 4 == 0`: a `Cue` (the next 80 bytes, zero-padded at the end of the input);
/// - tag `% 4 == 1`: an `ObjectList` (the next 4112 bytes, zero-padded);
/// - tag `% 4 == 2`: a tick;
/// - tag `% 4 == 3`: the daemon's clock jumps by the next byte's value in 10 ms (or back, tag bit 2); a jump
///   forward with tag bit 3 is told to the pipeline as a step (`Pipeline::clock_stepped_forward`, as the service
///   does when `CLOCK_MONOTONIC` shows it), otherwise it is a pause.
///
/// With tag bit 7 set, the message's stamp is rewritten to lie within the last 2.55 s of the clock (so that
/// the fuzzer also reaches the paths after the stamp checks). Every message is received 1 ms after the last.
///
/// # Panics
/// When a message is neither accepted nor rejected with a named reason and counted, when a rejection changes
/// the recogniser's state, or a referent is not finite or consistent.
pub fn ingest(data: &[u8]) {
    let mut pipeline = Pipeline::new(&Config::default()).expect("the preset builds");
    let mut now = T0_NS;
    let mut at = 0;
    while at < data.len() {
        let tag = data[at];
        at += 1;
        now += 1_000_000;
        let rel_stamp = |raw: i64| now - (raw.rem_euclid(256) * 10_000_000);
        let before = *pipeline.status();
        let persons_before: Vec<u32> = pipeline.recognizer().persons().collect();
        let objects_before: Vec<CoreObject> = pipeline.recognizer().objects().cloned().collect();
        match tag % 4 {
            0 => {
                let mut cue: Cue = take(data, &mut at);
                if tag & 0x80 != 0 {
                    cue.stamp_ns = rel_stamp(cue.stamp_ns);
                }
                let outcome = pipeline.on_cue(&cue, now);
                let s = pipeline.status();
                assert_eq!(s.received_cues, before.received_cues + 1);
                match outcome {
                    Ok(()) => assert_eq!(s.accepted_cues, before.accepted_cues + 1),
                    Err(r) => {
                        assert_ne!(r.reason, RejectReason::Other, "a named reason for {cue:?}: {}", r.detail);
                        assert!(!r.detail.is_empty());
                        assert_eq!(s.rejected(r.reason), before.rejected(r.reason) + 1);
                        assert_eq!(s.accepted_cues, before.accepted_cues);
                        let persons: Vec<u32> = pipeline.recognizer().persons().collect();
                        assert_eq!(persons, persons_before, "a rejected cue adds no person");
                    }
                }
            }
            1 => {
                let mut list: ObjectList = take(data, &mut at);
                if tag & 0x80 != 0 {
                    list.stamp_ns = rel_stamp(list.stamp_ns);
                }
                let outcome = pipeline.on_objects(&list, now);
                let s = pipeline.status();
                assert_eq!(s.received_objects, before.received_objects + 1);
                match outcome {
                    Ok(()) => {
                        assert_eq!(s.accepted_objects, before.accepted_objects + 1);
                        let ids: Vec<u32> = pipeline.recognizer().objects().map(|o| o.id).collect();
                        let mut want: Vec<u32> = list.iter().map(|o| o.id).collect();
                        want.sort_unstable();
                        assert_eq!(ids, want, "an accepted list replaces the objects");
                    }
                    Err(r) => {
                        assert_ne!(r.reason, RejectReason::Other, "a named reason for {list:?}: {}", r.detail);
                        assert!(!r.detail.is_empty());
                        assert_eq!(s.rejected(r.reason), before.rejected(r.reason) + 1);
                        let objects: Vec<CoreObject> = pipeline.recognizer().objects().cloned().collect();
                        assert_eq!(objects, objects_before, "a rejected list leaves the previous one");
                    }
                }
            }
            2 => {
                let (t, refs) = pipeline.tick(now);
                let refs = refs.to_vec();
                assert!(t >= now);
                check_wire_referents(&refs, t);
                let persons: Vec<u32> = pipeline.recognizer().persons().collect();
                assert!(persons.len() <= Config::default().recognizer.max_persons);
                for p in persons {
                    let field = pipeline.recognizer().field(p).expect("a tracked person has a field");
                    assert!(field.u().iter().all(|v| v.is_finite()), "person {p}'s field is finite");
                }
            }
            _ => {
                let step = i64::from(data.get(at).copied().unwrap_or(0)) * 10_000_000;
                at += 1;
                if tag & 4 != 0 {
                    now -= step;
                } else {
                    if tag & 8 != 0 {
                        pipeline.clock_stepped_forward(step);
                    }
                    now += step;
                }
            }
        }
        check_counters(pipeline.status());
    }
}

/// The `config` target: arbitrary UTF-8 (other bytes are skipped) through [`Config::from_toml_str`].
///
/// # Panics
/// When parsing panics, a config that passed does not validate again or does not survive rendering and parsing
/// back, or its pipeline cannot be built or ticked.
pub fn config(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match Config::from_toml_str(text) {
        Err(e) => assert!(!e.to_string().is_empty(), "an error says what is wrong"),
        Ok(config) => {
            config.validate().expect("a parsed config validates again");
            let rendered = config.to_toml_string();
            let back = Config::from_toml_str(&rendered)
                .unwrap_or_else(|e| panic!("the rendered config does not parse back: {e}\n{rendered}"));
            assert_eq!(back, config, "the rendered config parses back to the same\n{rendered}");
            let cells = config.recognizer.grid().map(|g| g.cells()).unwrap_or(usize::MAX);
            if cells <= CONFIG_FUZZ_MAX_CELLS {
                let mut pipeline = Pipeline::new(&config).expect("a valid config builds a pipeline");
                let cue = Cue::point(T0_NS, 0, 0, config.recognizer.table.width_m / 2.0, 0.0);
                let _ = pipeline.on_cue(&cue, T0_NS);
                let (t, refs) = pipeline.tick(T0_NS);
                let refs = refs.to_vec();
                check_wire_referents(&refs, t);
            }
        }
    }
}

/// A coordinate: any `f64`, or a sane one on or near the 2 m x 1 m table.
#[derive(Debug, Clone, Copy, Arbitrary)]
enum Coord {
    Raw(f64),
    /// `-0.5 + n / 65535 * 3` m.
    Table(u16),
}

impl Coord {
    fn m(self) -> f64 {
        match self {
            Coord::Raw(v) => v,
            Coord::Table(n) => -0.5 + f64::from(n) / 65535.0 * 3.0,
        }
    }
}

#[derive(Debug, Clone, Arbitrary)]
struct ObjectSpec {
    id: u8,
    x: Coord,
    y: Coord,
    radius: Coord,
}

#[derive(Debug, Clone, Arbitrary)]
enum Geometry {
    Point(Coord, Coord),
    /// A ray from the origin along the direction (validated by `Ray::new`, or built by hand if that refuses it,
    /// so the recogniser's own check is exercised).
    Ray([Coord; 3], [Coord; 3]),
    /// A ray from `(x, y, 0.2 + h / 255 m)` straight down at the table: hits `(x, y)`.
    Down(Coord, Coord, u8),
}

#[derive(Debug, Clone, Arbitrary)]
struct CueSpec {
    person: u8,
    modality: u8,
    geometry: Geometry,
    variance: Option<Coord>,
    confidence: Option<f32>,
    /// The stamp: ns relative to the recogniser's clock.
    stamp_offset_ns: i32,
    camera_frame: bool,
}

#[derive(Debug, Clone, Arbitrary)]
enum Op {
    Objects(Vec<ObjectSpec>),
    Upsert(ObjectSpec),
    Remove(u8),
    Cue(CueSpec),
    Step,
    /// Step at the current time plus this many ms (negative: refused, nothing changes).
    StepAt(i16),
    Reset,
}

fn core_object(o: &ObjectSpec) -> CoreObject {
    CoreObject::new(u32::from(o.id % 16), o.x.m(), o.y.m(), o.radius.m())
}

fn core_cue(c: &CueSpec, now_ns: i64) -> CoreCue {
    let modality = usize::from(c.modality % 3);
    let mut cue = match c.geometry {
        Geometry::Point(x, y) => CoreCue::point(modality, x.m(), y.m()),
        Geometry::Ray(o, d) => {
            let (o, d) = (o.map(Coord::m), d.map(Coord::m));
            let ray = Ray::new(o, d).unwrap_or(Ray { origin: o.into(), direction: d.into() });
            CoreCue::ray(modality, ray)
        }
        Geometry::Down(x, y, h) => {
            let ray = Ray::new([x.m(), y.m(), 0.2 + f64::from(h) / 255.0], [0.0, 0.0, -1.0])
                .unwrap_or(Ray { origin: [x.m(), y.m(), 1.0].into(), direction: [0.0, 0.0, -1.0].into() });
            CoreCue::ray(modality, ray)
        }
    };
    cue = cue.at(now_ns.saturating_add(i64::from(c.stamp_offset_ns))).by(u32::from(c.person % 5));
    if let Some(v) = c.variance {
        cue = cue.with_variance(v.m());
    }
    if let Some(conf) = c.confidence {
        cue = cue.with_confidence(conf);
    }
    if c.camera_frame {
        cue = cue.in_camera_frame();
    }
    cue
}

fn check_core(rec: &Recognizer, max_persons: usize, just_stepped: bool) {
    let persons: Vec<u32> = rec.persons().collect();
    assert!(persons.len() <= max_persons, "at most max_persons tracked");
    let ids: Vec<u32> = rec.objects().map(|o| o.id).collect();
    for p in &persons {
        let field = rec.field(*p).expect("a field per tracked person");
        assert!(field.u().iter().all(|v| v.is_finite()), "person {p}'s field is finite");
    }
    assert!(rec.object_map().iter().all(|v| v.is_finite() && *v >= 0.0), "the object map is finite");
    let refs = rec.referents();
    assert!(refs.windows(2).all(|w| w[0].person_id < w[1].person_id), "one referent per person, by id");
    for r in refs {
        assert_eq!(r.stamp_ns, rec.now_ns());
        assert_eq!(r.tick, rec.tick());
        assert!((0.0..=1.0).contains(&r.confidence) && (0.0..=1.0).contains(&r.ambiguity), "{r:?}");
        assert!(r.peak_x_m.is_finite() && r.peak_y_m.is_finite() && r.peak_u.is_finite(), "{r:?}");
        match r.state {
            State::Idle => assert!(r.object_id.is_none() && r.candidate_id.is_none() && r.streak == 0, "{r:?}"),
            State::Tracking => assert!(r.object_id.is_none(), "{r:?}"),
            State::Recognized => assert!(r.object_id.is_some(), "{r:?}"),
        }
        assert_eq!(r.candidate_id.is_some(), r.streak > 0, "{r:?}");
        if let Some(c) = r.candidate_id.filter(|_| just_stepped) {
            assert!(ids.contains(&c), "the candidate is a current object: {r:?}");
        }
        assert!(r.runner_up_id != r.candidate_id || r.runner_up_id.is_none(), "{r:?}");
    }
}

/// The `recognizer` target: `orr-core`'s recogniser (the paper preset with 3 persons) fed the operations
/// decoded from the bytes.
///
/// # Panics
/// When a referent is not finite or consistent, a refused input changes the state, or time goes backwards.
pub fn recognizer(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let Ok(ops) = Vec::<Op>::arbitrary(&mut u) else { return };
    let mut config = RecognizerConfig::paper();
    config.max_persons = 3;
    let max_persons = config.max_persons;
    let mut rec = Recognizer::new(config).expect("the preset builds");
    let t0 = T0_NS;
    rec.step_at(t0).expect("forward in time");
    for op in ops.iter().take(256) {
        let (now, tick) = (rec.now_ns(), rec.tick());
        match op {
            Op::Objects(list) => {
                let objects: Vec<CoreObject> = list.iter().take(80).map(core_object).collect();
                let before: Vec<CoreObject> = rec.objects().cloned().collect();
                if rec.set_objects(&objects).is_err() {
                    let after: Vec<CoreObject> = rec.objects().cloned().collect();
                    assert_eq!(after, before, "a refused list leaves the objects");
                }
            }
            Op::Upsert(o) => {
                let before: Vec<CoreObject> = rec.objects().cloned().collect();
                if rec.upsert_object(core_object(o)).is_err() {
                    let after: Vec<CoreObject> = rec.objects().cloned().collect();
                    assert_eq!(after, before, "a refused object changes nothing");
                }
            }
            Op::Remove(id) => {
                rec.remove_object(u32::from(id % 16));
            }
            Op::Cue(c) => {
                let persons: Vec<u32> = rec.persons().collect();
                if rec.observe(core_cue(c, now)).map_or(true, |o| o.hit().is_none()) {
                    assert_eq!(rec.persons().collect::<Vec<_>>(), persons, "a refused or missing cue adds no person");
                }
            }
            Op::Step => {
                rec.step();
                assert!(rec.now_ns() > now && rec.tick() == tick + 1);
            }
            Op::StepAt(ms) => {
                let at = now.saturating_add(i64::from(*ms) * 1_000_000);
                match rec.step_at(at) {
                    Ok(_) => assert!(*ms >= 0 && rec.now_ns() == at && rec.tick() == tick + 1),
                    Err(_) => assert!(*ms < 0 && rec.now_ns() == now && rec.tick() == tick),
                }
            }
            Op::Reset => rec.reset(),
        }
        check_core(&rec, max_persons, matches!(op, Op::Step | Op::StepAt(_)));
    }
}
