//! Numbers JSON cannot hold. A statistic that is not a finite number (an extremes ratio
//! of a sample whose smallest W̄ is 0, the PRCC of the derived e, a correlation with a
//! constant variable) is written `null` by serde_json; these read such a `null` back as
//! NaN, so that summary.json reads back into the types that wrote it and writes the same
//! bytes again. Used as `#[serde(deserialize_with = "nullable::f64")]` (and the
//! variants below for the shapes the results have).

use serde::{Deserialize, Deserializer};

/// A number, or NaN for `null`.
pub fn f64<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Numbers, each NaN for `null`.
pub fn vec<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    Ok(Vec::<Option<f64>>::deserialize(d)?
        .into_iter()
        .map(|x| x.unwrap_or(f64::NAN))
        .collect())
}

/// A pair of numbers, each NaN for `null`.
pub fn pair<'de, D: Deserializer<'de>>(d: D) -> Result<(f64, f64), D::Error> {
    let (a, b) = <(Option<f64>, Option<f64>)>::deserialize(d)?;
    Ok((a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN)))
}

/// Numbers by name, each NaN for `null`.
pub fn map<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<std::collections::BTreeMap<String, f64>, D::Error> {
    Ok(
        std::collections::BTreeMap::<String, Option<f64>>::deserialize(d)?
            .into_iter()
            .map(|(k, x)| (k, x.unwrap_or(f64::NAN)))
            .collect(),
    )
}

/// An optional number written only when present: a `null` is a number that was present
/// and not finite (Some(NaN)); an absent key is None (with `#[serde(default)]`).
pub fn some<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    f64(d).map(Some)
}

/// An optional pair written only when present (see [`some`]).
pub fn some_pair<'de, D: Deserializer<'de>>(d: D) -> Result<Option<(f64, f64)>, D::Error> {
    pair(d).map(Some)
}

#[cfg(test)]
mod tests {
    #[derive(serde::Deserialize)]
    struct T {
        #[serde(deserialize_with = "super::f64")]
        a: f64,
        #[serde(deserialize_with = "super::vec")]
        v: Vec<f64>,
        #[serde(deserialize_with = "super::pair")]
        p: (f64, f64),
        #[serde(default, deserialize_with = "super::some")]
        s: Option<f64>,
        #[serde(default, deserialize_with = "super::some")]
        absent: Option<f64>,
    }

    #[test]
    fn null_reads_as_nan_and_numbers_as_themselves() {
        let t: T =
            serde_json::from_str(r#"{"a": null, "v": [1.5, null], "p": [null, 2], "s": null}"#)
                .unwrap();
        assert!(t.a.is_nan());
        assert_eq!(t.v[0], 1.5);
        assert!(t.v[1].is_nan());
        assert!(t.p.0.is_nan() && t.p.1 == 2.0);
        assert!(t.s.is_some_and(f64::is_nan));
        assert_eq!(t.absent, None);
        let t: T = serde_json::from_str(r#"{"a": 3, "v": [], "p": [1, 2], "s": 4}"#).unwrap();
        assert_eq!((t.a, t.s), (3.0, Some(4.0)));
        // anything else is still an error
        assert!(serde_json::from_str::<T>(r#"{"a": "x", "v": [], "p": [1, 2]}"#).is_err());
    }
}
