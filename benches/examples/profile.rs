//! A fixed amount of work for `valgrind --tool=callgrind` (instruction counts do not depend on the load):
//!
//! ```text
//! cargo build --release -p orr-benches --example profile
//! valgrind --tool=callgrind --callgrind-out-file=target/callgrind.tick \
//!     target/release/examples/profile tick 40x20 1 100
//! valgrind --tool=callgrind target/release/examples/profile field 40x20 fft 1000
//! ```
//!
//! `tick <size> <people> <ticks>` runs ticks of [`orr_benches::TickFixture`] after a warm-up;
//! `field <size> <direct|separable|fft|auto> <steps> [dense|recognized|idle]` runs field steps from that
//! [`orr_benches::FieldState`] (default `dense`; the separable engine with the DoG kernel).
//! Warm-up is the same in both modes, so subtracting a run with 0 ticks/steps leaves the measured part.
//!
//! With `ORR_PROFILE_TIME=1` the loop is also timed in batches of about 2 ms and the fastest and the median batch
//! are printed per iteration: on a loaded machine the fastest batch is the closest to the unloaded cost.

use std::process::ExitCode;

use dnf_core::Engine;
use orr_benches::{FieldState, SIZES, TickFixture, dog_kernel_spec, field_in_state, kernel, paper_kernel_spec};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: profile tick <size> <people> <ticks> | profile field <size> <engine> <steps> [state]";
    let (mode, size, what, count, state) = match args.as_slice() {
        [mode, size, what, count] => (mode, size, what, count, "dense"),
        [mode, size, what, count, state] => (mode, size, what, count, state.as_str()),
        _ => {
            eprintln!("{usage}");
            return ExitCode::FAILURE;
        }
    };
    let Some(state) = FieldState::ALL.into_iter().find(|s| s.name() == state) else {
        eprintln!("unknown state {state}; one of dense, recognized, idle");
        return ExitCode::FAILURE;
    };
    let Some(size) = SIZES.iter().copied().find(|s| s.name == size) else {
        eprintln!("unknown size {size}; one of 40x20, 200x100, 400x200");
        return ExitCode::FAILURE;
    };
    let Ok(count) = count.parse::<usize>() else {
        eprintln!("{usage}");
        return ExitCode::FAILURE;
    };
    match mode.as_str() {
        "tick" => {
            let Ok(people) = what.parse::<usize>() else {
                eprintln!("{usage}");
                return ExitCode::FAILURE;
            };
            let Ok(mut fixture) = TickFixture::new(size, people) else {
                eprintln!("fixture refused");
                return ExitCode::FAILURE;
            };
            fixture.warm_up(40);
            timed(count, || {
                std::hint::black_box(fixture.tick());
            });
            println!("{} of {people} recognised", fixture.recognized());
        }
        "field" => {
            let (spec, engine) = match what.as_str() {
                "direct" => (paper_kernel_spec(size.cell_size_m), Engine::Direct),
                "fft" => (paper_kernel_spec(size.cell_size_m), Engine::Fft),
                "auto" => (paper_kernel_spec(size.cell_size_m), Engine::Auto),
                "separable" => (dog_kernel_spec(), Engine::Separable),
                other => {
                    eprintln!("unknown engine {other}");
                    return ExitCode::FAILURE;
                }
            };
            let built =
                kernel(&spec, size).map_err(Into::into).and_then(|k| field_in_state(size, &k, engine, state, true));
            let Ok((mut field, stimulus)) = built else {
                eprintln!("field refused");
                return ExitCode::FAILURE;
            };
            let mut failed = false;
            timed(count, || failed |= field.step(std::hint::black_box(&stimulus), 0.1).is_err());
            if failed {
                return ExitCode::FAILURE;
            }
            let subnormal = |v: &[f32]| v.iter().filter(|x| x.is_subnormal()).count();
            println!(
                "peak u {:.3}; subnormal values: u {}, u_mem {}, output {} of {}",
                field.peak().u,
                subnormal(field.u()),
                subnormal(field.u_mem()),
                subnormal(field.output()),
                field.grid().cells(),
            );
        }
        _ => {
            eprintln!("{usage}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}

/// Runs `f` `count` times; with `ORR_PROFILE_TIME` set, in timed batches, printing the fastest and median batch.
fn timed(count: usize, mut f: impl FnMut()) {
    if std::env::var_os("ORR_PROFILE_TIME").is_none() {
        (0..count).for_each(|_| f());
        return;
    }
    let start = std::time::Instant::now();
    f();
    let once = start.elapsed().as_secs_f64().max(1e-9);
    let batch = ((2e-3 / once) as usize).max(1);
    let mut per_iter = Vec::new();
    let mut done = 1;
    while done < count {
        let n = batch.min(count - done);
        let t = std::time::Instant::now();
        (0..n).for_each(|_| f());
        per_iter.push(t.elapsed().as_secs_f64() / n as f64);
        done += n;
    }
    per_iter.sort_by(f64::total_cmp);
    if let (Some(min), Some(median)) = (per_iter.first(), per_iter.get(per_iter.len() / 2)) {
        println!("time per iteration: fastest batch {:.2} us, median batch {:.2} us", min * 1e6, median * 1e6);
    }
}
