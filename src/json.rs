//! JSON forms of numbers that may not be finite.
//!
//! JSON has no NaN or ±∞, and `serde_json` writes them as `null`: a NaN distance or an
//! infinite uniqueness bound would be lost, and the file would not read back (a `null`
//! is no `f64`). Fields that may hold them are written with [`reals`]: a finite value as
//! a JSON number, NaN and ±∞ as the strings `"NaN"`, `"inf"` and `"-inf"`, in scalars
//! and inside vectors, arrays and options alike. Either form is read back, and any other
//! string is refused. Evidence records write their figures the same way
//! ([`crate::evidence`]).
//!
//! A leaf module: it depends on no other module of the crate.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A shape of `f64`s that [`reals`] writes: `f64`, `SVector<f64, N>`, and `Option`,
/// `Vec` and arrays of such shapes (nested as deep as needed: `Vec<[f64; 2]>`, `[[f64; 6]; 6]`).
pub trait Reals: Sized {
    /// Writes `self` with every non-finite number as a string.
    fn write<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error>;
    /// Reads what [`Reals::write`] writes (or plain JSON numbers).
    fn read<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error>;
}

/// `T` borrowed for writing (a sequence's element).
struct Out<'a, T>(&'a T);

impl<T: Reals> Serialize for Out<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.write(s)
    }
}

/// `T` read (a sequence's element).
struct In<T>(T);

impl<'de, T: Reals> Deserialize<'de> for In<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        T::read(d).map(In)
    }
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Real {
    Number(f64),
    Text(String),
}

impl Reals for f64 {
    fn write<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.is_finite() {
            s.serialize_f64(*self)
        } else if self.is_nan() {
            s.serialize_str("NaN")
        } else if *self > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }

    fn read<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match Real::deserialize(d)? {
            Real::Number(v) => Ok(v),
            Real::Text(t) => match t.as_str() {
                "NaN" => Ok(f64::NAN),
                "inf" => Ok(f64::INFINITY),
                "-inf" => Ok(f64::NEG_INFINITY),
                other => Err(D::Error::custom(format!(
                    "a number, \"NaN\", \"inf\" or \"-inf\", got {other:?}"
                ))),
            },
        }
    }
}

impl<T: Reals> Reals for Option<T> {
    fn write<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Some(v) => s.serialize_some(&Out(v)),
            None => s.serialize_none(),
        }
    }

    fn read<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(Option::<In<T>>::deserialize(d)?.map(|v| v.0))
    }
}

impl<T: Reals> Reals for Vec<T> {
    fn write<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter().map(Out))
    }

    fn read<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(Vec::<In<T>>::deserialize(d)?
            .into_iter()
            .map(|v| v.0)
            .collect())
    }
}

impl<T: Reals, const N: usize> Reals for [T; N] {
    fn write<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        // A JSON array, as serde writes a fixed-size array.
        s.collect_seq(self.iter().map(Out))
    }

    fn read<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<In<T>>::deserialize(d)?;
        let n = v.len();
        <[T; N]>::try_from(v.into_iter().map(|x| x.0).collect::<Vec<T>>())
            .map_err(|_| D::Error::custom(format!("an array of {N} numbers, got {n}")))
    }
}

impl<const N: usize> Reals for nalgebra::SVector<f64, N> {
    fn write<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        // A plain JSON array (nalgebra's own `serde` feature is off in this tree).
        s.collect_seq(self.iter().map(Out))
    }

    fn read<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<In<f64>>::deserialize(d)?;
        if v.len() == N {
            Ok(Self::from_iterator(v.into_iter().map(|x| x.0)))
        } else {
            Err(D::Error::custom(format!(
                "a vector of {N} numbers, got {}",
                v.len()
            )))
        }
    }
}

/// `#[serde(with = "crate::json::reals")]` for a field of any [`Reals`] shape.
pub mod reals {
    use super::Reals;
    use serde::{Deserializer, Serializer};

    /// Writes `v` (non-finite numbers as strings).
    pub fn serialize<T: Reals, S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
        v.write(s)
    }

    /// Reads what [`serialize`] writes.
    pub fn deserialize<'de, T: Reals, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        T::read(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct S {
        #[serde(with = "reals")]
        a: f64,
        #[serde(with = "reals")]
        b: Vec<[f64; 2]>,
        #[serde(with = "reals")]
        c: Option<f64>,
        #[serde(with = "reals")]
        d: [[f64; 2]; 2],
    }

    #[test]
    fn non_finite_numbers_are_strings_at_every_depth_and_read_back() {
        let s = S {
            a: f64::INFINITY,
            b: vec![[1.5, f64::NAN], [f64::NEG_INFINITY, 0.0]],
            c: Some(f64::NAN),
            d: [[f64::NAN, 2.0], [3.0, f64::INFINITY]],
        };
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(
            text,
            r#"{"a":"inf","b":[[1.5,"NaN"],["-inf",0.0]],"c":"NaN","d":[["NaN",2.0],[3.0,"inf"]]}"#
        );
        let back: S = serde_json::from_str(&text).unwrap();
        assert_eq!(back.a, s.a);
        assert!(back.b[0][1].is_nan() && back.b[1][0] == f64::NEG_INFINITY);
        assert!(back.c.unwrap().is_nan() && back.d[0][0].is_nan() && back.d[1][1].is_infinite());
        let none: S = serde_json::from_str(r#"{"a":1,"b":[],"c":null,"d":[[1,2],[3,4]]}"#).unwrap();
        assert_eq!(none.c, None);
        // A wrong string, a wrong length and a null where a number must be are refused.
        for bad in [
            r#"{"a":"infinity","b":[],"c":null,"d":[[1,2],[3,4]]}"#,
            r#"{"a":1,"b":[[1]],"c":null,"d":[[1,2],[3,4]]}"#,
            r#"{"a":null,"b":[],"c":null,"d":[[1,2],[3,4]]}"#,
        ] {
            assert!(serde_json::from_str::<S>(bad).is_err(), "{bad}");
        }
    }
}
