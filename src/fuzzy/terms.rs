//! The membership functions beyond MATLAB's classic eight: MATLAB's S/Z/Pi shapes and
//! fuzzylite's own terms, written as fuzzylite 8 (pyfuzzylite) computes them; and the
//! Tsukamoto inverses of the monotonic ones.

use super::MfKind;

/// MATLAB `smf` = fuzzylite `SShape`.
fn s_shape(x: f64, s: f64, e: f64) -> f64 {
    if x <= s {
        0.0
    } else if x <= 0.5 * (s + e) {
        let t = (x - s) / (e - s);
        2.0 * t * t
    } else if x < e {
        let t = (x - e) / (e - s);
        1.0 - 2.0 * t * t
    } else {
        1.0
    }
}

/// MATLAB `zmf` = fuzzylite `ZShape`.
fn z_shape(x: f64, s: f64, e: f64) -> f64 {
    if x <= s {
        1.0
    } else if x < 0.5 * (s + e) {
        let t = (x - s) / (e - s);
        1.0 - 2.0 * t * t
    } else if x < e {
        let t = (x - e) / (e - s);
        2.0 * t * t
    } else {
        0.0
    }
}

fn ramp(x: f64, s: f64, e: f64) -> f64 {
    if s == e {
        f64::NAN
    } else if s < e {
        if x <= s {
            0.0
        } else if x >= e {
            1.0
        } else {
            (x - s) / (e - s)
        }
    } else if x >= s {
        0.0
    } else if x <= e {
        1.0
    } else {
        (s - x) / (s - e)
    }
}

/// Membership of the kinds not handled in `mf.rs` (`p` has the checked length).
pub(crate) fn eval_more(kind: MfKind, p: &[f64], x: f64) -> f64 {
    match kind {
        MfKind::Smf => {
            // MATLAB: a step at the midpoint when a >= b.
            if p[0] >= p[1] {
                f64::from(x >= 0.5 * (p[0] + p[1]))
            } else {
                s_shape(x, p[0], p[1])
            }
        }
        MfKind::Zmf => {
            if p[0] >= p[1] {
                f64::from(x <= 0.5 * (p[0] + p[1]))
            } else {
                z_shape(x, p[0], p[1])
            }
        }
        MfKind::Pimf => s_shape(x, p[0], p[1]) * z_shape(x, p[2], p[3]),
        MfKind::Linsmf => {
            if x <= p[0] {
                0.0
            } else if x >= p[1] {
                1.0
            } else {
                (x - p[0]) / (p[1] - p[0])
            }
        }
        MfKind::Linzmf => {
            if x <= p[0] {
                1.0
            } else if x >= p[1] {
                0.0
            } else {
                (p[1] - x) / (p[1] - p[0])
            }
        }
        MfKind::Ramp => ramp(x, p[0], p[1]),
        MfKind::Concave => {
            let (i, e) = (p[0], p[1]);
            if i <= e && x < e {
                (e - i) / (2.0 * e - i - x)
            } else if i >= e && x > e {
                (i - e) / (i - 2.0 * e + x)
            } else {
                1.0
            }
        }
        MfKind::Cosine => {
            let (c, w) = (p[0], p[1]);
            if x >= c - 0.5 * w && x <= c + 0.5 * w {
                0.5 * (1.0 + (2.0 / w * std::f64::consts::PI * (x - c)).cos())
            } else {
                0.0
            }
        }
        MfKind::Spike => (-(10.0 / p[1] * (x - p[0])).abs()).exp(),
        MfKind::Rectangle => {
            let (s, e) = (p[0].min(p[1]), p[0].max(p[1]));
            f64::from(s <= x && x <= e)
        }
        MfKind::Binary => {
            let (s, d) = (p[0], p[1]);
            f64::from((d > s && x >= s) || (d < s && x <= s))
        }
        MfKind::Arc => {
            let (s, e) = (p[0], p[1]);
            let r = e - s;
            let c = s + r;
            let (left, right) = (s > e, s < e);
            if (left && c <= x && x <= s) || (right && s <= x && x <= c) {
                (r * r - (x - c) * (x - c)).sqrt() / r.abs()
            } else {
                f64::from((left && x < e) || (right && x > e))
            }
        }
        MfKind::Semiellipse => {
            let (s, e) = (p[0].min(p[1]), p[0].max(p[1]));
            let r = (e - s) / 2.0;
            let c = s + r;
            if x >= s && x <= e {
                (r * r - (x - c) * (x - c)).sqrt() / r
            } else {
                0.0
            }
        }
        MfKind::Discrete => {
            // numpy.interp: clamped to the first/last y outside the points.
            let n = p.len() / 2;
            if n == 0 {
                return f64::NAN;
            }
            if x <= p[0] {
                return p[1];
            }
            if x >= p[2 * (n - 1)] {
                return p[2 * n - 1];
            }
            for k in 1..n {
                let (x1, y1) = (p[2 * k], p[2 * k + 1]);
                if x < x1 {
                    let (x0, y0) = (p[2 * k - 2], p[2 * k - 1]);
                    return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
                }
                if x == x1 {
                    return y1;
                }
            }
            p[2 * n - 1]
        }
        _ => f64::NAN,
    }
}

/// The Tsukamoto inverse of a monotonic term of height `h` at degree `y` (pyfuzzylite's).
pub(crate) fn tsukamoto(kind: MfKind, p: &[f64], h: f64, y: f64) -> f64 {
    match kind {
        MfKind::Ramp => p[0] + (p[1] - p[0]) * y / h,
        MfKind::Sigmf => {
            // params [slope inflection]
            p[1] + (h / y - 1.0).ln() / -p[0]
        }
        MfKind::Concave => h * (p[0] - p[1]) / y + 2.0 * p[1] - p[0],
        MfKind::Smf => {
            let (s, e) = (p[0], p[1]);
            if y <= h / 2.0 {
                s + (e - s) * (y / (2.0 * h)).sqrt()
            } else {
                e - (e - s) * ((h - y) / (2.0 * h)).sqrt()
            }
        }
        MfKind::Zmf => {
            let (s, e) = (p[0], p[1]);
            if y <= h / 2.0 {
                e - (e - s) * (y / (2.0 * h)).sqrt()
            } else {
                s + (e - s) * ((h - y) / (2.0 * h)).sqrt()
            }
        }
        MfKind::Arc => {
            let (s, e) = (p[0], p[1]);
            let r = e - s;
            let c = s + r;
            let sign = if s < e { -1.0 } else { 1.0 };
            c + sign * (r * r - (y * r / h) * (y * r / h)).sqrt()
        }
        _ => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_at_their_landmarks() {
        assert_eq!(eval_more(MfKind::Smf, &[0.0, 2.0], 1.0), 0.5);
        assert_eq!(eval_more(MfKind::Zmf, &[0.0, 2.0], 1.0), 0.5);
        assert_eq!(eval_more(MfKind::Pimf, &[0.0, 1.0, 2.0, 3.0], 1.5), 1.0);
        assert_eq!(eval_more(MfKind::Ramp, &[1.0, 0.0], 0.25), 0.75);
        assert_eq!(
            eval_more(MfKind::Discrete, &[0.0, 0.0, 2.0, 1.0], 0.5),
            0.25
        );
        assert_eq!(eval_more(MfKind::Discrete, &[0.0, 0.0, 2.0, 1.0], 5.0), 1.0);
        assert!((eval_more(MfKind::Cosine, &[0.0, 2.0], 0.5) - 0.5).abs() < 1e-12);
        assert_eq!(eval_more(MfKind::Concave, &[0.0, 1.0], 0.0), 0.5);
        assert_eq!(eval_more(MfKind::Rectangle, &[2.0, 1.0], 1.5), 1.0);
        assert_eq!(eval_more(MfKind::Binary, &[1.0, 2.0], 0.5), 0.0);
        assert_eq!(eval_more(MfKind::Semiellipse, &[0.0, 2.0], 1.0), 1.0);
    }

    #[test]
    fn tsukamoto_inverts_the_monotonic_terms() {
        for (k, p) in [
            (MfKind::Ramp, vec![0.2, 0.9]),
            (MfKind::Ramp, vec![0.9, 0.2]),
            (MfKind::Sigmf, vec![12.0, 0.4]),
            (MfKind::Smf, vec![0.1, 0.8]),
            (MfKind::Zmf, vec![0.1, 0.8]),
            (MfKind::Concave, vec![0.3, 0.7]),
            (MfKind::Arc, vec![0.1, 0.8]),
        ] {
            for y in [0.2, 0.5, 0.9] {
                let x = tsukamoto(k, &p, 1.0, y);
                let mu = if k == MfKind::Sigmf {
                    1.0 / (1.0 + (-p[0] * (x - p[1])).exp())
                } else {
                    eval_more(k, &p, x)
                };
                assert!((mu - y).abs() < 1e-9, "{k:?} {y}: {mu}");
            }
        }
    }
}
