//! Drives of the powered joints: how a control input u becomes a torque.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// How a joint's control input `u` becomes a torque (PAPER-NOTES "Actuators").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Actuator {
    /// No actuator: the joint is passive (τ = 0) unless held.
    None,
    /// `u` is the joint torque in N·m.
    Ideal,
    /// A DC motor behind a gearbox; `u` is the motor voltage in V. Inductance neglected:
    /// τ = N k_t (u − k_e N q̇)/R, plus the reflected rotor inertia N² J_r on the joint.
    DcMotor {
        /// Gear ratio N (motor turns per joint turn).
        gear_ratio: f64,
        /// Rotor inertia J_r, kg·m².
        rotor_inertia_kgm2: f64,
        /// Torque constant k_t, N·m/A.
        torque_constant_nm_per_a: f64,
        /// Back-EMF constant k_e, V·s/rad.
        back_emf_v_s_per_rad: f64,
        /// Winding resistance R, Ω.
        resistance_ohm: f64,
    },
}

impl Actuator {
    /// Reflected inertia added to the joint (armature), kg·m².
    pub fn armature_kgm2(&self) -> f64 {
        match *self {
            Actuator::DcMotor {
                gear_ratio,
                rotor_inertia_kgm2,
                ..
            } => gear_ratio * gear_ratio * rotor_inertia_kgm2,
            _ => 0.0,
        }
    }
    /// Viscous back-EMF damping, N·m·s/rad.
    pub fn damping_nms(&self) -> f64 {
        match *self {
            Actuator::DcMotor {
                gear_ratio,
                torque_constant_nm_per_a,
                back_emf_v_s_per_rad,
                resistance_ohm,
                ..
            } => {
                gear_ratio * gear_ratio * torque_constant_nm_per_a * back_emf_v_s_per_rad
                    / resistance_ohm
            }
            _ => 0.0,
        }
    }
    /// Torque per unit of control input (N·m per V for a motor, 1 for ideal, 0 for none).
    pub fn gain(&self) -> f64 {
        match *self {
            Actuator::None => 0.0,
            Actuator::Ideal => 1.0,
            Actuator::DcMotor {
                gear_ratio,
                torque_constant_nm_per_a,
                resistance_ohm,
                ..
            } => gear_ratio * torque_constant_nm_per_a / resistance_ohm,
        }
    }
    /// Checks that the parameters are positive and finite.
    pub fn validate(&self, what: &str) -> Result<()> {
        if let Actuator::DcMotor {
            gear_ratio,
            rotor_inertia_kgm2,
            torque_constant_nm_per_a,
            back_emf_v_s_per_rad,
            resistance_ohm,
        } = *self
        {
            for (name, v) in [
                ("gear_ratio", gear_ratio),
                ("rotor_inertia_kgm2", rotor_inertia_kgm2),
                ("torque_constant_nm_per_a", torque_constant_nm_per_a),
                ("back_emf_v_s_per_rad", back_emf_v_s_per_rad),
                ("resistance_ohm", resistance_ohm),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(Error::input(
                        format!("{what}.{name}"),
                        format!("expected a positive number, got {v}"),
                    ));
                }
            }
        }
        Ok(())
    }
}
