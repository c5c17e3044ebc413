//! The workbench's edit → new recording path (issue 7, issue 20 item 2): an edit, then both
//! regulators' new recordings (the reference is reused when only control changed; since issue
//! 20 a control edit resumes each run at the first sample it can change), and a body edit (the
//! reference is solved again). `App::resimulate` is the synchronous path the window's
//! background worker runs too.
//!
//! The edits, on the paper scenario: Table 2's k_p limit (never reached in the half-step: no
//! sample changes; the case the table measured), k_d's limit (reached mid-run: the PID
//! run changes from sample ~140, the fuzzy run not at all), the zone edge (both runs change
//! from ~210–220), a membership function of the error (a drag step in the fuzzy editor: the
//! fuzzy run changes from sample 0, the PID run not at all), and the body's mass.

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
    g.bench_function("kd limit edit (reached mid-run) -> both recordings", |b| {
        b.iter(|| {
            k += 1;
            app.scenario.control.local_pid.kd[0].max = 0.3 + 0.01 * (k % 7) as f64;
            black_box(app.resimulate())
        })
    });
    g.bench_function("zone edit -> both recordings", |b| {
        b.iter(|| {
            k += 1;
            app.scenario.control.zone_mm = 5.0 + 0.05 * (k % 7) as f64;
            black_box(app.resimulate())
        })
    });
    let fis = app.fis().expect("the fuzzy system");
    let [lo, hi] = fis.inputs[0].range;
    g.bench_function("fuzzy set drag step -> both recordings", |b| {
        b.iter(|| {
            k += 1;
            let mut f = fis.clone();
            f.inputs[0].mfs[1].params[0] += 0.002 * (hi - lo) * (k % 7) as f64;
            black_box(app.set_fis(&f, true))
        })
    });
    app.end_gesture();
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
