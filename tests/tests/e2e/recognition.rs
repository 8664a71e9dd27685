//! Recognition through the real service: a pointed-at object, a switch, and bad input that is counted and
//! does not disturb.

use orr_msgs::{Cue, MODALITY_GAZE, MODALITY_POINTING, Object, ObjectList, RejectReason, STATE_RECOGNIZED};
use orr_tests::{Daemon, Peer, TIMEOUT, now_ns, unique_prefix};

use crate::{three_objects, tmp_dir};

fn recognized(id: u32) -> impl FnMut(&orr_msgs::Referent) -> bool {
    move |r| r.state == STATE_RECOGNIZED && r.object() == Some(id)
}

#[test]
fn a_pointed_at_object_is_recognised() {
    let prefix = unique_prefix("pointed");
    let peer = Peer::new(&prefix);
    let mut daemon = Daemon::start(&prefix, &[], &tmp_dir());
    peer.wait_ready(&daemon);
    peer.send_objects(three_objects(now_ns()));
    // A pointing ray from the person's hand at the middle object.
    let (ok, seen) = peer.drive_until(
        TIMEOUT,
        |t| Some(Cue::ray(t, 0, MODALITY_POINTING, [1.0, -0.3, 0.4], [0.0, 0.8, -0.4])),
        recognized(2),
    );
    assert!(
        ok,
        "object 2 not recognised; last referents {:?}\nlog:\n{}",
        seen.iter().rev().take(3).collect::<Vec<_>>(),
        daemon.log_text()
    );
    // Referents are the wire contract's: one person, increasing ticks, a sane confidence.
    let last = seen.last().expect("a referent");
    assert_eq!(last.person_id, 0);
    assert!(seen.windows(2).all(|w| w[0].tick < w[1].tick));
    assert!((0.0..=1.0).contains(&last.confidence));
    assert!(daemon.terminate().success());
}

#[test]
fn a_sender_slower_than_the_cue_hold_is_recognised() {
    // A perception pipeline at about 2 Hz (a frame every 0.48-0.5 s, the loop's 50 ms steps), slower than the
    // default's 0.1 s hold plus a tick: each frame drives the field until the next is due (orr-core's frame
    // clock), so the object is recognised. Without the clock 2 of every 5 ticks were driven, and it was not
    // within the 20 s (checked).
    let prefix = unique_prefix("slow");
    let peer = Peer::new(&prefix);
    let mut daemon = Daemon::start(&prefix, &[], &tmp_dir());
    peer.wait_ready(&daemon);
    peer.send_objects(three_objects(now_ns()));
    let mut last_ns = i64::MIN;
    let (ok, seen) = peer.drive_until(
        TIMEOUT,
        |t| {
            (t.saturating_sub(last_ns) >= 480_000_000).then(|| {
                last_ns = t;
                Cue::point(t, 0, MODALITY_GAZE, 1.0, 0.5)
            })
        },
        recognized(2),
    );
    assert!(
        ok,
        "object 2 not recognised from a 2 Hz sender; last referents {:?}\nlog:\n{}",
        seen.iter().rev().take(3).collect::<Vec<_>>(),
        daemon.log_text()
    );
    assert!(daemon.terminate().success());
}

#[test]
fn referents_follow_a_switch_to_another_object() {
    let prefix = unique_prefix("switch");
    let peer = Peer::new(&prefix);
    let mut daemon = Daemon::start(&prefix, &[], &tmp_dir());
    peer.wait_ready(&daemon);
    peer.send_objects(three_objects(now_ns()));
    let gaze_and_point = |x: f64| {
        move |t: i64| Some(Cue::point(t, 0, if t % 2 == 0 { MODALITY_GAZE } else { MODALITY_POINTING }, x, 0.5))
    };
    let (ok, _) = peer.drive_until(TIMEOUT, gaze_and_point(0.5), recognized(1));
    assert!(ok, "object 1 not recognised\n{}", daemon.log_text());
    let (ok, seen) = peer.drive_until(TIMEOUT, gaze_and_point(1.5), recognized(3));
    assert!(ok, "the switch to object 3 was not followed\n{}", daemon.log_text());
    // On the way the referent never names the middle object as recognised.
    assert!(!seen.iter().any(|r| r.state == STATE_RECOGNIZED && r.object() == Some(2)));
    assert!(daemon.terminate().success());
}

#[test]
fn bad_messages_are_counted_by_reason_and_do_not_disturb_recognition() {
    let prefix = unique_prefix("bad");
    let peer = Peer::new(&prefix);
    let mut daemon = Daemon::start(&prefix, &[], &tmp_dir());
    peer.wait_ready(&daemon);
    let t = now_ns();
    peer.send_objects(three_objects(t));
    let mut over_capacity = three_objects(t + 1);
    over_capacity.count = 65;
    peer.send_objects(over_capacity);
    peer.send_objects(
        ObjectList::from_objects(t + 2, &[Object::new(1, 0.5, 0.5, 0.04), Object::new(9, 1.0, 0.5, -0.1)])
            .expect("fits"),
    );
    let bad_cues = [
        Cue::point(t, 0, MODALITY_POINTING, f64::NAN, 0.5),
        Cue::ray(t, 0, MODALITY_POINTING, [1.0, -0.3, 0.4], [0.0, 0.0, 0.0]),
        Cue::point(t, 0, 7, 1.0, 0.5),
        Cue::point(t, 8, MODALITY_POINTING, 1.0, 0.5),
    ];
    let mut sent = 0u64;
    for c in bad_cues {
        peer.send_cue(c);
        sent += 1;
    }
    // Good cues at the middle object, interleaved with more bad ones.
    let (ok, _) = peer.drive_until(
        TIMEOUT,
        |now| {
            sent += 1;
            Some(Cue::point(now, 0, MODALITY_POINTING, 1.0, 0.5))
        },
        |r| r.state == STATE_RECOGNIZED && r.object() == Some(2),
    );
    assert!(ok, "bad input disturbed recognition\n{}", daemon.log_text());
    let status = peer
        .wait_status(TIMEOUT, |s| s.received_cues >= sent && s.received_objects >= 3)
        .unwrap_or_else(|| panic!("no status with all {sent} cues\n{}", daemon.log_text()));
    let expected = [
        RejectReason::NonFinite,
        RejectReason::ZeroDirection,
        RejectReason::UnknownModality,
        RejectReason::PersonBeyondBound,
        RejectReason::OverCapacity,
        RejectReason::NegativeRadius,
    ];
    for reason in RejectReason::ALL {
        let want = u64::from(expected.contains(&reason));
        assert_eq!(status.rejected(reason), want, "{reason}: {status:?}");
    }
    assert_eq!(status.rejected_total, 6);
    assert_eq!(status.accepted_objects, 1);
    assert_eq!(status.accepted_cues, sent - 4);
    assert!(status.ticks > 0 && status.referents_published > 0);
    // Logged at a bounded rate, and the loop went on.
    let log = daemon.log_text();
    assert!(log.contains("over_capacity") && log.contains("person_beyond_bound"), "{log}");
    assert!(daemon.terminate().success());
}
