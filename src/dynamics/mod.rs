//! Rigid-body algorithms over a [`Model`] and a reusable [`Data`] workspace (Featherstone, RBDA
//! 2008; Pinocchio's conventions): forward kinematics, RNEA, ABA with held joints, CRBA, centre of
//! mass, the ZMP from the ground reaction, and the support polygon.
//!
//! The base is the ground (fixed, world frame). Gravity enters as a base acceleration `−g`, so the
//! wrench that RNEA finds at the root is the ground reaction. Motions and forces of link `i` are
//! in link `i`'s frame; the root wrench is in the world frame about the world origin (on the
//! ground). No function here allocates, but [`impact`] (once per step).

use crate::model::Model;
use crate::spatial::{Force, M3, Motion, Se3, SymAbi, V3};

mod aba;
mod closed;
mod com;
mod crba;
mod fk;
mod impact;
mod kernels;
mod polygon;
mod rnea;
mod zmp;

pub use aba::aba;
pub use closed::{ClosedLoop, add_link_wrench_torques, forward_dynamics_closed};
pub use com::{center_of_mass, center_of_mass_velocity, com_velocity_from_data, energy};
pub use crba::{crba, forward_dynamics_crba};
pub use fk::{forward_kinematics, forward_kinematics_va, standing_height_m};
pub use impact::{
    Constraint, ImpactResult, constraint_jacobian, floating_mass_matrix, impact, impact_from,
    momentum, point_velocity,
};
pub use polygon::{MAX_POLY, Polygon, lowest_sole_z_m, support_polygon};
pub use rnea::rnea;
pub use zmp::{root_wrench_bodies, root_wrench_range, zmp, zmp_after_aba, zmp_from_wrench};

/// The joint sets ABA's held joints come in (any number of joints; see `model::joint_set`).
pub use crate::model::{JointMask, JointSet};

/// The reusable workspace of the algorithms: one per thread of work, allocated once.
#[derive(Clone, Debug)]
pub struct Data {
    /// Pose of link i in its parent's frame (filled by [`forward_kinematics_va`] only; the other
    /// algorithms work from the joint angles' sines and cosines).
    pub li_m_i: Vec<Se3>,
    /// Pose of link i in the world.
    pub o_m_i: Vec<Se3>,
    /// Spatial velocity of link i (link frame).
    pub v: Vec<Motion>,
    /// Spatial acceleration of link i (link frame), gravity included as base acceleration −g.
    pub a: Vec<Motion>,
    /// Net spatial force on link i, then the force transmitted by joint i (link frame).
    pub f: Vec<Force>,
    /// Joint torques from [`rnea`], N·m.
    pub tau: Vec<f64>,
    /// Joint accelerations from [`aba`], rad/s².
    pub qdd: Vec<f64>,
    /// Ground reaction wrench on the tree: world frame, about the world origin.
    pub root_wrench: Force,
    /// Joint-space inertia matrix from [`crba`], row-major n×n, armature included.
    pub mass_matrix: Vec<f64>,
    /// Centre of mass, m (world) from [`center_of_mass`].
    pub com: V3,
    /// Velocity of the centre of mass, m/s (world), from [`center_of_mass_velocity`].
    pub com_vel: V3,
    ia: Vec<SymAbi>,
    pa: Vec<Force>,
    /// ABA's per-joint `(U = Iᴬ S, 1/d, u)` for the forward pass.
    ud: Vec<(Force, f64, f64)>,
    crb: Vec<(f64, V3, M3)>,
    sw: Vec<Motion>,
    /// The links' rigid inertias as articulated ones (ABA's starting point).
    abi0: Vec<SymAbi>,
    sc: Vec<(f64, f64)>,
    chol: nalgebra::DMatrix<f64>,
    /// ABA's held joints whose ancestors are all held (at rest with the ground), for a tree of
    /// more than 64 joints.
    held_root: Vec<bool>,
}

impl Data {
    /// Allocates a workspace for `model`.
    pub fn new(model: &Model) -> Data {
        let n = model.nv();
        Data {
            li_m_i: vec![Se3::IDENTITY; n],
            o_m_i: vec![Se3::IDENTITY; n],
            v: vec![Motion::ZERO; n],
            a: vec![Motion::ZERO; n],
            f: vec![Force::ZERO; n],
            tau: vec![0.0; n],
            qdd: vec![0.0; n],
            root_wrench: Force::ZERO,
            mass_matrix: vec![0.0; n * n],
            com: V3::ZERO,
            com_vel: V3::ZERO,
            ia: vec![SymAbi::ZERO; n],
            pa: vec![Force::ZERO; n],
            ud: vec![(Force::ZERO, 0.0, 0.0); n],
            crb: vec![(0.0, V3::ZERO, M3::ZERO); n],
            sw: vec![Motion::ZERO; n],
            abi0: aba::link_inertias(model),
            sc: vec![(0.0, 1.0); n],
            chol: nalgebra::DMatrix::zeros(n, n),
            held_root: vec![false; n],
        }
    }
}
