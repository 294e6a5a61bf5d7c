//! The standard URDF data the truss uses, read from the roxmltree document with their
//! positions: a joint's type, origin and axis, a link's inertial mass. The rules follow
//! URDF (urdfdom) and urdf-rs: a missing `<origin>` is the identity, a missing `<axis>`
//! is `1 0 0`, `quat_xyzw` gives the rotation from URDF 1.1 on (ignored before), a
//! `<inertial>` has a `<mass value>`. Everything else of the standard part is checked by
//! urdf-rs (see `urdf_check.rs`).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use roxmltree::Node as XNode;
use urdf_rs::JointType;

use super::source::{Source, R};
use super::LoadErrorKind;

/// The URDF version of `<robot version="major.minor">` (1.0 when absent or malformed).
pub(super) fn version(robot: XNode<'_, '_>) -> (u32, u32) {
    robot
        .attribute("version")
        .and_then(|v| {
            let (major, minor) = v.trim().split_once('.')?;
            Some((major.parse().ok()?, minor.parse().ok()?))
        })
        .unwrap_or((1, 0))
}

const JOINT_TYPES: &[(&str, JointType)] = &[
    ("revolute", JointType::Revolute),
    ("continuous", JointType::Continuous),
    ("prismatic", JointType::Prismatic),
    ("fixed", JointType::Fixed),
    ("floating", JointType::Floating),
    ("planar", JointType::Planar),
    ("spherical", JointType::Spherical),
];

/// `<joint type>`.
pub(super) fn joint_type(src: &Source<'_, '_>, j: XNode<'_, '_>) -> R<JointType> {
    let t = src.req_str(j, "type")?;
    JOINT_TYPES
        .iter()
        .find(|(name, _)| *name == t)
        .map(|(_, kind)| kind.clone())
        .ok_or_else(|| {
            src.invalid(
                j,
                "type",
                "one of revolute, continuous, prismatic, fixed, floating, planar, spherical",
            )
        })
}

/// The standard children `<names[k]>` of `parent`, in one pass over its children (a
/// repeated one is an error).
pub(super) fn children<'a, 'i, const N: usize>(
    src: &Source<'_, '_>,
    parent: XNode<'a, 'i>,
    names: [&str; N],
) -> R<[Option<XNode<'a, 'i>>; N]> {
    let mut found = [None; N];
    for c in parent.children() {
        if !c.is_element() || c.tag_name().namespace().is_some() {
            continue;
        }
        let Some(k) = names.iter().position(|n| *n == c.tag_name().name()) else {
            continue;
        };
        if found[k].is_some() {
            return Err(src.node_err(
                c,
                LoadErrorKind::Urdf(format!(
                    "<{}> repeated in <{}>",
                    names[k],
                    parent.tag_name().name()
                )),
            ));
        }
        found[k] = Some(c);
    }
    Ok(found)
}

/// The one child `<name>` of `parent`, if any (a repeated one is an error).
pub(super) fn single_child<'a, 'i>(
    src: &Source<'_, '_>,
    parent: XNode<'a, 'i>,
    name: &str,
) -> R<Option<XNode<'a, 'i>>> {
    Ok(children(src, parent, [name])?[0])
}

const THREE: &str = "three finite numbers";

/// A joint's `<origin xyz rpy | quat_xyzw>` (identity when absent).
pub(super) fn origin(
    src: &Source<'_, '_>,
    o: Option<XNode<'_, '_>>,
    version: (u32, u32),
) -> R<Isometry3<f64>> {
    let Some(o) = o else {
        return Ok(Isometry3::identity());
    };
    let xyz = src.opt_array::<3>(o, "xyz", THREE)?.unwrap_or_default();
    let quat = if version >= (1, 1) {
        src.opt_array::<4>(o, "quat_xyzw", "four finite numbers")?
    } else {
        None
    };
    let rpy = match (quat, src.opt_array::<3>(o, "rpy", THREE)?) {
        (Some(_), Some(_)) => return Err(src.conflict(o, "give `rpy` or `quat_xyzw`, not both")),
        (Some(q), None) => quaternion_to_rpy(q),
        (None, rpy) => rpy.unwrap_or_default(),
    };
    let t = Translation3::new(xyz[0], xyz[1], xyz[2]);
    let r = UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    Ok(Isometry3::from_parts(t, r))
}

/// Roll, pitch, yaw of a quaternion (x, y, z, w), as urdfdom's `Rotation::getRPY` (and
/// urdf-rs) compute them.
fn quaternion_to_rpy([x, y, z, w]: [f64; 4]) -> [f64; 3] {
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    let [x, y, z, w] = if norm > 0.0 {
        [x / norm, y / norm, z / norm, w / norm]
    } else {
        [0.0, 0.0, 0.0, 1.0]
    };
    let sin_pitch = -2.0 * (x * z - w * y);
    if sin_pitch <= -0.99999 {
        [0.0, -std::f64::consts::FRAC_PI_2, 2.0 * x.atan2(-y)]
    } else if sin_pitch >= 0.99999 {
        [0.0, std::f64::consts::FRAC_PI_2, 2.0 * (-x).atan2(y)]
    } else {
        let (sqx, sqy, sqz, sqw) = (x * x, y * y, z * z, w * w);
        [
            (2.0 * (y * z + w * x)).atan2(sqw - sqx - sqy + sqz),
            sin_pitch.asin(),
            (2.0 * (x * y + w * z)).atan2(sqw + sqx - sqy - sqz),
        ]
    }
}

/// A joint's `<axis xyz>`, in the joint frame (`1 0 0` when absent).
pub(super) fn axis(src: &Source<'_, '_>, a: Option<XNode<'_, '_>>) -> R<Vector3<f64>> {
    match a {
        None => Ok(Vector3::x()),
        Some(a) => {
            let v = src.opt_array::<3>(a, "xyz", THREE)?;
            v.map(Vector3::from).ok_or_else(|| src.missing(a, "xyz"))
        }
    }
}

/// `<inertial><mass value>` of a link (0 without `<inertial>`) and the `<mass>` element.
pub(super) fn inertial_mass<'a, 'i>(
    src: &Source<'_, '_>,
    link: XNode<'a, 'i>,
) -> R<(f64, Option<XNode<'a, 'i>>)> {
    let Some(inertial) = single_child(src, link, "inertial")? else {
        return Ok((0.0, None));
    };
    let mass = single_child(src, inertial, "mass")?.ok_or_else(|| {
        src.node_err(
            inertial,
            LoadErrorKind::Urdf("<inertial> has no <mass value>".into()),
        )
    })?;
    Ok((src.req_f64(mass, "value")?, Some(mass)))
}
