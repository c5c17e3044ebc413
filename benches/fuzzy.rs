//! One evaluation of the paper's default regulator (101 output points) and its full
//! 101 x 101 transfer surface.

use criterion::{Criterion, criterion_group, criterion_main};
use halfstep::fuzzy::Fis;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let fis = Fis::paper_default();
    let mut ev = fis.compile().unwrap();
    let mut out = [0.0];
    c.bench_function("fuzzy eval paper default (101 pts)", |b| {
        b.iter(|| {
            ev.eval(black_box(&[0.037, -0.0013]), &mut out).unwrap();
            black_box(out[0])
        })
    });
    let xs = halfstep::fuzzy::linspace(fis.inputs[0].range, 101);
    let ys = halfstep::fuzzy::linspace(fis.inputs[1].range, 101);
    let mut z = vec![0.0; 101 * 101];
    c.bench_function("fuzzy surface 101x101 paper default", |b| {
        b.iter(|| {
            ev.surface_into(0, 1, 0, &xs, &ys, &[0.0, 0.0], &mut z)
                .unwrap();
            black_box(z[5000])
        })
    });
    let mut f = fis.clone();
    f.and_method = halfstep::fuzzy::AndMethod::Prod;
    f.imp_method = halfstep::fuzzy::ImpMethod::Prod;
    f.agg_method = halfstep::fuzzy::AggMethod::Sum;
    let mut ev2 = f.compile().unwrap();
    c.bench_function("fuzzy eval prod/prod/sum (101 pts, rule by rule)", |b| {
        b.iter(|| {
            ev2.eval(black_box(&[0.037, -0.0013]), &mut out).unwrap();
            black_box(out[0])
        })
    });
    c.bench_function("fuzzy compile paper default", |b| {
        b.iter(|| black_box(&fis).compile().unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
