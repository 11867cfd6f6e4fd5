//! Shared plumbing of the law parameter types.

/// Generates the serialised form of a law with two `f64` parameters: a plain struct with
/// the same field names, and conversions that validate through `Law::new(a, b)`, so that
/// a law read from a file is checked like one built in code.
macro_rules! validated_serde {
    ($law:ident, $data:ident, $a:ident, $b:ident) => {
        #[derive(serde::Serialize, serde::Deserialize)]
        struct $data {
            $a: f64,
            $b: f64,
        }

        impl TryFrom<$data> for $law {
            type Error = $crate::InvalidValue;
            fn try_from(d: $data) -> Result<Self, Self::Error> {
                Self::new(d.$a, d.$b)
            }
        }

        impl From<$law> for $data {
            fn from(l: $law) -> Self {
                Self { $a: l.$a, $b: l.$b }
            }
        }
    };
}

pub(crate) use validated_serde;
