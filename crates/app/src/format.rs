//! The JSON formats of docs/FORMATS.md §§1–4 (stable): numbers, tensor, B-spline and triangle
//! objects.
//!
//! Wherever a number is expected, a JSON number or a string holding an exact decimal or a
//! fraction ("2.4", "12/5", "-3") is accepted ([`Num`]). A JSON number is the binary float it
//! denotes; a string is taken exactly, so `dimension` can work with the point 12/5 itself.
//! Unknown fields are ignored; missing fields and wrong counts are errors naming the field.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, ToPrimitive, Zero};
use serde::{Deserialize, Deserializer, Serialize};
use std::fmt;

/// An error in a JSON document; the message names the field (shown on one line).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", one_line(.0))]
pub struct FormatError(pub String);

/// `s` on one line: line breaks and other control characters (from input strings that a
/// message quotes, e.g. `"type": "t\nsor"`) written as escapes, so that an error message is
/// always one line. Found by the fuzzers.
pub fn one_line(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

impl From<serde_json::Error> for FormatError {
    fn from(e: serde_json::Error) -> Self {
        FormatError(format!(
            "invalid JSON: {}",
            e.to_string().replace(SHAPE_MARK, "")
        ))
    }
}

impl From<blossom::Error> for FormatError {
    fn from(e: blossom::Error) -> Self {
        FormatError(e.to_string())
    }
}

/// A number as written in a file: a binary float, or an exact rational from a string.
#[derive(Debug, Clone, PartialEq)]
pub enum Num {
    /// A JSON number.
    Float(f64),
    /// A string such as "2.4" or "12/5", taken exactly.
    Exact(BigRational),
}

impl Num {
    /// The value as `f64` (nearest float for exact values).
    pub fn to_f64(&self) -> f64 {
        match self {
            Num::Float(x) => *x,
            Num::Exact(q) => rational_to_f64(q),
        }
    }

    /// The exact rational value: a float is the rational it denotes (2.4 as a float is not
    /// 12/5). `None` for a non-finite float.
    pub fn to_rational(&self) -> Option<BigRational> {
        match self {
            Num::Float(x) => BigRational::from_float(*x),
            Num::Exact(q) => Some(q.clone()),
        }
    }

    /// Parses "2.4", "-1e-3", "12/5", "7".
    pub fn parse_exact(s: &str) -> Result<BigRational, FormatError> {
        let s = s.trim();
        let bad = || {
            FormatError(format!(
                "\"{s}\" is not a number (use e.g. \"2.4\" or \"12/5\")"
            ))
        };
        if let Some((a, b)) = s.split_once('/') {
            let n: BigInt = a.trim().parse().map_err(|_| bad())?;
            let d: BigInt = b.trim().parse().map_err(|_| bad())?;
            if d.is_zero() {
                return Err(FormatError(format!("\"{s}\" divides by zero")));
            }
            return Ok(BigRational::new(n, d));
        }
        let (mant, exp) = match s.find(['e', 'E']) {
            Some(p) => (&s[..p], s[p + 1..].parse::<i32>().map_err(|_| bad())?),
            None => (s, 0),
        };
        let (neg, mant) = match mant.strip_prefix('-') {
            Some(m) => (true, m),
            None => (false, mant.strip_prefix('+').unwrap_or(mant)),
        };
        let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
        if (int.is_empty() && frac.is_empty())
            || !int.chars().all(|c| c.is_ascii_digit())
            || !frac.chars().all(|c| c.is_ascii_digit())
        {
            return Err(bad());
        }
        if exp.unsigned_abs() > 400 {
            return Err(FormatError(format!("\"{s}\": exponent too large")));
        }
        let digits: BigInt = format!("0{int}{frac}").parse().map_err(|_| bad())?;
        let scale = exp - frac.len() as i32;
        let ten = BigInt::from(10);
        let mut q = BigRational::from_integer(digits);
        if scale >= 0 {
            q *= BigRational::from_integer(num_traits::pow(ten, scale as usize));
        } else {
            q /= BigRational::from_integer(num_traits::pow(ten, (-scale) as usize));
        }
        Ok(if neg { -q } else { q })
    }
}

/// The nearest `f64` to a rational (via a scaled integer quotient, no overflow for moderate
/// sizes).
pub fn rational_to_f64(q: &BigRational) -> f64 {
    if let (Some(n), Some(d)) = (q.numer().to_f64(), q.denom().to_f64())
        && n.is_finite()
        && d.is_finite()
        && d != 0.0
    {
        return n / d;
    }
    // Very large numerator/denominator: shift both down.
    let nb = q.numer().bits() as i64;
    let db = q.denom().bits() as i64;
    let shift = (nb.max(db) - 1000).max(0) as usize;
    let n = (q.numer() >> shift).to_f64().unwrap_or(f64::NAN);
    let d = (q.denom() >> shift).to_f64().unwrap_or(f64::NAN);
    if d == 0.0 {
        if n.is_sign_negative() {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        }
    } else {
        n / d
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Num;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, or a string holding an exact decimal or fraction")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Num, E> {
                Ok(Num::Float(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Num, E> {
                Ok(Num::Float(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Num, E> {
                Ok(Num::Float(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Num, E> {
                Num::parse_exact(v)
                    .map(Num::Exact)
                    .map_err(|e| E::custom(e.0))
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for Num {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Num::Float(x) => s.serialize_f64(*x),
            Num::Exact(q) if q.denom().is_one() => s.serialize_str(&q.numer().to_string()),
            Num::Exact(q) => s.serialize_str(&format!("{}/{}", q.numer(), q.denom())),
        }
    }
}

impl From<f64> for Num {
    fn from(x: f64) -> Self {
        Num::Float(x)
    }
}

/// Converts a list of number lists to `f64` rows, checking each is finite and of length `dim`
/// (when given); `what` names the field in errors.
pub fn rows_f64(
    what: &str,
    rows: &[Vec<Num>],
    dim: Option<usize>,
) -> Result<Vec<Vec<f64>>, FormatError> {
    let mut out = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        if let Some(d) = dim
            && r.len() != d
        {
            return Err(FormatError(format!(
                "{what}[{i}] has {} coordinates, expected {d}",
                r.len()
            )));
        }
        let v: Vec<f64> = r.iter().map(Num::to_f64).collect();
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(FormatError(format!(
                "{what}[{i}] contains the non-finite number {x}"
            )));
        }
        out.push(v);
    }
    Ok(out)
}

/// Converts a list of numbers to finite `f64`s; `what` names the field.
pub fn nums_f64(what: &str, v: &[Num]) -> Result<Vec<f64>, FormatError> {
    v.iter()
        .enumerate()
        .map(|(i, x)| {
            let f = x.to_f64();
            if f.is_finite() {
                Ok(f)
            } else {
                Err(FormatError(format!("{what}[{i}] = {f} is not finite")))
            }
        })
        .collect()
}

/// The three vertex indices `[a, b, c]` of a triangle. A list of any other length is refused
/// as a shape error naming the count, `triangles[0] has 4 indices; a triangle has 3` (serde's
/// own `[usize; 3]` reports extra entries as "trailing characters", a syntax error of JSON
/// that is valid).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct TriangleIndices(pub [usize; 3]);

impl<'de> Deserialize<'de> for TriangleIndices {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = TriangleIndices;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a list of 3 vertex indices")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<TriangleIndices, A::Error> {
                let mut v = [0usize; 3];
                let mut n = 0usize;
                while let Some(x) = seq.next_element::<usize>()? {
                    if let Some(slot) = v.get_mut(n) {
                        *slot = x;
                    }
                    n += 1;
                }
                if n != 3 {
                    return Err(serde::de::Error::custom(shape_message(
                        n,
                        ["index", "indices"],
                        "a triangle has 3",
                    )));
                }
                Ok(TriangleIndices(v))
            }
        }
        d.deserialize_seq(V)
    }
}

/// The message of a list of the wrong length, joined to its field path without a colon
/// (`triangles[0] has 4 indices; a triangle has 3`; see `join_path`).
fn shape_message(found: usize, noun: [&str; 2], expected: &str) -> String {
    let noun = if found == 1 { noun[0] } else { noun[1] };
    format!("{SHAPE_MARK}has {found} {noun}; {expected}")
}

/// How a shape message starts: joined to the field path with a space (see `join_path`).
const SHAPE_MARK: &str = "\u{1}";

/// `{"type":"tensor","degree":[l,m,...],"points":[[x,y,...],...],"weights":[w,...]?}`
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct TensorJson {
    /// Degree per parameter direction.
    pub degree: Vec<usize>,
    /// Control points, row-major, the last parameter fastest.
    pub points: Vec<Vec<Num>>,
    /// Weights (rational nets only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<Num>>,
}

/// `{"type":"bspline","degree":[p,...],"knots":[[...],...],"points":[[...],...],"weights":[...]?}`
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct BsplineJson {
    /// Degree per parameter direction.
    pub degree: Vec<usize>,
    /// One full knot vector per direction.
    pub knots: Vec<Vec<Num>>,
    /// Control points, row-major as for tensor nets.
    pub points: Vec<Vec<Num>>,
    /// Weights (rational only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<Num>>,
}

/// `{"type":"triangle","degree":n,"domain":[[x1,y1],[x2,y2],[x3,y3]]?,"points":[[...],...],"weights":[...]?}`
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct TriangleJson {
    /// The degree n.
    pub degree: usize,
    /// The domain triangle (P1, P2, P3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<Vec<Vec<Num>>>,
    /// Ordinates in the order of docs/FORMATS.md §3.2; a scalar ordinate may be written `[z]` or `z`.
    pub points: Vec<OrdinateJson>,
    /// Weights (rational only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<Num>>,
}

/// A triangle ordinate: a bare number (functional patch) or a coordinate list.
///
/// Deserialised by hand rather than as an untagged enum, so that a bad coordinate is reported
/// at its own path (`points[4][1]: ...`) instead of "did not match any variant".
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum OrdinateJson {
    /// A scalar ordinate.
    Scalar(Num),
    /// A point.
    Point(Vec<Num>),
}

impl OrdinateJson {
    /// The coordinates (a scalar is a 1-vector).
    pub fn coords(&self) -> Vec<Num> {
        match self {
            OrdinateJson::Scalar(x) => vec![x.clone()],
            OrdinateJson::Point(v) => v.clone(),
        }
    }
}

/// Any geometric object of docs/FORMATS.md §4, tagged by `"type"`.
///
/// Deserialised by hand (not by serde's internally tagged derive, which buffers the object and
/// so loses the position of an error inside it): a type error names the field inside the
/// object, e.g. `surfaces[0].object.points[3][1]: invalid type: boolean ...`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum ObjectJson {
    /// A (rational) tensor-product Bézier net.
    Tensor(TensorJson),
    /// A (rational) tensor-product B-spline.
    Bspline(BsplineJson),
    /// A (rational) Bézier triangle.
    Triangle(TriangleJson),
}

impl<'de> Deserialize<'de> for OrdinateJson {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = OrdinateJson;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, an exact-number string, or a list of numbers")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<OrdinateJson, E> {
                Ok(OrdinateJson::Scalar(Num::Float(v)))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<OrdinateJson, E> {
                Ok(OrdinateJson::Scalar(Num::Float(v as f64)))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<OrdinateJson, E> {
                Ok(OrdinateJson::Scalar(Num::Float(v as f64)))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<OrdinateJson, E> {
                Num::parse_exact(v)
                    .map(|q| OrdinateJson::Scalar(Num::Exact(q)))
                    .map_err(|e| E::custom(e.0))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<OrdinateJson, A::Error> {
                let mut v = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(16));
                while let Some(x) = seq.next_element::<Num>()? {
                    v.push(x);
                }
                Ok(OrdinateJson::Point(v))
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for ObjectJson {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error as _;
        let value = serde_json::Value::deserialize(d)?;
        ObjectJson::from_value(value).map_err(|e| D::Error::custom(e.0))
    }
}

impl ObjectJson {
    /// The object from a JSON value, dispatching on `"type"`. An error inside the object starts
    /// with its path relative to the object (`.points[3][1]: ...`), which [`from_value_at`]
    /// and [`parse`] join to the path of the object itself.
    fn from_value(value: serde_json::Value) -> Result<ObjectJson, FormatError> {
        let ty = match &value {
            serde_json::Value::Object(m) => match m.get("type") {
                None => return Err(FormatError("missing field `type`".into())),
                Some(serde_json::Value::String(s)) => s.clone(),
                Some(other) => {
                    return Err(FormatError(format!(
                        ".type: expected \"tensor\", \"bspline\" or \"triangle\", found {}",
                        json_kind(other)
                    )));
                }
            },
            other => {
                return Err(FormatError(format!(
                    "invalid type: {}, expected an object with \"type\": \"tensor\", \
                     \"bspline\" or \"triangle\"",
                    json_kind(other)
                )));
            }
        };
        let nested =
            |e: serde_path_to_error::Error<serde_json::Error>| FormatError(nested_message(&e));
        match ty.as_str() {
            "tensor" => serde_path_to_error::deserialize(value)
                .map(ObjectJson::Tensor)
                .map_err(nested),
            "bspline" => serde_path_to_error::deserialize(value)
                .map(ObjectJson::Bspline)
                .map_err(nested),
            "triangle" => serde_path_to_error::deserialize(value)
                .map(ObjectJson::Triangle)
                .map_err(nested),
            other => Err(FormatError(format!(
                ".type: unknown variant `{other}`, expected one of `tensor`, `bspline`, \
                 `triangle`"
            ))),
        }
    }
}

/// A short description of a JSON value for messages ("boolean `true`", "a list", ...).
fn json_kind(v: &serde_json::Value) -> String {
    use serde_json::Value::*;
    match v {
        Null => "null".into(),
        Bool(b) => format!("boolean `{b}`"),
        Number(n) => format!("number `{n}`"),
        String(s) if s.chars().count() <= 40 => format!("string {s:?}"),
        String(_) => "a string".into(),
        Array(_) => "a list".into(),
        Object(_) => "an object".into(),
    }
}

/// The path of a deserialisation error as written in messages: `surfaces[0].object.points[3]`
/// (empty at the top level).
fn path_string(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut s = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => s.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(key);
            }
            Segment::Unknown => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push('?');
            }
        }
    }
    s
}

/// Joins the path of a field to a message that may itself start with a path relative to that
/// field (`.points[3]: ...` from inside an [`ObjectJson`]).
fn join_path(path: &str, msg: &str) -> String {
    if let Some(rest) = msg.strip_prefix(SHAPE_MARK) {
        if path.is_empty() {
            format!("the input {rest}")
        } else {
            format!("{path} {rest}")
        }
    } else if msg.starts_with(['.', '[']) {
        if path.is_empty() {
            msg.trim_start_matches('.').to_string()
        } else {
            format!("{path}{msg}")
        }
    } else if path.is_empty() {
        msg.to_string()
    } else {
        format!("{path}: {msg}")
    }
}

/// The message of an error inside an [`ObjectJson`]: relative path first (`.points[3][1]: ...`).
fn nested_message(e: &serde_path_to_error::Error<serde_json::Error>) -> String {
    let path = path_string(e.path());
    let msg = e.inner().to_string();
    if path.is_empty() {
        msg
    } else {
        join_path(&format!(".{path}"), &msg)
    }
}

/// The message of a deserialisation error with its field path, under `what` (a prefix such as
/// `"outer"`, or `""`). Syntax errors (not JSON at all) say "invalid JSON"; type errors start
/// with the path: `what.points[3][1]: invalid type: ...`.
fn path_message(what: &str, e: &serde_path_to_error::Error<serde_json::Error>) -> String {
    use serde_json::error::Category;
    if matches!(
        e.inner().classify(),
        Category::Syntax | Category::Eof | Category::Io
    ) {
        return format!("invalid JSON: {}", e.inner());
    }
    let mut path = what.to_string();
    let rel = path_string(e.path());
    if !rel.is_empty() {
        if !path.is_empty() && !rel.starts_with('[') {
            path.push('.');
        }
        path.push_str(&rel);
    }
    let msg = e.inner().to_string();
    if path.is_empty() && !msg.starts_with(['.', '[']) && !msg.starts_with(SHAPE_MARK) {
        format!("invalid input: {msg}")
    } else {
        join_path(&path, &msg)
    }
}

/// Deserialises `T` from a JSON value; a type error names the field path under `what`
/// (`from_value_at::<ObjectJson>("outer", v)` → `outer.points[3][1]: invalid type: ...`).
pub fn from_value_at<T: serde::de::DeserializeOwned>(
    what: &str,
    value: serde_json::Value,
) -> Result<T, FormatError> {
    serde_path_to_error::deserialize(value).map_err(|e| FormatError(path_message(what, &e)))
}

/// Parses JSON text into `T`. Text that is not JSON gives "invalid JSON: ... at line L column
/// C"; a field of the wrong type or a missing field gives its path, e.g.
/// `patch.points[3][1]: invalid type: boolean `true`, expected ...`.
pub fn parse<T: for<'de> Deserialize<'de>>(text: &str) -> Result<T, FormatError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value: T =
        serde_path_to_error::deserialize(&mut de).map_err(|e| FormatError(path_message("", &e)))?;
    de.end().map_err(FormatError::from)?;
    Ok(value)
}

/// Parses a test function (`"source"` of `clough-tocher` and of triangulations in a scene):
/// `"franke"` (Franke's function) or `{"terms": [[c, i, j], ...]}` (Σ c·xⁱ·yʲ).
pub fn parse_source(
    v: &serde_json::Value,
) -> Result<blossom::triangle::scattered::Source, FormatError> {
    use blossom::triangle::scattered::Source;
    use serde_json::Value;
    match v {
        Value::String(s) if s == "franke" => Ok(Source::Franke),
        Value::Object(o) => {
            let terms = o.get("terms").and_then(Value::as_array).ok_or_else(|| {
                FormatError("source: expected {\"terms\": [[c, i, j], ...]}".into())
            })?;
            let mut out = Vec::with_capacity(terms.len());
            for (k, t) in terms.iter().enumerate() {
                let bad = || FormatError(format!("source.terms[{k}]: expected [c, i, j]"));
                let a = t.as_array().filter(|a| a.len() == 3).ok_or_else(bad)?;
                let c: Num = serde_json::from_value(a[0].clone()).map_err(|_| bad())?;
                let c = c.to_f64();
                let i = a[1].as_u64().ok_or_else(bad)?;
                let j = a[2].as_u64().ok_or_else(bad)?;
                if !c.is_finite() || i > 64 || j > 64 {
                    return Err(FormatError(format!(
                        "source.terms[{k}]: coefficient must be finite and exponents at most 64"
                    )));
                }
                out.push((c, i as u32, j as u32));
            }
            Ok(Source::Polynomial(out))
        }
        other => Err(FormatError(format!(
            "source must be \"franke\" or {{\"terms\": [[c, i, j], ...]}}, got {other}"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_numbers() {
        let q = |s: &str| Num::parse_exact(s).unwrap();
        let r = |a: i64, b: i64| BigRational::new(a.into(), b.into());
        assert_eq!(q("2.4"), r(12, 5));
        assert_eq!(q("12/5"), r(12, 5));
        assert_eq!(q("-3"), r(-3, 1));
        assert_eq!(q("1e-3"), r(1, 1000));
        assert_eq!(q("-.5"), r(-1, 2));
        assert_eq!(q("2.5E2"), r(250, 1));
        assert!(Num::parse_exact("abc").is_err());
        assert!(Num::parse_exact("1/0").is_err());
        assert!(Num::parse_exact("").is_err());
        // A float 2.4 is not 12/5.
        assert_ne!(Num::Float(2.4).to_rational().unwrap(), r(12, 5));
        assert_eq!(Num::Exact(r(12, 5)).to_f64(), 2.4);
    }

    #[test]
    fn objects_parse_with_named_errors() {
        let t: ObjectJson =
            parse(r#"{"type":"tensor","degree":[1],"points":[[0,"1/2"],[1,1]],"extra":5}"#)
                .unwrap();
        match t {
            ObjectJson::Tensor(t) => assert_eq!(
                t.points[0][1],
                Num::Exact(BigRational::new(1.into(), 2.into()))
            ),
            _ => panic!("wrong type"),
        }
        let e = parse::<ObjectJson>(r#"{"type":"tensor","points":[]}"#).unwrap_err();
        assert!(e.0.contains("degree"), "{e}");
        let tri: ObjectJson =
            parse(r#"{"type":"triangle","degree":1,"points":[1,[2],3]}"#).unwrap();
        assert!(matches!(tri, ObjectJson::Triangle(_)));
        // Type errors name the field path, also inside a tagged object and a triangle ordinate.
        let e = parse::<ObjectJson>(r#"{"type":"tensor","degree":[1],"points":[[0,0],[1,true]]}"#)
            .unwrap_err();
        assert!(
            e.0.starts_with("points[1][1]: invalid type: boolean"),
            "{e}"
        );
        let v: serde_json::Value =
            serde_json::from_str(r#"{"type":"triangle","degree":1,"points":[0,[1,"x"],2]}"#)
                .unwrap();
        let e = from_value_at::<ObjectJson>("outer", v).unwrap_err();
        assert!(
            e.0.starts_with("outer.points[1][1]: \"x\" is not a number"),
            "{e}"
        );
        let e = parse::<Vec<ObjectJson>>(r#"[{"type":"tensor","degree":[1],"points":[]}, 5]"#)
            .unwrap_err();
        assert!(e.0.starts_with("[1]: invalid type: number `5`"), "{e}");
        let e = parse::<ObjectJson>(r#"{"type":"tensor","#).unwrap_err();
        assert!(e.0.starts_with("invalid JSON: EOF"), "{e}");
        assert!(
            rows_f64("points", &[vec![Num::Float(1.0)]], Some(2))
                .unwrap_err()
                .0
                .contains("points[0]")
        );
    }

    #[test]
    fn triangle_indices_report_their_count() {
        let t: Vec<TriangleIndices> = parse("[[0, 1, 2], [3, 4, 5]]").unwrap();
        assert_eq!(
            t,
            vec![TriangleIndices([0, 1, 2]), TriangleIndices([3, 4, 5])]
        );
        // Valid JSON with a list of the wrong length is a shape error, not a syntax error.
        for (text, want) in [
            (
                "[[0, 1, 2], [0, 1, 2, 3]]",
                "[1] has 4 indices; a triangle has 3",
            ),
            ("[[0, 1]]", "[0] has 2 indices; a triangle has 3"),
            ("[[7]]", "[0] has 1 index; a triangle has 3"),
            ("[[]]", "[0] has 0 indices; a triangle has 3"),
        ] {
            let e = parse::<Vec<TriangleIndices>>(text).unwrap_err().0;
            assert!(e.starts_with(want), "{text}: {e}");
            assert!(!e.contains("invalid JSON") && !e.contains('\u{1}'), "{e}");
        }
        let e = parse::<TriangleIndices>("[0, 1, 2, 3, 4]").unwrap_err().0;
        assert!(
            e.starts_with("the input has 5 indices; a triangle has 3"),
            "{e}"
        );
        // Entries keep their own paths; a JSON value (no positions) gives the same message.
        let e = parse::<Vec<TriangleIndices>>("[[0, 1, true]]")
            .unwrap_err()
            .0;
        assert!(e.starts_with("[0][2]: invalid type: boolean"), "{e}");
        let v: serde_json::Value = serde_json::from_str("[[0, 1, 2, 3]]").unwrap();
        let e = from_value_at::<Vec<TriangleIndices>>("triangles", v)
            .unwrap_err()
            .0;
        assert_eq!(e, "triangles[0] has 4 indices; a triangle has 3");
        let e = parse::<Vec<TriangleIndices>>("[5]").unwrap_err().0;
        assert!(e.contains("expected a list of 3 vertex indices"), "{e}");
    }
}
