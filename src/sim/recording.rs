//! Every sample of a run, and its CSV.

use super::*;

/// Every sample of a run.
#[derive(Clone, Debug)]
pub struct Recording {
    /// Sample time, s.
    pub dt: f64,
    /// Samples of the planned half-step (the recording has at most `samples + 1`).
    pub samples: usize,
    /// Time of each sample, s.
    pub t: Vec<f64>,
    /// Joint angles, rad (`len × 54`).
    pub q: Vec<f64>,
    /// Joint velocities, rad/s.
    pub v: Vec<f64>,
    /// Reference joint angles, rad.
    pub q_ref: Vec<f64>,
    /// Reference control, per joint.
    pub u_ref: Vec<f64>,
    /// ZMP correction Δu_ZMP per joint (twins included).
    pub du_zmp: Vec<f64>,
    /// Local correction Δu_local per joint (twins included).
    pub du_local: Vec<f64>,
    /// Scheduled gains and k_fuzzy (`len × gain_names.len()`).
    pub gains: Vec<f64>,
    /// Names of the gains.
    pub gain_names: Vec<String>,
    /// True ZMP (the ground reaction's), m.
    pub zmp: Vec<[f64; 2]>,
    /// The ZMP the regulators read at this sample (the sensor model's output), m.
    pub zmp_sensed: Vec<[f64; 2]>,
    /// ZMP reference, m.
    pub zmp_ref: Vec<[f64; 2]>,
    /// Centre of mass, m.
    pub com: Vec<V3>,
    /// Velocity of the centre of mass, m/s.
    pub com_vel: Vec<V3>,
    /// Capture point ξ = c + ċ/ω (x, y), m.
    pub capture_point: Vec<[f64; 2]>,
    /// The reference's capture point ξ_ref, m.
    pub capture_point_ref: Vec<[f64; 2]>,
    /// ω of the capture point, 1/s (the reference's).
    pub omega: f64,
    /// The region the step reaches (support sole ∪ planned landing sole, hull).
    pub reach_region: Polygon,
    /// Support polygon.
    pub support: Vec<Polygon>,
    /// Balance state.
    pub balance: Vec<Balance>,
    /// The balance state when the run stopped or reached its last sample: a divergence or a fall
    /// found while integrating past the last recorded sample is only here.
    pub end: Balance,
    /// Where the ground joints were moved while the foot tipped (`None` while it is flat): the
    /// joint angles of such a sample are relative to that pivot (see [`model_for_sample`]).
    pub pivot_m: Vec<Option<[f64; 3]>>,
}

impl Default for Recording {
    fn default() -> Self {
        Recording {
            dt: 0.0,
            samples: 0,
            t: Vec::new(),
            q: Vec::new(),
            v: Vec::new(),
            q_ref: Vec::new(),
            u_ref: Vec::new(),
            du_zmp: Vec::new(),
            du_local: Vec::new(),
            gains: Vec::new(),
            gain_names: Vec::new(),
            zmp: Vec::new(),
            zmp_sensed: Vec::new(),
            zmp_ref: Vec::new(),
            com: Vec::new(),
            com_vel: Vec::new(),
            capture_point: Vec::new(),
            capture_point_ref: Vec::new(),
            omega: 0.0,
            reach_region: Polygon::default(),
            support: Vec::new(),
            balance: Vec::new(),
            end: Balance::Kept,
            pivot_m: Vec::new(),
        }
    }
}

impl Recording {
    /// The samples `range` (clamped to the recording) as CSV: a `#` line naming the halfstep
    /// version and the scenario (name, hash), a header, then per sample time, ZMP (actual,
    /// reference), CoM, ZMP margin to the support polygon's edge, balance state, the sensed ZMP,
    /// the capture point (actual, reference) and its margin to the reachable region, per joint
    /// (01–54) q, q_ref (rad), u_ref, Δu_ZMP, Δu_local, then the scheduled gains (empty when
    /// not defined). SI units.
    pub fn to_csv(&self, sc: &Scenario, range: std::ops::Range<usize>) -> String {
        let rec = self;
        let range = range.start.min(rec.len())..range.end.min(rec.len());
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# halfstep {} recording, scenario {} hash {}",
            env!("CARGO_PKG_VERSION"),
            sc.name,
            sc.hash()
        );
        let mut head = String::from(
            "t_s,zmp_x_m,zmp_y_m,zmp_ref_x_m,zmp_ref_y_m,com_x_m,com_y_m,com_z_m,zmp_margin_m,balance,\
             zmp_sensed_x_m,zmp_sensed_y_m,capture_x_m,capture_y_m,capture_ref_x_m,capture_ref_y_m,\
             capture_margin_m",
        );
        for j in 1..=NJ {
            let _ = write!(
                head,
                ",q{j:02}_rad,q_ref{j:02}_rad,u_ref{j:02},du_zmp{j:02},du_local{j:02}"
            );
        }
        for g in &rec.gain_names {
            let _ = write!(head, ",{g}");
        }
        let _ = writeln!(s, "{head}");
        let ng = rec.gain_names.len();
        for i in range {
            let (z, r, c) = (rec.zmp[i], rec.zmp_ref[i], rec.com[i]);
            let bal = match rec.balance[i] {
                Balance::Kept => "kept",
                Balance::Tipping { .. } => "tipping",
                Balance::Fallen { .. } => "fallen",
                Balance::Diverged { .. } => "diverged",
            };
            let _ = write!(
                s,
                "{:.6},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{bal}",
                rec.t[i],
                z[0],
                z[1],
                r[0],
                r[1],
                c.x,
                c.y,
                c.z,
                rec.support[i].signed_distance(z)
            );
            let (zs, xi, xr) = (
                rec.zmp_sensed[i],
                rec.capture_point[i],
                rec.capture_point_ref[i],
            );
            let _ = write!(
                s,
                ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                zs[0],
                zs[1],
                xi[0],
                xi[1],
                xr[0],
                xr[1],
                rec.reach_region.signed_distance(xi)
            );
            for j in 0..NJ {
                let k = i * NJ + j;
                let _ = write!(
                    s,
                    ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                    rec.q[k], rec.q_ref[k], rec.u_ref[k], rec.du_zmp[k], rec.du_local[k]
                );
            }
            for g in 0..ng {
                let x = rec.gains[i * ng + g];
                if x.is_nan() {
                    s.push(',');
                } else {
                    let _ = write!(s, ",{x:.9e}");
                }
            }
            s.push('\n');
        }
        s
    }

    /// Number of recorded samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// True when nothing is recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// Row `i` of a per-joint array.
    pub fn row(x: &[f64], i: usize) -> &[f64] {
        &x[i * NJ..(i + 1) * NJ]
    }
    pub(super) fn truncate(&mut self, n: usize) {
        let g = self.gain_names.len();
        self.t.truncate(n);
        for x in [
            &mut self.q,
            &mut self.v,
            &mut self.q_ref,
            &mut self.u_ref,
            &mut self.du_zmp,
            &mut self.du_local,
        ] {
            x.truncate(n * NJ);
        }
        self.gains.truncate(n * g);
        self.zmp.truncate(n);
        self.zmp_sensed.truncate(n);
        self.zmp_ref.truncate(n);
        self.com.truncate(n);
        self.com_vel.truncate(n);
        self.capture_point.truncate(n);
        self.capture_point_ref.truncate(n);
        self.support.truncate(n);
        self.balance.truncate(n);
        self.pivot_m.truncate(n);
    }
}
