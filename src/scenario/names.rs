//! The names a scenario accepts for a string choice, read from the enum
//! that the choice selects: its serde names are the only list of them.
//!
//! The kinds of walls and regions and the radius distributions carry their
//! data in the engine's types, so they get small name-only enums here.

use serde::de::value::{Error, StrDeserializer};
use serde::de::{self, DeserializeOwned, IntoDeserializer, Visitor};
use serde::{Deserialize, Serialize};

/// A wall's `kind`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum WallKind {
    /// `plane`: an infinite plane.
    Plane,
    /// `plate`: a finite rectangle.
    Plate,
    /// `cylinder`: a cylindrical shell, with optional end caps.
    Cylinder,
    /// `mesh`: a triangle mesh read from a file.
    Mesh,
}

/// A wall motion's `kind`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MotionKind {
    /// `spin`: rotation at a speed.
    Spin,
    /// `angles`: rotation to angles by a program.
    Angles,
    /// `velocity`: translation at a constant velocity.
    Velocity,
    /// `path`: translation by a program of displacements.
    Path,
}

/// An insertion region's `kind`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RegionKind {
    /// `box`: an axis-aligned box.
    Box,
    /// `cylinder`: a solid circular cylinder.
    Cylinder,
}

/// An inflow face's `kind`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FaceKind {
    /// `disk`: a circular face.
    Disk,
    /// `rectangle`: a rectangular face.
    Rectangle,
}

/// A radius `distribution`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Distribution {
    /// `fixed`: one radius.
    Fixed,
    /// `uniform`: uniform between two radii.
    Uniform,
    /// `normal`: normal, truncated.
    Normal,
    /// `lognormal`: log-normal, truncated.
    Lognormal,
}

/// The serde names of the variants of the enum `T`, in declaration order.
///
/// A derived `Deserialize` of an enum hands its variant names to
/// `Deserializer::deserialize_enum`; this asks for them with a deserializer
/// that only records them. Empty if `T` is not an enum.
pub fn names<T: DeserializeOwned>() -> &'static [&'static str] {
    let mut names: &'static [&'static str] = &[];
    let _ = T::deserialize(NameProbe(&mut names));
    names
}

/// The variant of `T` whose serde name is `s`, if one is.
pub fn parse<T: DeserializeOwned>(s: &str) -> Option<T> {
    let d: StrDeserializer<'_, Error> = s.into_deserializer();
    T::deserialize(d).ok()
}

/// The serde name of a unit variant (`Damping::Nrd` -> `nrd`).
pub fn name_of<T: Serialize>(v: &T) -> String {
    match toml::Value::try_from(v) {
        Ok(toml::Value::String(s)) => s,
        _ => panic!("name_of: not a unit variant"),
    }
}

struct NameProbe<'a>(&'a mut &'static [&'static str]);

impl<'de> de::Deserializer<'de> for NameProbe<'_> {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Error> {
        Err(de::Error::custom("not an enum"))
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        variants: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Error> {
        *self.0 = variants;
        Err(de::Error::custom("variant names read"))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map struct identifier ignored_any
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Bending, ContactLaw, Damping, NormalModel, Rolling};

    #[test]
    fn scenario_names_are_the_enums_serde_names() {
        assert_eq!(names::<NormalModel>(), ["hooke", "hertz"]);
        assert_eq!(names::<Damping>(), ["rd", "nrd"]);
        assert_eq!(names::<Rolling>(), ["none", "cdt", "viscous", "epsd"]);
        assert_eq!(names::<Bending>(), ["rsr", "ssr", "objective"]);
        assert_eq!(names::<WallKind>(), ["plane", "plate", "cylinder", "mesh"]);
        assert_eq!(names::<RegionKind>(), ["box", "cylinder"]);
        assert_eq!(
            names::<MotionKind>(),
            ["spin", "angles", "velocity", "path"]
        );
        assert_eq!(
            names::<Distribution>(),
            ["fixed", "uniform", "normal", "lognormal"]
        );
        // not an enum: no names
        assert!(names::<ContactLaw>().is_empty());
    }

    #[test]
    fn scenario_names_parse_and_print_both_ways() {
        for &n in names::<Rolling>() {
            let r: Rolling = parse(n).unwrap();
            assert_eq!(name_of(&r), n);
        }
        assert_eq!(parse::<Damping>("nrd"), Some(Damping::Nrd));
        assert_eq!(parse::<Damping>("Nrd"), None);
        assert_eq!(parse::<Damping>("nrdd"), None);
        assert_eq!(name_of(&Bending::Objective), "objective");
        assert_eq!(name_of(&Distribution::Lognormal), "lognormal");
    }
}
