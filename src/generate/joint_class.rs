//! Candidate friction joints by member class: every end of every longeron and/or batten
//! made an axial slider, with the friction limits scattered log-normally from a seed.
//!
//! The drawn limits are written into the URDF as each joint's own values, so the file
//! alone reproduces a run; the scatter and the seed are stated in a comment. Draw `i` of
//! joint `name` is the `i`-th normal of the SHA-256 stream keyed by the seed and the
//! joint's name (the sweeps' variates), so adding or removing a class leaves the other
//! joints' draws unchanged.

use crate::sweep::variates::Variates;

use super::box_truss::{BoxTrussParams, FrictionJointSpec};
use super::layout::FrictionLimits;
use super::GenerateError;

/// Which members get a friction joint at each of their ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointClass {
    /// None (only the joints given one by one).
    None,
    /// Every longeron end.
    Longerons,
    /// Every batten end (frame diagonals excluded).
    Battens,
    /// Every longeron and batten end.
    All,
}

impl JointClass {
    /// Parse `none`, `longerons`, `battens` or `all`.
    pub fn parse(s: &str) -> Result<Self, GenerateError> {
        match s {
            "none" => Ok(Self::None),
            "longerons" => Ok(Self::Longerons),
            "battens" => Ok(Self::Battens),
            "all" => Ok(Self::All),
            other => Err(GenerateError::BadSpec {
                spec: other.to_string(),
                message: "use longerons, battens, all or none".into(),
            }),
        }
    }

    fn keyword(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Longerons => "longerons",
            Self::Battens => "battens",
            Self::All => "all",
        }
    }

    fn includes(self, member: &str) -> bool {
        let longeron = member.starts_with("longeron_");
        let batten = member.starts_with("batten_");
        match self {
            Self::None => false,
            Self::Longerons => longeron,
            Self::Battens => batten,
            Self::All => longeron || batten,
        }
    }
}

/// Joints of a class: their limits (before scatter), tangential stiffness and scatter.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassJoints {
    /// Which members.
    pub class: JointClass,
    /// Friction limits of every class joint before scatter.
    pub limits: FrictionLimits,
    /// Tangential stiffness, N/m (None: rigid anchors).
    pub tangential_stiffness: Option<f64>,
    /// Standard deviation of the logarithm of Fs (or of mu_s and mu_k together), >= 0.
    pub scatter: f64,
    /// Seed of the draws.
    pub seed: u64,
}

/// Upper bound of the scatter (a log-normal sigma of 2 spans a factor e^4 each way).
const MAX_SCATTER: f64 = 2.0;

impl ClassJoints {
    /// Check the scatter.
    fn check(&self) -> Result<(), GenerateError> {
        if self.scatter.is_finite() && (0.0..=MAX_SCATTER).contains(&self.scatter) {
            Ok(())
        } else {
            Err(GenerateError::OutOfRange {
                parameter: "friction-scatter".into(),
                value: self.scatter,
                range: "[0, 2]",
            })
        }
    }

    /// The limits of joint `name` with its log-normal factor drawn.
    fn drawn(&self, name: &str) -> FrictionLimits {
        if self.scatter == 0.0 {
            return self.limits;
        }
        let z = Variates::new(self.seed, "generate/friction_scatter", name).normal();
        let f = (self.scatter * z).exp();
        match self.limits {
            FrictionLimits::Forces { fs, fk } => FrictionLimits::Forces { fs: fs * f, fk },
            FrictionLimits::Coefficients {
                mu_static,
                mu_kinetic,
                normal_load,
                interfaces,
            } => FrictionLimits::Coefficients {
                mu_static: mu_static * f,
                mu_kinetic: mu_kinetic * f,
                normal_load,
                interfaces,
            },
        }
    }

    /// Add a joint at both ends of every member of the class to `p` (in member order, end
    /// a before end b), except at ends that already carry one of `p`'s joints. Joint
    /// names are `{member}_a` / `{member}_b`. Returns the note to write into the file.
    pub fn add_to(&self, p: &mut BoxTrussParams) -> Result<Option<String>, GenerateError> {
        self.check()?;
        if self.class == JointClass::None {
            return Ok(None);
        }
        let members = member_names(p)
            .into_iter()
            .filter(|m| self.class.includes(m));
        let mut added = 0usize;
        for member in members {
            for end_b in [false, true] {
                let taken = p
                    .friction_joints
                    .iter()
                    .any(|j| j.member == member && j.end_b == end_b);
                if taken {
                    continue;
                }
                let name = format!("{member}_{}", if end_b { "b" } else { "a" });
                p.friction_joints.push(FrictionJointSpec {
                    limits: self.drawn(&name),
                    name,
                    member: member.clone(),
                    end_b,
                    axis: None,
                    tangential_stiffness: self.tangential_stiffness,
                    seat: None,
                });
                added += 1;
            }
        }
        let (fs, fk) = self.limits.forces();
        Ok(Some(format!(
            "Friction joints ({}): {added} axial sliders, one at each end of every such member, median Fs {} N, fk {}{}; the drawn values are each joint's own attributes below.",
            self.class.keyword(),
            super::layout::fmt_num(fs),
            super::layout::fmt_num(fk / fs),
            if self.scatter > 0.0 {
                format!(
                    ", log-normal scatter sigma {} on {} (seed {})",
                    self.scatter,
                    match self.limits {
                        FrictionLimits::Forces { .. } => "Fs",
                        FrictionLimits::Coefficients { .. } => "mu_s and mu_k",
                    },
                    self.seed
                )
            } else {
                String::new()
            }
        )))
    }
}

/// The longeron and batten names of a box truss, in the generator's member order.
fn member_names(p: &BoxTrussParams) -> Vec<String> {
    let mut names = Vec::new();
    for f in 0..=p.bays {
        names.extend((0..4).map(|s| format!("batten_f{f}_s{s}")));
    }
    for b in 0..p.bays {
        names.extend((0..4).map(|c| format!("longeron_b{b}_c{c}")));
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    fn class(scatter: f64) -> ClassJoints {
        ClassJoints {
            class: JointClass::Longerons,
            limits: FrictionLimits::Forces { fs: 100.0, fk: 0.9 },
            tangential_stiffness: None,
            scatter,
            seed: 7,
        }
    }

    #[test]
    fn every_longeron_end_gets_a_joint_with_its_own_draw() {
        let mut p = BoxTrussParams::new("t");
        p.bays = 3;
        class(0.2).add_to(&mut p).unwrap();
        assert_eq!(p.friction_joints.len(), 24);
        let fs: Vec<f64> = p
            .friction_joints
            .iter()
            .map(|j| j.limits.forces().0)
            .collect();
        // Scattered: not all equal, all positive, the log spread near 0.2.
        let logs: Vec<f64> = fs.iter().map(|f| (f / 100.0).ln()).collect();
        let mean = logs.iter().sum::<f64>() / logs.len() as f64;
        let sd = (logs.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / 23.0).sqrt();
        assert!(sd > 0.1 && sd < 0.35, "log sd {sd}");
        // Reproducible and keyed by name: the same seed gives the same values, another
        // seed others.
        let mut q = BoxTrussParams::new("t");
        q.bays = 3;
        class(0.2).add_to(&mut q).unwrap();
        assert_eq!(p.friction_joints, q.friction_joints);
        let mut other = class(0.2);
        other.seed = 8;
        let mut r = BoxTrussParams::new("t");
        r.bays = 3;
        other.add_to(&mut r).unwrap();
        assert_ne!(p.friction_joints, r.friction_joints);
    }

    #[test]
    fn an_end_with_a_given_joint_keeps_it_and_bad_scatter_is_rejected() {
        let mut p = BoxTrussParams::new("t");
        p.bays = 1;
        p.friction_joints
            .push(FrictionJointSpec::parse("member=longeron_b0_c0,end=a,fs=5,fk=0.5").unwrap());
        class(0.0).add_to(&mut p).unwrap();
        assert_eq!(p.friction_joints.len(), 8);
        assert_eq!(p.friction_joints[0].limits.forces().0, 5.0);
        assert!(p.friction_joints[1..]
            .iter()
            .all(|j| j.limits.forces().0 == 100.0));
        let mut bad = class(-0.1);
        assert!(bad.add_to(&mut p).is_err());
        bad.scatter = f64::NAN;
        assert!(bad.add_to(&mut p).is_err());
    }
}
