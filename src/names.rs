//! One way to name the values of an option: enums whose values are spelled the same in files,
//! on the command line, in serde and by `Display`, parsed by `FromStr` with an error that lists
//! what is accepted.

use crate::error::SlipError;

/// Declares an enum whose every value has one name: `ALL`, `as_str`, `Display`, `FromStr`
/// (an [`SlipError::InvalidOption`] naming `$option`) and serde all use it.
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident as $option:literal {
            $($(#[$vmeta:meta])* $variant:ident => $text:literal,)+
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
        $vis enum $name {
            $($(#[$vmeta])* #[serde(rename = $text)] $variant,)+
        }

        impl $name {
            /// Every value, in declaration order.
            pub const ALL: [$name; [$($text),+].len()] = [$($name::$variant),+];

            /// The value's name in files and on the command line.
            pub fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)+
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl std::str::FromStr for $name {
            type Err = $crate::error::SlipError;

            fn from_str(text: &str) -> Result<Self, Self::Err> {
                $crate::names::parse($option, text, &$name::ALL, $name::as_str)
            }
        }
    };
}

pub(crate) use named_enum;

/// Finds `text` among the names of `all`.
pub(crate) fn parse<T: Copy>(
    option: &'static str,
    text: &str,
    all: &[T],
    as_str: fn(T) -> &'static str,
) -> Result<T, SlipError> {
    all.iter()
        .copied()
        .find(|&v| as_str(v) == text)
        .ok_or_else(|| SlipError::InvalidOption {
            name: option,
            value: text.to_string(),
            rule: format!(
                "must be one of {}",
                all.iter()
                    .map(|&v| as_str(v))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })
}
