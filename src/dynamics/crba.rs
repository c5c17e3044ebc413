//! The composite-rigid-body algorithm (joint-space inertia matrix) and forward dynamics by
//! CRBA + Cholesky, the cross-check of ABA.

use super::{Data, forward_kinematics, rnea};
use crate::model::Model;
use crate::spatial::{Force, M3, Motion, V3};

/// Composite-rigid-body algorithm: the joint-space inertia matrix M(q) + diag(armature) into
/// `data.mass_matrix` (row-major, symmetric, both triangles filled). Computed in the world frame.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a [f64] {
    let n = model.nv();
    forward_kinematics(model, data, q);
    // Structural zeros (pairs that are not ancestor and descendant) are never written: they are
    // zero since `Data::new`, and nothing else writes `mass_matrix`.
    for i in 0..n {
        let o = &data.o_m_i[i];
        let w = o.r.col(model.axes[i].index());
        let lin = o.p.cross(w);
        data.sw[i] = Motion { lin, ang: w };
        data.crb[i] = if model.massless[i] {
            (0.0, V3::ZERO, M3::ZERO)
        } else {
            let inr = &model.links[i].inertia;
            let m = inr.mass_kg;
            let c = o.point(inr.com_m);
            (m, c * m, inertia_about_origin(&o.r, &inr.i_com, c, m))
        };
    }
    // One reverse pass: when i is reached, its composite inertia is complete (children come
    // after parents); form F_i = I_i^c S_i, fill row/column i, then hand I_i^c to the parent.
    for i in (0..n).rev() {
        let (m, h, io) = data.crb[i];
        let s = data.sw[i];
        let f = Force {
            f: s.lin * m - h.cross(s.ang),
            n: io.mul_v(s.ang) + h.cross(s.lin),
        };
        data.mass_matrix[i * n + i] = s.dot_force(&f) + model.armature_kgm2[i];
        // S_j · F_i over the ancestors j, from a flat precomputed list (no pointer chase).
        let row = i * n;
        for &jj in model.ancestors(i) {
            let jj = jj as usize;
            let x = data.sw[jj].dot_force(&f);
            data.mass_matrix[row + jj] = x;
            data.mass_matrix[jj * n + i] = x;
        }
        if let Some(p) = model.parents[i] {
            let e = &mut data.crb[p];
            e.0 += m;
            e.1 += h;
            e.2 = e.2.add(&io);
        }
    }
    &data.mass_matrix
}

/// `R I Rᵀ − m [c]×²`: a body's rotational inertia about the world origin, from its inertia
/// about its CoM in body axes (`i_com`), its orientation `r` and its world CoM `c`. Uses
/// `[c]×² = c cᵀ − |c|² 1` and, for a diagonal `i_com`, `R diag(d) Rᵀ = Σ d_k r_k r_kᵀ`.
#[inline(always)]
fn inertia_about_origin(r: &M3, i_com: &M3, c: V3, m: f64) -> M3 {
    let im = &i_com.m;
    let mut out = if im[0][1] == 0.0
        && im[0][2] == 0.0
        && im[1][2] == 0.0
        && im[1][0] == 0.0
        && im[2][0] == 0.0
        && im[2][1] == 0.0
    {
        let d = [im[0][0], im[1][1], im[2][2]];
        let mut o = [[0.0; 3]; 3];
        for (k, dk) in d.iter().enumerate() {
            let col = r.col(k).to_array();
            for a in 0..3 {
                let x = dk * col[a];
                for b in a..3 {
                    o[a][b] += x * col[b];
                }
            }
        }
        for a in 0..3 {
            for b in 0..a {
                o[a][b] = o[b][a];
            }
        }
        M3 { m: o }
    } else {
        r.mul(i_com).mul(&r.transpose())
    };
    // − m (c cᵀ − |c|² 1) = m |c|² 1 − m c cᵀ
    let ca = c.to_array();
    let c2 = c.dot(c);
    for a in 0..3 {
        for b in 0..3 {
            out.m[a][b] -= m * ca[a] * ca[b];
        }
        out.m[a][a] += m * c2;
    }
    out
}

/// Forward dynamics by CRBA and a dense Cholesky factorisation (nalgebra's; `M a = τ − h`): the same answer as
/// [`aba`](super::aba) with no held joints, by another route (a cross-check; ABA is faster). Into `data.qdd`.
pub fn forward_dynamics_crba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> &'a [f64] {
    let n = model.nv();
    for i in 0..n {
        data.qdd[i] = 0.0;
    }
    let zero_acc = std::mem::take(&mut data.qdd);
    rnea(model, data, q, qd, &zero_acc);
    data.qdd = zero_acc;
    for i in 0..n {
        data.qdd[i] = tau[i] - data.tau[i];
    }
    crba(model, data, q);
    // nalgebra's Cholesky on the workspace's own matrix (taken out and put back: no allocation).
    let mut m = std::mem::replace(&mut data.chol, nalgebra::DMatrix::zeros(0, 0));
    m.copy_from_slice(&data.mass_matrix); // symmetric: row- and column-major agree
    match m.cholesky() {
        Some(ch) => {
            ch.solve_mut(&mut nalgebra::DVectorViewMut::from_slice(&mut data.qdd, n));
            data.chol = ch.unpack();
        }
        None => {
            // Not positive definite (cannot happen for a physical tree): no answer.
            data.qdd.fill(f64::NAN);
            data.chol = nalgebra::DMatrix::zeros(n, n);
        }
    }
    &data.qdd
}
