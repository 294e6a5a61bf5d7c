//! The handle and set pattern of the scene's element sets (as rapier's sets, without
//! generations: elements are never removed, so a handle is the insertion index).

/// Defines a handle type and a set of `$item`s in insertion order with the accessors every
/// set has (`new`, `get`, `len`, `is_empty`, `iter`, and the crate's `push` and
/// `as_mut_slice`); each set adds its own `insert`.
macro_rules! element_set {
    (
        $(#[$handle_doc:meta])* handle $handle:ident;
        $(#[$set_doc:meta])* set $set:ident of $item:ty;
    ) => {
        $(#[$handle_doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $handle(pub(crate) usize);

        impl $handle {
            /// The element's index in insertion order.
            pub fn index(self) -> usize {
                self.0
            }
        }

        $(#[$set_doc])*
        #[derive(Clone, Debug, Default)]
        pub struct $set {
            items: Vec<$item>,
        }

        impl $set {
            /// An empty set.
            pub fn new() -> Self {
                Self::default()
            }

            /// The element behind `handle`.
            pub fn get(&self, handle: $handle) -> Option<&$item> {
                self.items.get(handle.0)
            }

            /// Number of elements.
            pub fn len(&self) -> usize {
                self.items.len()
            }

            /// `true` without elements.
            pub fn is_empty(&self) -> bool {
                self.items.is_empty()
            }

            /// Iterate in insertion order.
            pub fn iter(&self) -> impl Iterator<Item = ($handle, &$item)> {
                self.items
                    .iter()
                    .enumerate()
                    .map(|(i, m)| ($handle(i), m))
            }

            /// Append an element; its handle.
            fn push(&mut self, item: $item) -> $handle {
                self.items.push(item);
                $handle(self.items.len() - 1)
            }

            pub(crate) fn as_mut_slice(&mut self) -> &mut [$item] {
                &mut self.items
            }
        }
    };
}

pub(crate) use element_set;
