//! Field step per convolution engine at 40 x 20, 200 x 100 and 400 x 200 cells, from each of the states a real
//! field goes through ([`orr_benches::FieldState`]: a dense random stimulus, a recogniser's field after a
//! recognised reference, a field after a long idle period).
//!
//! Kernel: the paper preset's Eq. 2 at the physical width it implies (sigma = 0.035 m) for `direct`, `fft` and
//! `auto`; the paper kernel has no accurate low-rank split, so the `separable` row uses a difference of Gaussians
//! of the same reach (`dog-separable`, with `dog-auto` beside it for comparison).
//!
//! Ids: `field_<state>/<engine>/<cols>x<rows>`, state one of `dense`, `recognized`, `idle`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use dnf_core::Engine;
use orr_benches::{FieldState, SIZES, dog_kernel_spec, field_in_state, kernel, paper_kernel_spec, timed_run};

fn field_step(c: &mut Criterion) {
    let timed = timed_run();
    for state in FieldState::ALL {
        let mut group = c.benchmark_group(state.group());
        group.warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
        for size in SIZES {
            group.throughput(Throughput::Elements(size.cells() as u64));
            let paper = kernel(&paper_kernel_spec(size.cell_size_m), size).expect("paper kernel builds");
            let dog = kernel(&dog_kernel_spec(), size).expect("DoG kernel builds");
            let rows: [(&str, &dnf_core::Kernel, Engine); 5] = [
                ("direct", &paper, Engine::Direct),
                ("fft", &paper, Engine::Fft),
                ("auto", &paper, Engine::Auto),
                ("dog-separable", &dog, Engine::Separable),
                ("dog-auto", &dog, Engine::Auto),
            ];
            for (name, k, engine) in rows {
                let id = format!("{}/{name}/{}", state.group(), size.name);
                if !timed && engine == Engine::Direct && size.cells() >= 20_000 {
                    eprintln!("{id}: skipped in the smoke run (seconds per step unoptimised)");
                    continue;
                }
                let (mut field, stimulus) = field_in_state(size, k, engine, state, timed).expect("field builds");
                eprintln!(
                    "{id}: kernel {}x{} taps, engine {:?}{}",
                    field.plan().kernel().rows(),
                    field.plan().kernel().cols(),
                    field.plan().engine(),
                    field.plan().separable_rank().map(|r| format!(" rank {r}")).unwrap_or_default(),
                );
                // Direct summation at 1 cm and 5 mm takes 10-500 ms a step: fewer samples keep the run bounded.
                group.sample_size(if engine == Engine::Direct && size.cells() >= 20_000 { 10 } else { 50 });
                group.bench_function(BenchmarkId::new(name, size.name), |b| {
                    b.iter(|| field.step(black_box(&stimulus), 0.1).expect("step"));
                });
            }
        }
        group.finish();
    }
}

criterion_group!(benches, field_step);
criterion_main!(benches);
