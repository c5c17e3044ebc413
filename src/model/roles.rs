//! The joints and links the core needs by what they do (issue 23): [`Roles`], one value per
//! [`super::Model`]. The algorithms, the simulation, the walk and the boundary look joints up
//! here instead of naming the paper's joint numbers; the paper body's roles are written out once,
//! in its builder ([`super::paper_roles`]), an imported robot's come from its joint-role map
//! (`crate::robot::reroot`).

use super::JointMask;
use crate::error::{Error, Result};

/// One leg's main chain, by joint index (0-based). For the support leg (the reversed chain from
/// the ground up) the angles are minus the anatomical ones; the roles carry no signs (the core
/// uses them as IK unknowns and as joint sets, which do not need them).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LegChain {
    /// Hip yaw (about z), if the leg has one.
    pub hip_yaw: Option<usize>,
    /// Hip roll (about x).
    pub hip_roll: usize,
    /// Hip pitch (about y); the origin of the link it moves is the hip's centre.
    pub hip_pitch: usize,
    /// Knee (pitch).
    pub knee: usize,
    /// Ankle pitch.
    pub ankle_pitch: usize,
    /// Ankle roll.
    pub ankle_roll: usize,
}

impl LegChain {
    /// The five main joints (hip roll, hip pitch, knee, ankle pitch, ankle roll) in increasing
    /// index (tree order): the unknowns of the walk's leg IK (`walk::replan_legs`, `capture_step`'s
    /// landing). No allocation.
    pub fn main(&self) -> [usize; 5] {
        let mut j = [
            self.hip_roll,
            self.hip_pitch,
            self.knee,
            self.ankle_pitch,
            self.ankle_roll,
        ];
        j.sort_unstable();
        j
    }

    fn indices(&self) -> impl Iterator<Item = usize> {
        self.hip_yaw.into_iter().chain(self.main())
    }
}

/// The roles of a model's joints and links, by index (0-based), that the core needs.
///
/// Filled for the paper body in full ([`super::paper_roles`] and [`super::build_humanoid`]). For
/// an imported robot re-rooted at a sole (`crate::robot::reroot`): the ground joints and the held
/// set always, the legs, the support hip and the compensators where a joint-role map is given,
/// the trunk from the map's roles; **not yet** the mirror map ([`Roles::mirror_links`]: the
/// support exchange re-roots the built-in body by mirroring, and a map does not name the mirror
/// links). A tree that hangs from its root (an imported URDF before re-rooting) has no ground
/// joints and holds nothing. The code that needs a missing role returns
/// [`Error::MissingRole`] (never a panic).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Roles {
    /// The support foot's contact with the ground: roll (about x), pitch (y), yaw (z), a chain
    /// from the world in this order, unactuated. Roll and pitch are the pivots freed when the
    /// foot tips about an edge ([`super::Model::with_ground_pivot`]); the last one moves the
    /// link the support sole hangs from. `None` without ground joints.
    pub ground: Option<[usize; 3]>,
    /// The support foot's toe joints (between the ground joints' link and the foot body), held
    /// while the sole is flat; empty where the foot is one body.
    pub toes: Vec<usize>,
    /// The joints held while the support sole is flat: the ground joints and the toe joints.
    pub held: JointMask,
    /// The support leg's chain (reversed: from the foot up to the pelvis).
    pub support: Option<LegChain>,
    /// The swing leg's chain (from the pelvis down).
    pub swing: Option<LegChain>,
    /// The trunk's joints (lumbar and trunk, no arm), increasing: where a scenario's two
    /// compensating joints must lie.
    pub trunk: Vec<usize>,
    /// The default trunk compensators of the ZMP's x and y (the semi-inverse method's pitch and
    /// roll); a scenario's `gait.compensating` chooses the pair a run uses.
    pub compensators: Option<[usize; 2]>,
    /// For each link (by index), its mirror link about the body's sagittal plane (itself for a
    /// link on the plane); `None` for a fictitious link (massless, inside a multi-DOF joint),
    /// which has no counterpart. The support exchange's re-rooting (`walk::Reroot`) reads it.
    /// `None` when not known (an imported robot, for now).
    pub mirror: Option<Vec<Option<usize>>>,
    /// How far a link may be from its mirror image after the support exchange's re-rooting, m
    /// (and m/s for its velocity); `None`: 1e-6, the built-in body's exact symmetry. An imported
    /// robot is symmetric only as far as its URDF's numbers are (the G1's shoulders differ by
    /// 0.01 mm): its re-rooting sets 1 mm.
    pub mirror_tolerance_m: Option<f64>,
}

impl Roles {
    /// The ground-contact joints (roll, pitch, yaw).
    pub fn ground(&self) -> Result<[usize; 3]> {
        self.ground.ok_or(Error::MissingRole {
            role: "ground-contact joints",
            why: "the tree hangs from its root; re-root it at a sole (robot::reroot)",
        })
    }

    /// The support leg's chain.
    pub fn support_leg(&self) -> Result<&LegChain> {
        self.support.as_ref().ok_or(Error::MissingRole {
            role: "support leg chain",
            why: "an imported robot needs a joint-role map with [legs.right] and [legs.left]",
        })
    }

    /// The swing leg's chain.
    pub fn swing_leg(&self) -> Result<&LegChain> {
        self.swing.as_ref().ok_or(Error::MissingRole {
            role: "swing leg chain",
            why: "an imported robot needs a joint-role map with [legs.right] and [legs.left]",
        })
    }

    /// The link whose origin is the support hip's centre (the one the support hip pitch moves):
    /// the point the walk's re-plan carries along the CoM's path.
    pub fn support_hip(&self) -> Result<usize> {
        Ok(self.support_leg()?.hip_pitch)
    }

    /// The mirror map of the links (see [`Roles::mirror`]).
    pub fn mirror_links(&self) -> Result<&[Option<usize>]> {
        self.mirror.as_deref().ok_or(Error::MissingRole {
            role: "mirror map of the links",
            why: "the support exchange re-roots the body by mirroring, and an imported robot's \
                  map does not name the mirror links yet",
        })
    }

    /// Checks that every index is below `nv` (and the mirror map has one entry per link).
    pub(super) fn check(&self, nv: usize) -> Result<()> {
        let bad = |what: &str, i: usize| {
            Error::input(
                "model roles",
                format!("{what}: index {i} is beyond the model's {nv} joints"),
            )
        };
        let legs = [("support leg", &self.support), ("swing leg", &self.swing)];
        let ground = self.ground.into_iter().flatten();
        let groups = [
            ("ground", ground.collect::<Vec<_>>()),
            ("toes", self.toes.clone()),
            ("held", self.held.iter().collect()),
            ("trunk", self.trunk.clone()),
            (
                "compensators",
                self.compensators.into_iter().flatten().collect(),
            ),
        ];
        for (what, ix) in groups {
            if let Some(&i) = ix.iter().find(|&&i| i >= nv) {
                return Err(bad(what, i));
            }
        }
        for (what, leg) in legs {
            if let Some(i) = leg.iter().flat_map(LegChain::indices).find(|&i| i >= nv) {
                return Err(bad(what, i));
            }
        }
        if let Some(m) = &self.mirror {
            if m.len() != nv {
                return Err(Error::input(
                    "model roles",
                    format!("mirror map of {} links for {nv}", m.len()),
                ));
            }
            if let Some(i) = m.iter().flatten().find(|&&i| i >= nv) {
                return Err(bad("mirror map", *i));
            }
        }
        Ok(())
    }
}
