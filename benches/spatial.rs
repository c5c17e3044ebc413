//! The spatial-algebra kernels of the hot path (RNEA/ABA) against nalgebra doing the same
//! arithmetic (issue 12: nalgebra where it serves; keep hand-written kernels where a benchmark
//! shows them faster). Each case runs over a 54-link chain like one pass of the algorithms:
//! composing joint placements (o_M_i = o_M_p · p_M_i), moving motions to the child
//! (v_i = iXp v_p) and forces to the parent (f_p += pXi f_i).

use criterion::{Criterion, criterion_group, criterion_main};
use halfstep::spatial::{Force, M3, Motion, Se3, V3};
use nalgebra::{Matrix3, Vector3};
use std::hint::black_box;

const N: usize = 54;

fn placements() -> Vec<Se3> {
    (0..N)
        .map(|i| {
            let a = 0.1 + 0.01 * i as f64;
            let axis = [
                V3::new(1.0, 0.0, 0.0),
                V3::new(0.0, 1.0, 0.0),
                V3::new(0.0, 0.0, 1.0),
            ][i % 3];
            Se3 {
                r: M3::rotation(axis, a),
                p: V3::new(0.01 * i as f64, -0.02, 0.05),
            }
        })
        .collect()
}

fn na(x: &Se3) -> (Matrix3<f64>, Vector3<f64>) {
    (
        Matrix3::from_fn(|i, j| x.r.m[i][j]),
        Vector3::new(x.p.x, x.p.y, x.p.z),
    )
}

fn bench(c: &mut Criterion) {
    let xs = placements();
    let nxs: Vec<_> = xs.iter().map(na).collect();
    let mut g = c.benchmark_group("spatial kernels, 54-link chain");
    g.bench_function("compose placements: hand-written Se3", |b| {
        b.iter(|| {
            let mut o = Se3::translation(V3::ZERO);
            for x in black_box(&xs) {
                o = o.compose(x);
            }
            black_box(o.p.x)
        })
    });
    g.bench_function("compose placements: nalgebra Matrix3/Vector3", |b| {
        b.iter(|| {
            let (mut r, mut p) = (Matrix3::identity(), Vector3::zeros());
            for (ri, pi) in black_box(&nxs) {
                p += r * pi;
                r *= ri;
            }
            black_box(p.x + r[(0, 0)])
        })
    });
    let m0 = Motion {
        lin: V3::new(0.1, -0.2, 0.3),
        ang: V3::new(0.5, 0.1, -0.4),
    };
    g.bench_function("motion to child (act_inv): hand-written", |b| {
        b.iter(|| {
            let mut v = black_box(m0);
            for x in black_box(&xs) {
                v = x.act_inv_motion(&v);
            }
            black_box(v.lin.x)
        })
    });
    g.bench_function("motion to child (act_inv): nalgebra", |b| {
        b.iter(|| {
            let (mut lin, mut ang) = (Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.5, 0.1, -0.4));
            for (r, p) in black_box(&nxs) {
                lin = r.tr_mul(&(lin - p.cross(&ang)));
                ang = r.tr_mul(&ang);
            }
            black_box(lin.x + ang.x)
        })
    });
    let f0 = Force {
        f: V3::new(1.0, -2.0, 30.0),
        n: V3::new(0.5, 0.1, -0.4),
    };
    g.bench_function("force to parent (act): hand-written", |b| {
        b.iter(|| {
            let mut f = black_box(f0);
            for x in black_box(&xs).iter().rev() {
                f = x.act_force(&f);
            }
            black_box(f.f.x)
        })
    });
    g.bench_function("force to parent (act): nalgebra", |b| {
        b.iter(|| {
            let (mut ff, mut nn) = (Vector3::new(1.0, -2.0, 30.0), Vector3::new(0.5, 0.1, -0.4));
            for (r, p) in black_box(&nxs).iter().rev() {
                let f2 = r * ff;
                nn = r * nn + p.cross(&f2);
                ff = f2;
            }
            black_box(ff.x + nn.x)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
