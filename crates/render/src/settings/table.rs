//! The machinery of the parameter table: what one entry says (key, meaning,
//! unit, kind, valid range, slider range) and how text becomes a checked
//! value. The entries themselves are declared once, in `settings/mod.rs`,
//! through [`declare_settings!`], which writes the `Settings` struct, its
//! `Default` and [`PARAMS`](super::PARAMS) from the same lines.

use std::fmt;

use super::Settings;

/// What kind of value a parameter holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    Float,
    /// A whole number (`u32`).
    Whole,
    Bool,
    /// One of these names.
    Enum(&'static [&'static str]),
}

impl Kind {
    pub fn is_numeric(self) -> bool {
        matches!(self, Kind::Float | Kind::Whole)
    }
}

/// A parameter's value, of the parameter's [`Kind`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Float(f32),
    Whole(u32),
    Bool(bool),
    Name(&'static str),
}

impl Value {
    /// The number a numeric value holds.
    pub fn number(self) -> Option<f64> {
        match self {
            Value::Float(v) => Some(v as f64),
            Value::Whole(n) => Some(n as f64),
            Value::Bool(_) | Value::Name(_) => None,
        }
    }
}

/// The text form [`Settings::set`] reads back to the same value: floats as
/// the shortest decimal that parses to the same `f32`.
impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Float(v) => write!(f, "{v}"),
            Value::Whole(n) => write!(f, "{n}"),
            Value::Bool(b) => write!(f, "{b}"),
            Value::Name(n) => f.write_str(n),
        }
    }
}

/// One end of a range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// The end value itself is valid.
    Closed(f64),
    /// Values up to but excluding this one are valid.
    Open(f64),
    Unbounded,
}

/// The values a numeric parameter accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub lo: Bound,
    pub hi: Bound,
}

/// `[lo, hi]`.
pub const fn closed(lo: f64, hi: f64) -> Range {
    Range {
        lo: Bound::Closed(lo),
        hi: Bound::Closed(hi),
    }
}

/// `(lo, hi]`.
pub const fn open_closed(lo: f64, hi: f64) -> Range {
    Range {
        lo: Bound::Open(lo),
        hi: Bound::Closed(hi),
    }
}

/// `[lo, hi)`.
pub const fn closed_open(lo: f64, hi: f64) -> Range {
    Range {
        lo: Bound::Closed(lo),
        hi: Bound::Open(hi),
    }
}

/// `(lo, ∞)`.
pub const fn above(lo: f64) -> Range {
    Range {
        lo: Bound::Open(lo),
        hi: Bound::Unbounded,
    }
}

impl Range {
    pub fn contains(&self, v: f64) -> bool {
        let above_lo = match self.lo {
            Bound::Closed(lo) => v >= lo,
            Bound::Open(lo) => v > lo,
            Bound::Unbounded => true,
        };
        let below_hi = match self.hi {
            Bound::Closed(hi) => v <= hi,
            Bound::Open(hi) => v < hi,
            Bound::Unbounded => true,
        };
        v.is_finite() && above_lo && below_hi
    }
}

/// Interval notation: `[0, 1]`, `(0, 100]`, `[-1, 1)`, `(0, ∞)`.
impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.lo {
            Bound::Closed(v) => write!(f, "[{v}, ")?,
            Bound::Open(v) => write!(f, "({v}, ")?,
            Bound::Unbounded => f.write_str("(-∞, ")?,
        }
        match self.hi {
            Bound::Closed(v) => write!(f, "{v}]"),
            Bound::Open(v) => write!(f, "{v})"),
            Bound::Unbounded => f.write_str("∞)"),
        }
    }
}

/// The viewer's slider for a numeric parameter: a soft range inside the
/// valid one (typed values beyond it are kept).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slider {
    pub label: &'static str,
    pub min: f32,
    pub max: f32,
    pub logarithmic: bool,
}

/// A slider moving evenly between `min` and `max`.
pub const fn linear(label: &'static str, min: f32, max: f32) -> Slider {
    Slider {
        label,
        min,
        max,
        logarithmic: false,
    }
}

/// A slider moving by ratios, for values spanning decades.
pub const fn log(label: &'static str, min: f32, max: f32) -> Slider {
    Slider {
        label,
        min,
        max,
        logarithmic: true,
    }
}

/// One entry of the parameter table.
#[derive(Clone, Copy)]
pub struct Param {
    /// The name `Settings::set`, `--set` and `[ssdo]` know it by: the field's
    /// name.
    pub key: &'static str,
    /// One line: what it does.
    pub meaning: &'static str,
    /// Its unit ("× r" for fractions of the sampling radius), or "".
    pub unit: &'static str,
    pub kind: Kind,
    /// Valid values of a numeric parameter (`None` for the others).
    pub range: Option<Range>,
    /// The viewer's slider of a numeric parameter (`None` for the others).
    pub slider: Option<Slider>,
    /// Reads the field.
    pub get: fn(&Settings) -> Value,
    /// Writes the field; `false`, changing nothing, when the value is of
    /// another kind. Unchecked against the range: see [`Param::check`].
    pub write: fn(&mut Settings, Value) -> bool,
    /// The field of a float parameter, for controls that edit in place.
    pub float_mut: fn(&mut Settings) -> Option<&mut f32>,
}

impl fmt::Debug for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Param")
            .field("key", &self.key)
            .field("kind", &self.kind)
            .field("range", &self.range)
            .finish_non_exhaustive()
    }
}

impl Param {
    /// The value of [`Settings::default`].
    pub fn default_value(&self) -> Value {
        (self.get)(&Settings::default())
    }

    /// What it accepts, as messages and docs/parameters.md write it.
    pub fn accepted(&self) -> String {
        match (self.kind, self.range) {
            (Kind::Bool, _) => "true or false".into(),
            (Kind::Enum(names), _) => names.join(", "),
            (_, Some(r)) => r.to_string(),
            (_, None) => "any number".into(),
        }
    }

    /// `text` as a value of this parameter, checked.
    pub fn parse(&self, text: &str) -> Result<Value, String> {
        let text = text.trim();
        let key = self.key;
        let v = match self.kind {
            Kind::Float => Value::Float(
                text.parse()
                    .map_err(|_| format!("{key} = '{text}': expected a number"))?,
            ),
            Kind::Whole => Value::Whole(text.parse().map_err(|_| {
                // A whole number beyond u32 (a negative frame index) is out
                // of range rather than malformed.
                match (text.parse::<i128>(), self.range) {
                    (Ok(_), Some(r)) => format!("{key} = {text} is outside {r}"),
                    _ => format!("{key} = '{text}': expected a whole number"),
                }
            })?),
            Kind::Bool => Value::Bool(match text {
                "true" | "1" | "on" => true,
                "false" | "0" | "off" => false,
                _ => return Err(format!("{key} = '{text}': expected true or false")),
            }),
            Kind::Enum(names) => {
                Value::Name(names.iter().copied().find(|n| *n == text).ok_or_else(|| {
                    format!("unknown {key} '{text}' (known: {})", names.join(", "))
                })?)
            }
        };
        self.check(v)
    }

    /// `v` if it is of this parameter's kind and in its range.
    pub fn check(&self, v: Value) -> Result<Value, String> {
        let key = self.key;
        let same_kind = match (self.kind, v) {
            (Kind::Float, Value::Float(_))
            | (Kind::Whole, Value::Whole(_))
            | (Kind::Bool, Value::Bool(_)) => true,
            (Kind::Enum(names), Value::Name(n)) => names.contains(&n),
            _ => false,
        };
        if !same_kind {
            return Err(format!("{key} = {v}: expected {}", self.accepted()));
        }
        if let (Some(x), Some(r)) = (v.number(), self.range)
            && !r.contains(x)
        {
            return Err(format!("{key} = {v} is outside {r}"));
        }
        Ok(v)
    }
}

/// How a field's Rust type maps onto a [`Value`]: implemented for `f32`,
/// `u32`, `bool` and every enum declared with [`named_enum!`].
pub(crate) trait FieldType: Copy {
    const KIND: Kind;
    fn to_value(self) -> Value;
    fn from_value(v: Value) -> Option<Self>;
    fn float_mut(&mut self) -> Option<&mut f32> {
        None
    }
}

impl FieldType for f32 {
    const KIND: Kind = Kind::Float;
    fn to_value(self) -> Value {
        Value::Float(self)
    }
    fn from_value(v: Value) -> Option<f32> {
        match v {
            Value::Float(x) => Some(x),
            _ => None,
        }
    }
    fn float_mut(&mut self) -> Option<&mut f32> {
        Some(self)
    }
}

impl FieldType for u32 {
    const KIND: Kind = Kind::Whole;
    fn to_value(self) -> Value {
        Value::Whole(self)
    }
    fn from_value(v: Value) -> Option<u32> {
        match v {
            Value::Whole(n) => Some(n),
            _ => None,
        }
    }
}

impl FieldType for bool {
    const KIND: Kind = Kind::Bool;
    fn to_value(self) -> Value {
        Value::Bool(self)
    }
    fn from_value(v: Value) -> Option<bool> {
        match v {
            Value::Bool(b) => Some(b),
            _ => None,
        }
    }
}

/// An enum whose values have names, each declared once beside its variant
/// (`Ssdo = "ssdo"`): writes the enum, `ALL`, `NAMES`, `name()`, `FromStr`
/// (an unknown name is an error listing the known ones), `Display`, and its
/// place in the parameter table. `$what` names the enum in messages.
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        pub enum $name:ident ($what:literal) {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal, )+
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum $name {
            $( $(#[$vmeta])* $variant, )+
        }

        impl $name {
            /// Every value, in declaration order.
            pub const ALL: [$name; [$($text),+].len()] = [$($name::$variant),+];
            /// The names, in the order of `ALL`.
            pub const NAMES: [&'static str; [$($text),+].len()] = [$($text),+];
            pub fn name(self) -> &'static str {
                match self {
                    $( $name::$variant => $text, )+
                }
            }
        }

        impl std::str::FromStr for $name {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                $name::ALL.into_iter().find(|v| v.name() == s).ok_or_else(|| {
                    format!("unknown {} '{s}' (known: {})", $what, $name::NAMES.join(", "))
                })
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl $crate::settings::table::FieldType for $name {
            const KIND: $crate::settings::table::Kind =
                $crate::settings::table::Kind::Enum(&$name::NAMES);
            fn to_value(self) -> $crate::settings::table::Value {
                $crate::settings::table::Value::Name(self.name())
            }
            fn from_value(v: $crate::settings::table::Value) -> Option<Self> {
                match v {
                    $crate::settings::table::Value::Name(n) => {
                        $name::ALL.into_iter().find(|x| x.name() == n)
                    }
                    _ => None,
                }
            }
        }
    };
}
pub(crate) use named_enum;

/// The parameter table: each entry is a documented field of `Settings`,
/// its default, and the facts of [`Param`]. Writes the struct, its
/// `Default` and `PARAMS`, so none of them can fall out of step.
///
/// ```text
/// /// Doc comment of the field.
/// pub radius: f32 = 0.7 => {
///     meaning: "sampling radius r",
///     unit: "world units",
///     range: above(0.0),                      // numeric kinds only
///     slider: log("radius r (world units)", 0.001, 50.0),
/// },
/// ```
macro_rules! declare_settings {
    (
        $(#[$meta:meta])*
        pub struct Settings {
            $(
                $(#[$fmeta:meta])*
                pub $field:ident: $ty:ident = $default:expr => {
                    meaning: $meaning:literal,
                    unit: $unit:literal,
                    $( range: $range:expr, slider: $slider:expr, )?
                }
            ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Settings {
            $(
                $(#[$fmeta])*
                #[doc = ""]
                #[doc = concat!(
                    "Default `", stringify!($default), "`"
                    $(, "; valid `", stringify!($range), "`")?
                    , "."
                )]
                pub $field: $ty,
            )+
        }

        impl Default for Settings {
            fn default() -> Self {
                Settings {
                    $( $field: $default, )+
                }
            }
        }

        /// Every parameter of [`Settings`], in declaration order.
        pub const PARAMS: &[Param] = &[
            $(
                Param {
                    key: stringify!($field),
                    meaning: $meaning,
                    unit: $unit,
                    kind: <$ty as FieldType>::KIND,
                    range: $crate::settings::table::declare_settings!(@opt $($range)?),
                    slider: $crate::settings::table::declare_settings!(@opt $($slider)?),
                    get: |s| <$ty as FieldType>::to_value(s.$field),
                    write: |s, v| match <$ty as FieldType>::from_value(v) {
                        Some(x) => {
                            s.$field = x;
                            true
                        }
                        None => false,
                    },
                    float_mut: |s| <$ty as FieldType>::float_mut(&mut s.$field),
                },
            )+
        ];
    };
    (@opt) => { None };
    (@opt $e:expr) => { Some($e) };
}
pub(crate) use declare_settings;
