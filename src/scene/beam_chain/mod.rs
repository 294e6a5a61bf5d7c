//! A segmented frame member as a chain of rigid bodies in rapier: the study of issue 12's
//! frame members (see `docs/frames.md`).
//!
//! * [`BeamChainSpec`] / [`BeamChain`]: the layout (bodies with the section's mass and
//!   rotary inertia, joints whose axes are springs of the section's axial, torsion and
//!   bending stiffness, rest values from the thermal state), immutable.
//! * [`BeamChain::linear`] / [`BeamChain::linear_modes`]: its small-motion linearisation
//!   (what both rapier forms integrate), to separate the chain's discretisation error from
//!   the solver's.
//! * [`BeamChainWorld`]: the rapier scene, either form (impulse joints with `ForceBased`
//!   motors, or a multibody with implicit joint springs), stepped with
//!   [`BeamChainWorld::step`].

mod layout;
mod linear;
mod ringdown;
mod world;

pub use layout::{
    AxisSpring, BeamChain, BeamChainSpec, ChainBody, ChainEnd, ChainJoint, ChainLayout,
    CLAMP_TRIBUTARY,
};
pub use linear::{ChainLinear, ChainMode, ChainModeKind, LOCK_FACTOR};
pub use ringdown::{pick_modes, ringdown, select_modes, RingdownMode};
pub use world::BeamChainWorld;
pub(crate) use world::{AXES, BITS};
