//! The ZMP sensor that the regulators read (scenario `[sensing]`): measurement noise, a
//! first-order low-pass, a transport delay. No allocation: the delay line is inline.

use crate::scenario::{MAX_SENSOR_DELAY, Sensing};

/// The state of the ZMP sensor between samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZmpSensor {
    /// Low-pass coefficient α = 1 − e^(−2π f_c T) (1: no filter).
    alpha: f64,
    /// Filter output, m.
    filtered: [f64; 2],
    /// Delay line of filter outputs (ring), m.
    line: [[f64; 2]; MAX_SENSOR_DELAY + 1],
    /// Next write position in `line`.
    head: usize,
    /// Delay, samples.
    delay: usize,
    /// Noise σ, m.
    noise_m: f64,
    /// The noise generator.
    rng: SplitMix64,
    /// The last sensed value, m.
    sensed: [f64; 2],
}

impl ZmpSensor {
    /// A sensor in steady state at the true ZMP `z0` (m); `dt` the sample time, s.
    pub fn new(s: &Sensing, dt: f64, z0: [f64; 2]) -> ZmpSensor {
        let alpha = match s.zmp_cutoff_hz {
            Some(fc) => 1.0 - (-2.0 * std::f64::consts::PI * fc * dt).exp(),
            None => 1.0,
        };
        ZmpSensor {
            alpha,
            filtered: z0,
            line: [z0; MAX_SENSOR_DELAY + 1],
            head: 0,
            delay: s.zmp_delay_samples.min(MAX_SENSOR_DELAY),
            noise_m: s.zmp_noise_mm * 1e-3,
            rng: SplitMix64::new(s.noise_seed),
            sensed: z0,
        }
    }

    /// The value the regulator read at the last [`ZmpSensor::measure`], m.
    pub fn sensed(&self) -> [f64; 2] {
        self.sensed
    }

    /// One sample: the true ZMP `z` (m) in, the sensed ZMP out (m).
    pub fn measure(&mut self, z: [f64; 2]) -> [f64; 2] {
        for (k, zk) in z.iter().enumerate() {
            let raw = if self.noise_m > 0.0 {
                zk + self.noise_m * self.gaussian()
            } else {
                *zk
            };
            self.filtered[k] = if self.alpha == 1.0 {
                raw
            } else {
                self.filtered[k] + self.alpha * (raw - self.filtered[k])
            };
        }
        let n = self.line.len();
        self.line[self.head] = self.filtered;
        self.sensed = self.line[(self.head + n - self.delay) % n];
        self.head = (self.head + 1) % n;
        self.sensed
    }

    /// A standard normal draw (Box–Muller, one of the pair).
    fn gaussian(&mut self) -> f64 {
        let u1 = ((self.rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
        let u2 = self.rng.next_f64();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// A small seeded generator (splitmix64): the sensor's noise and the sweep's Latin hypercube.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator seeded with `seed` (the same seed gives the same sequence).
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed ^ 0x9e37_79b9_7f4a_7c15)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A uniform draw in [0, 1) (53 bits).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A uniform integer in 0..n (n ≥ 1; Lemire's multiply-shift, negligible bias for small n).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sensing(fc: Option<f64>, delay: usize, noise_mm: f64) -> Sensing {
        Sensing {
            zmp_cutoff_hz: fc,
            zmp_delay_samples: delay,
            zmp_noise_mm: noise_mm,
            noise_seed: 7,
        }
    }

    #[test]
    fn ideal_sensor_passes_the_true_zmp() {
        let mut s = ZmpSensor::new(&Sensing::default(), 1e-3, [0.0; 2]);
        assert_eq!(s.measure([0.01, -0.02]), [0.01, -0.02]);
    }

    #[test]
    fn delay_shifts_by_whole_samples() {
        let mut s = ZmpSensor::new(&sensing(None, 2, 0.0), 1e-3, [0.0; 2]);
        let out: Vec<f64> = (1..=5).map(|k| s.measure([k as f64, 0.0])[0]).collect();
        assert_eq!(out, vec![0.0, 0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn low_pass_step_response_is_the_first_order_one() {
        // A step of 1: after n samples the output is 1 − e^(−2π f_c n T).
        let (fc, dt) = (20.0, 1e-3);
        let mut s = ZmpSensor::new(&sensing(Some(fc), 0, 0.0), dt, [0.0; 2]);
        for n in 1..=50 {
            let y = s.measure([1.0, 0.0])[0];
            let want = 1.0 - (-2.0 * std::f64::consts::PI * fc * dt * n as f64).exp();
            assert!((y - want).abs() < 1e-12, "n {n}: {y} vs {want}");
        }
    }

    #[test]
    fn noise_has_its_sigma_and_is_reproducible() {
        let run = || {
            let mut s = ZmpSensor::new(&sensing(None, 0, 2.0), 1e-3, [0.0; 2]);
            (0..20000)
                .map(|_| s.measure([0.0; 2])[1])
                .collect::<Vec<_>>()
        };
        let (a, b) = (run(), run());
        assert_eq!(a, b);
        let mean = a.iter().sum::<f64>() / a.len() as f64;
        let sd = (a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / a.len() as f64).sqrt();
        assert!(mean.abs() < 5e-5 && (sd - 2e-3).abs() < 5e-5, "{mean} {sd}");
    }
}
