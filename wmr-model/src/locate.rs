//! Positions of values in a YAML text.
//!
//! `serde_yaml` keeps no positions in its `Value`, but it stamps every error a visitor
//! raises with the position of the event being visited. To find where the value at a
//! path stands, deserialize the text with a seed that walks down the path and raises an
//! error at the target: the error's location is the target's. Only rejected files pay
//! for this, once per diagnostic.

use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::fmt;

/// One step of a path into the document.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Seg {
    /// The value under a mapping key.
    Key(&'static str),
    /// The value under a mapping key known only at run time.
    OwnedKey(String),
    /// An element of a sequence.
    Index(usize),
}

impl Seg {
    fn key(&self) -> Option<&str> {
        match self {
            Seg::Key(k) => Some(k),
            Seg::OwnedKey(k) => Some(k),
            Seg::Index(_) => None,
        }
    }
}

/// Whether a path names the value under a key or the key itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// The value.
    Value,
    /// The key of the last step.
    Key,
}

const MARKER: &str = "\u{0}wmr-locate";

/// The 1-based (line, column) of the node at `path`, or `None` if there is none.
pub fn locate(text: &str, path: &[Seg], target: Target) -> Option<(usize, usize)> {
    let de = serde_yaml::Deserializer::from_str(text);
    match (Walk { path, target }).deserialize(de) {
        Ok(()) => None,
        Err(err) => {
            if err.to_string().contains(MARKER) {
                err.location().map(|l| (l.line(), l.column()))
            } else {
                None
            }
        }
    }
}

struct Walk<'p> {
    path: &'p [Seg],
    target: Target,
}

impl<'de> DeserializeSeed<'de> for Walk<'_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

fn mark<E: de::Error>() -> E {
    E::custom(MARKER)
}

impl<'de> Visitor<'de> for Walk<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any value")
    }

    fn visit_bool<E: de::Error>(self, _: bool) -> Result<(), E> {
        self.leaf()
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<(), E> {
        self.leaf()
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<(), E> {
        self.leaf()
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<(), E> {
        self.leaf()
    }
    fn visit_str<E: de::Error>(self, _: &str) -> Result<(), E> {
        self.leaf()
    }
    fn visit_unit<E: de::Error>(self) -> Result<(), E> {
        self.leaf()
    }
    fn visit_none<E: de::Error>(self) -> Result<(), E> {
        self.leaf()
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let Some((first, rest)) = self.path.split_first() else {
            return Err(mark());
        };
        let Seg::Index(i) = *first else {
            return Ok(());
        };
        for _ in 0..i {
            if seq.next_element::<IgnoredAny>()?.is_none() {
                return Ok(());
            }
        }
        seq.next_element_seed(Walk { path: rest, target: self.target })?;
        Ok(())
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let Some((first, rest)) = self.path.split_first() else {
            return Err(mark());
        };
        let Some(want) = first.key() else {
            return Ok(());
        };
        let at_key = rest.is_empty() && self.target == Target::Key;
        while let Some(found) = map.next_key_seed(KeySeed { want, at_key })? {
            if found {
                return map.next_value_seed(Walk { path: rest, target: self.target });
            }
            map.next_value::<IgnoredAny>()?;
        }
        Ok(())
    }
}

impl Walk<'_> {
    fn leaf<E: de::Error>(self) -> Result<(), E> {
        if self.path.is_empty() { Err(mark()) } else { Ok(()) }
    }
}

/// Reads a key and says whether it is the one wanted; raises the marker at it when the
/// key itself is the target.
struct KeySeed<'w> {
    want: &'w str,
    at_key: bool,
}

impl<'de> DeserializeSeed<'de> for KeySeed<'_> {
    type Value = bool;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<bool, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for KeySeed<'_> {
    type Value = bool;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a key")
    }
    fn visit_str<E: de::Error>(self, k: &str) -> Result<bool, E> {
        if k == self.want { if self.at_key { Err(mark()) } else { Ok(true) } } else { Ok(false) }
    }
    fn visit_bool<E: de::Error>(self, _: bool) -> Result<bool, E> {
        Ok(false)
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<bool, E> {
        Ok(false)
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<bool, E> {
        Ok(false)
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<bool, E> {
        Ok(false)
    }
    fn visit_unit<E: de::Error>(self) -> Result<bool, E> {
        Ok(false)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<bool, A::Error> {
        while seq.next_element::<IgnoredAny>()?.is_some() {}
        Ok(false)
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<bool, A::Error> {
        while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
        Ok(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "name: x\nwheels:\n  - name: a\n    position: {x: 1.5, y: -2}\n  - name: b\n    radius: 0.2\n";

    #[test]
    fn finds_values_and_keys() {
        let p = |s: &[Seg], t| locate(DOC, s, t);
        assert_eq!(p(&[Seg::Key("name")], Target::Value), Some((1, 7)));
        assert_eq!(p(&[Seg::Key("wheels")], Target::Key), Some((2, 1)));
        let y = [Seg::Key("wheels"), Seg::Index(0), Seg::Key("position"), Seg::Key("y")];
        assert_eq!(p(&y, Target::Value), Some((4, 27)));
        let r = [Seg::Key("wheels"), Seg::Index(1), Seg::Key("radius")];
        assert_eq!(p(&r, Target::Key), Some((6, 5)));
        assert_eq!(p(&r, Target::Value), Some((6, 13)));
        assert_eq!(p(&[Seg::Key("nope")], Target::Value), None);
    }
}
