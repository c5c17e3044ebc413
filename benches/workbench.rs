//! The workbench's edit → new recording path (issue 7): change a Table 2 gain and re-simulate
//! the half-step with both regulators (the reference is reused when only control changed), and
//! the same after a body edit (the reference is solved again).

use criterion::{Criterion, criterion_group, criterion_main};
use halfstep::workbench::App;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // SAFETY: single-threaded at this point; the workbench reads it to find its settings.
    unsafe {
        std::env::set_var(
            "HALFSTEP_CONFIG_DIR",
            std::env::temp_dir().join("halfstep-bench-config"),
        )
    };
    let mut app = App::paper();
    let mut g = c.benchmark_group("workbench");
    g.sample_size(10);
    let mut k = 0u64;
    g.bench_function("gain edit -> new recording (both regulators)", |b| {
        b.iter(|| {
            k += 1;
            app.scenario.control.local_pid.kp[0].max = 200.0 - (k % 7) as f64;
            black_box(app.resimulate())
        })
    });
    g.bench_function("body edit -> new reference and recording", |b| {
        b.iter(|| {
            k += 1;
            app.scenario.body.mass_kg = 75.0 + (k % 5) as f64 * 0.1;
            black_box(app.resimulate())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
