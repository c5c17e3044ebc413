//! `halfstep boundary`'s sweep (issue 11, item 5: "under 10 s on this machine for the whole
//! table"): the paper scenario, the default 32 amplitudes × 4 sign patterns × 4 controllers =
//! 512 runs on the machine's cores.

use criterion::{Criterion, criterion_group, criterion_main};
use halfstep::boundary::{boundary, default_amplitudes};
use halfstep::scenario::Scenario;
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let sc = Scenario::paper();
    let amps = default_amplitudes();
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let mut g = c.benchmark_group("boundary");
    g.sample_size(10).measurement_time(Duration::from_secs(40));
    g.bench_function("512 runs, the whole table", |b| {
        b.iter(|| black_box(boundary(&sc, &amps, threads).unwrap().patterns.len()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
