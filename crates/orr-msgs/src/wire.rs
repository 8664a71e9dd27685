//! What makes a type a wire type, in one place: the macros that define the payloads, the layout
//! they derive from the definitions, the compile-time proof that no type has padding, and the
//! byte views ([`bytes_of`], [`from_bytes`]) that this proof makes safe.

/// A field's type as the layout describes it: the element type's name and, for an array, the
/// number of elements.
///
/// # Safety
/// Only for plain data without padding whose every bit pattern is a valid value (integers,
/// floats, arrays of them, and the wire structs made of them).
pub unsafe trait WireField: Copy {
    /// The element type: `i64`, `u8`, `f64`, `Object`, ...
    const ELEMENT: &'static str;
    /// `Some(n)` for an array of `n` elements, `None` for a single value.
    const LEN: Option<usize> = None;
}

macro_rules! wire_field_scalars {
    ($($t:ty),*) => {$(
        // SAFETY: a primitive number: no padding, every bit pattern valid.
        unsafe impl WireField for $t {
            const ELEMENT: &'static str = stringify!($t);
        }
    )*};
}
wire_field_scalars!(u8, u32, u64, i64, f32, f64);

// SAFETY: an array of plain data is plain data; arrays have no padding between elements.
unsafe impl<T: WireField, const N: usize> WireField for [T; N] {
    const ELEMENT: &'static str = T::ELEMENT;
    const LEN: Option<usize> = Some(N);
}

/// The plain-data wire types whose bytes can be recorded and read back.
///
/// # Safety
/// Only for `repr(C)` types without padding whose every bit pattern is valid; `wire_struct!`
/// implements it after proving both at compile time.
pub unsafe trait WireBytes: Copy {}

/// The bytes of a wire message, e.g. for recording.
pub fn bytes_of<T: WireBytes>(value: &T) -> &[u8] {
    // SAFETY: `WireBytes` types have no implicit padding (`wire_struct!` asserts that every byte
    // belongs to a field), so every byte is initialised.
    unsafe { core::slice::from_raw_parts((value as *const T).cast::<u8>(), size_of::<T>()) }
}

/// A wire message from its bytes, if the length is right.
#[must_use]
pub fn from_bytes<T: WireBytes>(bytes: &[u8]) -> Option<T> {
    if bytes.len() != size_of::<T>() {
        return None;
    }
    // SAFETY: the length matches and every bit pattern is a valid value of these plain-data types
    // (integers, floats and byte arrays only); `read_unaligned` copes with any alignment.
    Some(unsafe { core::ptr::read_unaligned(bytes.as_ptr().cast::<T>()) })
}

/// Defines a wire struct (the module must import [`ZeroCopySend`](iceoryx2::prelude::ZeroCopySend), whose
/// derive names it unqualified) and derives everything the contract needs from that one definition:
/// `#[repr(C)]`, [`ZeroCopySend`](iceoryx2::prelude::ZeroCopySend) with the iceoryx2 type name,
/// `TYPE_NAME`, its [`TypeLayout`](crate::TypeLayout) (`LAYOUT`, the docs included), a
/// compile-time proof that the fields cover every byte (no implicit padding), and [`WireBytes`].
/// Every field must be [`WireField`] (plain data), which the layout's type descriptions need.
macro_rules! wire_struct {
    (
        $(#[doc = $doc:literal])*
        #[derive($($derive:path),* $(,)?)]
        #[type_name($type_name:literal)]
        pub struct $name:ident {
            $(
                $(#[doc = $field_doc:literal])*
                pub $field:ident: $field_ty:ty
            ),* $(,)?
        }
    ) => {
        $(#[doc = $doc])*
        #[repr(C)]
        #[derive($($derive,)* ZeroCopySend)]
        #[type_name($type_name)]
        pub struct $name {
            $(
                $(#[doc = $field_doc])*
                pub $field: $field_ty,
            )*
        }

        impl $name {
            /// The iceoryx2 type name; the same string as the `#[type_name]` of the derive.
            pub const TYPE_NAME: &'static str = $type_name;

            /// The memory layout, derived from the definition.
            pub const LAYOUT: $crate::TypeLayout = $crate::TypeLayout {
                name: stringify!($name),
                type_name: $type_name,
                doc: concat!($($doc, "\n"),*),
                size: size_of::<$name>(),
                align: align_of::<$name>(),
                fields: &[$(
                    $crate::FieldLayout {
                        name: stringify!($field),
                        element: <$field_ty as $crate::wire::WireField>::ELEMENT,
                        len: <$field_ty as $crate::wire::WireField>::LEN,
                        doc: concat!($($field_doc, "\n"),*),
                        offset: core::mem::offset_of!($name, $field),
                        size: size_of::<$field_ty>(),
                    },
                )*],
            };
        }

        // No implicit padding: the fields' sizes add up to the size of the type (repr(C) fields
        // do not overlap, so they then cover every byte exactly once).
        const _: () = assert!(0 $(+ size_of::<$field_ty>())* == size_of::<$name>());

        // SAFETY: repr(C), no padding (asserted above), and every field is `WireField`, plain
        // data whose every bit pattern is valid.
        unsafe impl $crate::wire::WireBytes for $name {}
        // SAFETY: as above.
        unsafe impl $crate::wire::WireField for $name {
            const ELEMENT: &'static str = stringify!($name);
        }
    };
}

/// Defines a `u8` enum of the wire whose every value has one name, with `ALL`,
/// `name`, `doc`, `from_u8`, `from_name` and `Display`: the names are written only here.
macro_rules! wire_enum {
    (
        $(#[doc = $doc:literal])*
        pub enum $name:ident {
            $(
                $(#[doc = $variant_doc:literal])*
                $variant:ident = $value:literal => $wire_name:literal
            ),* $(,)?
        }
    ) => {
        $(#[doc = $doc])*
        #[repr(u8)]
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum $name {
            $(
                $(#[doc = $variant_doc])*
                $variant = $value,
            )*
        }

        impl $name {
            /// All values, in the order of their values.
            pub const ALL: [Self; [$($value),*].len()] = [$(Self::$variant),*];

            /// The name used in logs, the status JSON and the Python mirror (snake_case, but a recording state reads
            /// as a phrase: `"stopped: disk full"`).
            #[must_use]
            pub const fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $wire_name,)*
                }
            }

            /// The documentation of this value (one line per doc line).
            #[must_use]
            pub const fn doc(self) -> &'static str {
                match self {
                    $(Self::$variant => concat!($($variant_doc, "\n"),*),)*
                }
            }

            /// The value on the wire.
            #[must_use]
            pub const fn value(self) -> u8 {
                self as u8
            }

            /// The value with this wire value, if there is one.
            #[must_use]
            pub const fn from_u8(value: u8) -> Option<Self> {
                match value {
                    $($value => Some(Self::$variant),)*
                    _ => None,
                }
            }

            /// The value with this [`name`](Self::name), if there is one.
            #[must_use]
            pub fn from_name(name: &str) -> Option<Self> {
                Self::ALL.into_iter().find(|v| v.name() == name)
            }
        }

        impl core::fmt::Display for $name {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

/// Defines the wire constants with their docs and collects them into `CONSTANTS`, which the
/// layout JSON and the Python mirror list.
macro_rules! wire_constants {
    ($(
        $(#[doc = $doc:literal])*
        pub const $name:ident: $ty:ty = $value:expr;
    )*) => {
        $(
            $(#[doc = $doc])*
            pub const $name: $ty = $value;
        )*

        /// Every integer constant of the contract, in definition order.
        pub const CONSTANTS: &[$crate::Constant] = &[$(
            $crate::Constant {
                name: stringify!($name),
                // Every constant is a small count, index or bit, so the cast is exact.
                value: $name as i64,
                doc: concat!($($doc, "\n"),*),
            },
        )*];
    };
}
