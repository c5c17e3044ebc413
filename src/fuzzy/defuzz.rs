//! Defuzzification on sampled output sets: MATLAB's `defuzz`, fuzzylite's integral
//! defuzzifiers and Octave's toolkit's.

use super::Defuzz;

/// `(sum(mu), sum(x mu))` in four interleaved partial sums (vectorises; the summation
/// order differs from a plain loop only in the last bits).
#[inline]
fn sum_and_moment(x: &[f64], mu: &[f64]) -> (f64, f64) {
    let n = x.len().min(mu.len());
    let (x, mu) = (&x[..n], &mu[..n]);
    let mut s = [0.0f64; 4];
    let mut m = [0.0f64; 4];
    let xc = x.chunks_exact(4);
    let mc = mu.chunks_exact(4);
    let (xr, mr) = (xc.remainder(), mc.remainder());
    for (xs, ms) in xc.zip(mc) {
        for k in 0..4 {
            s[k] += ms[k];
            m[k] += xs[k] * ms[k];
        }
    }
    let mut total = (s[0] + s[1]) + (s[2] + s[3]);
    let mut moment = (m[0] + m[1]) + (m[2] + m[3]);
    for (x, u) in xr.iter().zip(mr) {
        total += u;
        moment += x * u;
    }
    (total, moment)
}

/// MATLAB `defuzz(x, mf, method)` on samples `x` (ascending) with memberships `mu`.
/// `None` when the set is empty (all `mu <= 0`), where MATLAB returns the range midpoint.
/// Sugeno methods return `None`.
pub fn defuzz(method: Defuzz, x: &[f64], mu: &[f64]) -> Option<f64> {
    if method == Defuzz::Centroid {
        let (total, m) = sum_and_moment(x, mu);
        return (total > 0.0).then(|| m / total);
    }
    let total: f64 = mu.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    match method {
        Defuzz::Centroid => None,
        Defuzz::Bisector => {
            let half = total / 2.0;
            let mut acc = 0.0;
            for (k, &m) in mu.iter().enumerate() {
                acc += m;
                if acc >= half {
                    return Some(x[k]);
                }
            }
            x.last().copied()
        }
        Defuzz::Mom | Defuzz::Som | Defuzz::Lom => {
            let max = mu.iter().copied().fold(0.0, f64::max);
            let at_max = x
                .iter()
                .zip(mu)
                .filter(|(_, m)| **m == max)
                .map(|(x, _)| *x);
            match method {
                Defuzz::Mom => {
                    let (s, c) = at_max.fold((0.0, 0usize), |(s, c), x| (s + x, c + 1));
                    Some(s / c as f64)
                }
                // MATLAB: min/max of |x|, first such point in x order on ties.
                Defuzz::Som => at_max.reduce(|a, b| if b.abs() < a.abs() { b } else { a }),
                _ => at_max.reduce(|a, b| if b.abs() > a.abs() { b } else { a }),
            }
        }
        Defuzz::Wtaver | Defuzz::Wtsum => None,
    }
}

/// fuzzylite's integral defuzzifiers on the midpoint samples `x` with memberships `mu`;
/// NaN when the set is empty (pyfuzzylite 8's definitions: MOM/SOM/LOM over the points of
/// maximal, positive membership by `x`; the bisector where the running area is nearest half).
pub fn defuzz_fuzzylite(method: Defuzz, x: &[f64], mu: &[f64]) -> f64 {
    match method {
        Defuzz::Centroid => {
            let (total, m) = sum_and_moment(x, mu);
            m / total
        }
        Defuzz::Bisector => {
            let total: f64 = mu.iter().filter(|m| !m.is_nan()).sum();
            let mut acc = 0.0;
            let mut best = f64::INFINITY;
            for &m in mu {
                acc += if m.is_nan() { 0.0 } else { m };
                best = best.min((acc / total - 0.5).abs());
            }
            let (mut s, mut c, mut acc) = (0.0, 0usize, 0.0);
            for (&xi, &m) in x.iter().zip(mu) {
                acc += if m.is_nan() { 0.0 } else { m };
                if (acc / total - 0.5).abs() == best {
                    s += xi;
                    c += 1;
                }
            }
            if c == 0 { f64::NAN } else { s / c as f64 }
        }
        Defuzz::Mom | Defuzz::Som | Defuzz::Lom => {
            let max = mu.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if !(max > 0.0) {
                return f64::NAN;
            }
            let at = x
                .iter()
                .zip(mu)
                .filter(|(_, m)| **m == max)
                .map(|(x, _)| *x);
            match method {
                Defuzz::Mom => {
                    let (s, c) = at.fold((0.0, 0usize), |(s, c), x| (s + x, c + 1));
                    s / c as f64
                }
                Defuzz::Som => at.fold(f64::INFINITY, f64::min),
                _ => at.fold(f64::NEG_INFINITY, f64::max),
            }
        }
        Defuzz::Wtaver | Defuzz::Wtsum => f64::NAN,
    }
}

/// Octave's fuzzy-logic-toolkit `defuzz` on the samples `x` with memberships `mu`: centroid
/// by the trapezoidal rule, MOM the mean and SOM/LOM the smallest/largest `x` of the maximal
/// points; the bisector as MATLAB's. NaN when the set is empty.
pub fn defuzz_octave(method: Defuzz, x: &[f64], mu: &[f64]) -> f64 {
    match method {
        Defuzz::Centroid => {
            let (mut a, mut m) = (0.0, 0.0);
            for k in 1..x.len().min(mu.len()) {
                let dx = x[k] - x[k - 1];
                a += dx * (mu[k] + mu[k - 1]) / 2.0;
                m += dx * (x[k] * mu[k] + x[k - 1] * mu[k - 1]) / 2.0;
            }
            m / a
        }
        Defuzz::Som | Defuzz::Lom => {
            let max = mu.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let at = x
                .iter()
                .zip(mu)
                .filter(|(_, m)| **m == max)
                .map(|(x, _)| *x);
            if method == Defuzz::Som {
                at.fold(f64::INFINITY, f64::min)
            } else {
                at.fold(f64::NEG_INFINITY, f64::max)
            }
        }
        _ => defuzz(method, x, mu).unwrap_or(f64::NAN),
    }
}
