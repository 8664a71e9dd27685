//! A perception or behaviour process for the fault tests, to be killed with SIGKILL:
//!
//! ```text
//! orr-test-peer PREFIX NODE_NAME cues HZ PERSON MODALITY X Y   # point cues at (X, Y) at HZ until killed
//! orr-test-peer PREFIX NODE_NAME stall                         # a referent subscriber that never reads
//! orr-test-peer PREFIX NODE_NAME read                          # reads referents and status as they come
//! ```
//!
//! Prints `ready` on stdout once its ports exist; ends cleanly on SIGTERM or SIGINT.

use std::io::Write as _;
use std::time::{Duration, Instant};

use iceoryx2::node::NodeWaitFailure;
use iceoryx2::prelude::*;
use orr_msgs::{Cue, Services};

fn arg<T: std::str::FromStr>(args: &[String], i: usize, what: &str) -> T {
    args.get(i).and_then(|s| s.parse().ok()).unwrap_or_else(|| panic!("argument {i} ({what}) missing or invalid"))
}

/// Waits `cycle` on the node; false on SIGTERM or SIGINT. A sleep cut short by another signal (SIGCONT after a
/// SIGSTOP interrupts it on Linux) goes on.
fn alive(node: &Node<ipc::Service>, cycle: Duration) -> bool {
    !matches!(node.wait(cycle), Err(NodeWaitFailure::TerminationRequest))
}

fn ready() {
    println!("ready");
    std::io::stdout().flush().expect("stdout");
}

fn main() {
    iceoryx2::prelude::set_log_level_from_env_or(iceoryx2::prelude::LogLevel::Error);
    let args: Vec<String> = std::env::args().collect();
    let prefix: String = arg(&args, 1, "prefix");
    let node_name: String = arg(&args, 2, "node name");
    let mode: String = arg(&args, 3, "mode");
    let node =
        NodeBuilder::new().name(&NodeName::new(&node_name).expect("node name")).create::<ipc::Service>().expect("node");
    let services = Services::new(&prefix).expect("prefix").open(&node).expect("the services");
    match mode.as_str() {
        "cues" => {
            let hz: f64 = arg(&args, 4, "hz");
            let person: u32 = arg(&args, 5, "person");
            let modality: u8 = arg(&args, 6, "modality");
            let (x, y): (f64, f64) = (arg(&args, 7, "x"), arg(&args, 8, "y"));
            let publisher = services.cues.publisher_builder().create().expect("publisher");
            let notifier = services.cues_event.notifier_builder().create().expect("notifier");
            ready();
            let period = Duration::from_secs_f64(1.0 / hz);
            let mut next = Instant::now();
            while alive(&node, Duration::ZERO) {
                publisher.send_copy(Cue::point(orr_tests::now_ns(), person, modality, x, y)).expect("send");
                notifier.notify().expect("notify");
                next += period;
                if let Some(d) = next.checked_duration_since(Instant::now()) {
                    std::thread::sleep(d);
                }
            }
        }
        "stall" => {
            let _subscriber = services.referents.subscriber_builder().create().expect("subscriber");
            ready();
            // Never reads: its buffer fills up and stays full.
            while alive(&node, Duration::from_millis(100)) {}
        }
        "read" => {
            let referents = services.referents.subscriber_builder().create().expect("subscriber");
            let status = services.status.subscriber_builder().create().expect("subscriber");
            ready();
            // Holds each sample while it looks at it, so that a SIGKILL may well catch it holding one.
            while alive(&node, Duration::from_millis(5)) {
                while let Ok(Some(r)) = referents.receive() {
                    std::hint::black_box(r.tick);
                }
                while let Ok(Some(s)) = status.receive() {
                    std::hint::black_box(s.ticks);
                }
            }
        }
        other => panic!("unknown mode {other:?}"),
    }
}
