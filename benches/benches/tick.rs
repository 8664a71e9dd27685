//! One full recogniser tick (cues in, gesture and attention maps, one field step per person, selection,
//! confidence) at 40 x 20, 200 x 100 and 400 x 200 cells with 1, 4 and 16 simulated people.
//!
//! Ids: `tick/<people>p/<cols>x<rows>`; throughput is cells x people (field units updated per tick).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use orr_benches::{PEOPLE, SIZES, TickFixture, timed_run};

fn tick(c: &mut Criterion) {
    let mut group = c.benchmark_group("tick");
    group.warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    for people in PEOPLE {
        for size in SIZES {
            // Ten seconds of the 400 x 200 16-person case take long; fewer samples keep the run bounded.
            if size.cells() * people > 100_000 {
                group.sample_size(10);
            } else {
                group.sample_size(50);
            }
            group.throughput(Throughput::Elements((size.cells() * people) as u64));
            let mut fixture = TickFixture::new(size, people).expect("fixture builds");
            // The smoke run (unoptimised) only checks that the tick runs.
            fixture.warm_up(if timed_run() { 40 } else { 2 });
            eprintln!(
                "tick/{people}p/{}: engine {:?}, {} of {people} people recognised after warm-up",
                size.name,
                fixture.recognizer.field(0).map(|f| f.plan().engine()),
                fixture.recognized(),
            );
            group.bench_function(BenchmarkId::new(format!("{people}p"), size.name), |b| {
                b.iter(|| black_box(fixture.tick()));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, tick);
criterion_main!(benches);
