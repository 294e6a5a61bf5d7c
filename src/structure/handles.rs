//! Typed indices into the sets of a [`Structure`](super::Structure).
//!
//! Handles are plain indices in insertion (file) order, so iteration is deterministic.

macro_rules! handle {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $name(pub usize);

        impl $name {
            /// The index of the item in its set (insertion order).
            pub fn index(self) -> usize {
                self.0
            }
        }
    };
}

handle!(
    /// A node (fitting / pin-joint point) of a structure.
    NodeId
);
handle!(
    /// An axial member (strut) of a structure.
    MemberId
);
handle!(
    /// A tension-only cable of a structure.
    CableId
);
handle!(
    /// A friction joint of a structure.
    FrictionJointId
);
handle!(
    /// A support (fixed DOFs and/or springs to ground) of a structure.
    SupportId
);
