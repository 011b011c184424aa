//! IGES 5.3 writer and B-spline reader: entity 128 (rational B-spline surface) and entity 126
//! (rational B-spline curve), IGES 5.3 §4.23 and §4.24.
//!
//! The file is fixed-format, 80 columns: Start (S), Global (G), Directory Entry (D, two lines
//! of ten 8-column fields per entity), Parameter Data (P, columns 1–64, the entity's DE
//! pointer in 66–72) and Terminate (T) sections, each line ending in its section letter
//! (column 73) and sequence number (74–80). Entity 128 lists knots S(−M1)…S(N1+M1),
//! T(−M2)…T(N2+M2), then weights and control points with the **first index (u) fastest**,
//! then the parameter range; entity 126 likewise for one direction, then the range and a
//! normal (zero: the curve is not declared planar). PROP3 is 1 for a polynomial piece (all
//! weights 1) and 0 for a rational one. Reals are the shortest round-trip decimals with `D`
//! exponents (double precision) where an exponent is needed ([`super::real`]).

use super::{CadCurve, CadError, CadModel, CadSurface, real};
use blossom::glam::DVec3;

fn r(x: f64) -> String {
    real(x, 'D')
}

/// An IGES Hollerith string `nHtext` (ASCII only; other characters become `?`).
fn hollerith(s: &str) -> String {
    let t: String = s
        .chars()
        .map(|c| if (' '..='~').contains(&c) { c } else { '?' })
        .collect();
    format!("{}H{t}", t.len())
}

/// Lines of one section: `fields` packed into `width` columns, never splitting a field,
/// each line padded and ended by `tail(seq)`.
fn pack(fields: &[String], width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for f in fields {
        if !cur.is_empty() && cur.len() + f.len() > width {
            lines.push(std::mem::take(&mut cur));
        }
        // A field longer than a line (a long Hollerith string) is split where it must be.
        let mut f = f.as_str();
        while f.len() > width {
            let (a, b) = f.split_at(width);
            lines.push(a.to_string());
            f = b;
        }
        cur.push_str(f);
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

fn line(data: &str, section: char, seq: usize) -> String {
    format!("{data:<72}{section}{seq:>7}\n")
}

/// One entity's parameters (type number first), written with `,` and ending in `;`.
fn params(values: Vec<String>) -> Vec<String> {
    let n = values.len();
    values
        .into_iter()
        .enumerate()
        .map(|(i, v)| v + if i + 1 == n { ";" } else { "," })
        .collect()
}

fn surface_params(s: &CadSurface) -> Vec<String> {
    let (nu, nv) = s.counts();
    let [p, q] = s.degree;
    let rational = s.weights.is_some();
    let mut v = vec![
        "128".to_string(),
        (nu - 1).to_string(),
        (nv - 1).to_string(),
        p.to_string(),
        q.to_string(),
        "0".into(),
        "0".into(),
        if rational { "0" } else { "1" }.into(),
        "0".into(),
        "0".into(),
    ];
    v.extend(s.knots[0].iter().map(|x| r(*x)));
    v.extend(s.knots[1].iter().map(|x| r(*x)));
    // Weights and points with u fastest: W(0,0), W(1,0), …, W(K1,0), W(0,1), …
    for j in 0..nv {
        for i in 0..nu {
            v.push(r(s.weights.as_ref().map_or(1.0, |w| w[i * nv + j])));
        }
    }
    for j in 0..nv {
        for i in 0..nu {
            let pt = s.points[i * nv + j];
            v.extend([r(pt.x), r(pt.y), r(pt.z)]);
        }
    }
    let [(u0, u1), (v0, v1)] = s.domain();
    v.extend([r(u0), r(u1), r(v0), r(v1)]);
    params(v)
}

fn curve_params(c: &CadCurve) -> Vec<String> {
    let n = c.points.len();
    let planar = c.points.iter().all(|p| p.z == 0.0);
    let mut v = vec![
        "126".to_string(),
        (n - 1).to_string(),
        c.degree.to_string(),
        if planar { "1" } else { "0" }.into(),
        "0".into(),
        if c.weights.is_some() { "0" } else { "1" }.into(),
        "0".into(),
    ];
    v.extend(c.knots.iter().map(|x| r(*x)));
    v.extend((0..n).map(|i| r(c.weights.as_ref().map_or(1.0, |w| w[i]))));
    for p in &c.points {
        v.extend([r(p.x), r(p.y), r(p.z)]);
    }
    let (t0, t1) = c.domain();
    v.extend([r(t0), r(t1)]);
    // The unit normal of the curve's plane when planar (z = 0: the z axis), else zeros.
    let nz = if planar { "1." } else { "0." };
    v.extend(["0.".to_string(), "0.".to_string(), nz.to_string()]);
    params(v)
}

fn finite(what: &str, xs: impl IntoIterator<Item = f64>) -> Result<(), CadError> {
    match xs.into_iter().find(|x| !x.is_finite()) {
        Some(x) => Err(CadError::Compose {
            what: what.to_string(),
            message: format!("the number {x} cannot be written"),
        }),
        None => Ok(()),
    }
}

/// The IGES file of `model`; `file_name` goes into the Global section.
pub fn write(model: &CadModel, file_name: &str) -> Result<String, CadError> {
    let bad = |what: &str, message: String| CadError::Compose {
        what: what.to_string(),
        message,
    };
    let mut entities: Vec<(u32, String, Vec<String>)> = Vec::new();
    for (k, s) in model.surfaces.iter().enumerate() {
        s.check().map_err(|e| bad(&s.name, e))?;
        finite(&s.name, s.knots.iter().flatten().copied())?;
        entities.push((128, format!("SURF{}", k + 1), surface_params(s)));
    }
    for (k, c) in model.curves.iter().enumerate() {
        c.check().map_err(|e| bad(&c.name, e))?;
        entities.push((126, format!("CURVE{}", k + 1), curve_params(c)));
    }
    let bbox = model
        .bounding_box()
        .map_or(0.0, |(lo, hi)| lo.abs().max(hi.abs()).max_element());
    let mut out = String::new();
    let start = pack(
        &["Blossom: exact B-spline geometry (entities 128 and 126).".to_string()],
        72,
    );
    for (i, l) in start.iter().enumerate() {
        out.push_str(&line(l, 'S', i + 1));
    }
    let name = if file_name.is_empty() {
        "blossom"
    } else {
        file_name
    };
    let global: Vec<String> = [
        "1H,".to_string(),
        "1H;".to_string(),
        hollerith(name),
        hollerith(name),
        hollerith("Blossom"),
        hollerith("Blossom"),
        "32".into(),
        "38".into(),
        "6".into(),
        "308".into(),
        "15".into(),
        hollerith(name),
        "1.".into(),
        "2".into(),
        hollerith("MM"),
        "1".into(),
        "1.".into(),
        hollerith("20000101.000000"),
        "1.D-7".into(),
        r(bbox),
        hollerith(""),
        hollerith(""),
        "11".into(),
        "0".into(),
    ]
    .into_iter()
    .collect();
    let global = params(global);
    let glines = pack(&global, 72);
    for (i, l) in glines.iter().enumerate() {
        out.push_str(&line(l, 'G', i + 1));
    }
    // Parameter lines first (the directory needs their positions).
    let mut plines: Vec<(usize, String)> = Vec::new(); // (DE pointer, data)
    let mut directory = Vec::new();
    for (k, (ty, label, fields)) in entities.iter().enumerate() {
        let de = 2 * k + 1;
        let first = plines.len() + 1;
        let lines = pack(fields, 64);
        let count = lines.len();
        plines.extend(lines.into_iter().map(|l| (de, l)));
        directory.push((*ty, first, count, label.clone(), k + 1));
    }
    for (k, (ty, first, count, label, sub)) in directory.iter().enumerate() {
        let d1 = format!(
            "{ty:>8}{first:>8}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}",
            0, 0, 0, 0, 0, 0, "00000000"
        );
        let d2 = format!(
            "{ty:>8}{:>8}{:>8}{count:>8}{:>8}{:>8}{:>8}{label:>8}{sub:>8}",
            0, 0, 0, "", ""
        );
        out.push_str(&line(&d1, 'D', 2 * k + 1));
        out.push_str(&line(&d2, 'D', 2 * k + 2));
    }
    for (i, (de, data)) in plines.iter().enumerate() {
        out.push_str(&line(&format!("{data:<64} {de:>7}"), 'P', i + 1));
    }
    let t = format!(
        "S{:>7}G{:>7}D{:>7}P{:>7}",
        start.len(),
        glines.len(),
        2 * directory.len(),
        plines.len()
    );
    out.push_str(&line(&t, 'T', 1));
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// Reading.

/// What [`read`] found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IgesRead {
    /// The B-spline surfaces (entity 128) and curves (126).
    pub model: CadModel,
    /// Entities that were not read, as `type N (directory entry D)`.
    pub unsupported: Vec<String>,
}

fn perr(location: String, message: impl Into<String>) -> CadError {
    CadError::Parse {
        format: "IGES",
        location,
        message: message.into(),
    }
}

/// Splits parameter data into fields at `,` and `;` (Hollerith strings kept whole).
fn fields(data: &str, pd: char, rd: char) -> Vec<String> {
    let mut out = Vec::new();
    let b: Vec<char> = data.chars().collect();
    let mut i = 0;
    let mut cur = String::new();
    while i < b.len() {
        let c = b[i];
        if c == pd || c == rd {
            out.push(cur.trim().to_string());
            cur.clear();
            if c == rd {
                return out;
            }
            i += 1;
            continue;
        }
        if c == 'H'
            && let Ok(n) = cur.trim().parse::<usize>()
        {
            let end = i.saturating_add(1).saturating_add(n).min(b.len());
            cur = b[i + 1..end].iter().collect();
            i = end;
            continue;
        }
        cur.push(c);
        i += 1;
    }
    if !cur.trim().is_empty() {
        out.push(cur.trim().to_string());
    }
    out
}

struct Fields<'a> {
    f: &'a [String],
    at: usize,
    loc: String,
}

impl Fields<'_> {
    fn next(&mut self, what: &str) -> Result<&str, CadError> {
        let s = self
            .f
            .get(self.at)
            .ok_or_else(|| perr(self.loc.clone(), format!("missing {what}")))?;
        self.at += 1;
        Ok(s)
    }

    fn int(&mut self, what: &str) -> Result<usize, CadError> {
        let s = self.next(what)?.to_string();
        s.parse::<usize>()
            .ok()
            .filter(|&n| n < 1 << 20)
            .ok_or_else(|| perr(self.loc.clone(), format!("{what}: {s:?} is not a count")))
    }

    fn real(&mut self, what: &str) -> Result<f64, CadError> {
        let s = self.next(what)?.to_string();
        super::parse_real(&s)
            .ok_or_else(|| perr(self.loc.clone(), format!("{what}: {s:?} is not a number")))
    }

    fn reals(&mut self, n: usize, what: &str) -> Result<Vec<f64>, CadError> {
        (0..n).map(|_| self.real(what)).collect()
    }
}

fn surface(f: &mut Fields, name: String) -> Result<CadSurface, CadError> {
    let k1 = f.int("K1")?;
    let k2 = f.int("K2")?;
    let m1 = f.int("M1")?;
    let m2 = f.int("M2")?;
    let _closed = (f.int("PROP1")?, f.int("PROP2")?);
    let polynomial = f.int("PROP3")? == 1;
    let _periodic = (f.int("PROP4")?, f.int("PROP5")?);
    let (nu, nv) = (k1 + 1, k2 + 1);
    if nu.saturating_mul(nv) > 1 << 20 {
        return Err(perr(f.loc.clone(), "too many control points"));
    }
    let ku = f.reals(nu + m1 + 1, "knot S")?;
    let kv = f.reals(nv + m2 + 1, "knot T")?;
    let w = f.reals(nu * nv, "weight")?;
    let mut points = vec![DVec3::ZERO; nu * nv];
    let mut weights = vec![1.0; nu * nv];
    for j in 0..nv {
        for i in 0..nu {
            let c = f.reals(3, "control point")?;
            points[i * nv + j] = DVec3::new(c[0], c[1], c[2]);
            weights[i * nv + j] = w[j * nu + i];
        }
    }
    let s = CadSurface {
        name,
        degree: [m1, m2],
        knots: [ku, kv],
        points,
        weights: (!polynomial || weights.iter().any(|&x| x != 1.0)).then_some(weights),
    };
    s.check().map_err(|e| perr(f.loc.clone(), e))?;
    Ok(s)
}

fn curve(f: &mut Fields, name: String) -> Result<CadCurve, CadError> {
    let k = f.int("K")?;
    let m = f.int("M")?;
    let _planar = f.int("PROP1")?;
    let _closed = f.int("PROP2")?;
    let polynomial = f.int("PROP3")? == 1;
    let _periodic = f.int("PROP4")?;
    let n = k + 1;
    let knots = f.reals(n + m + 1, "knot")?;
    let w = f.reals(n, "weight")?;
    let points = (0..n)
        .map(|_| {
            f.reals(3, "control point")
                .map(|c| DVec3::new(c[0], c[1], c[2]))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let c = CadCurve {
        name,
        degree: m,
        knots,
        points,
        weights: (!polynomial || w.iter().any(|&x| x != 1.0)).then_some(w),
    };
    c.check().map_err(|e| perr(f.loc.clone(), e))?;
    Ok(c)
}

/// Reads the entities 128 and 126 of an IGES file (in directory order); other entities are
/// listed in [`IgesRead::unsupported`] (subordinate entities, e.g. a curve that belongs to
/// a trimmed surface, are read like any other).
pub fn read(text: &str) -> Result<IgesRead, CadError> {
    let mut global = String::new();
    let mut dir: Vec<(usize, String)> = Vec::new();
    let mut par: Vec<(usize, String)> = Vec::new();
    for (n, l) in text.lines().enumerate() {
        let l = l.trim_end_matches('\r');
        if l.trim().is_empty() {
            continue;
        }
        let chars: Vec<char> = l.chars().collect();
        if chars.len() < 73 {
            return Err(perr(
                format!("line {}", n + 1),
                format!("{} columns; IGES lines have 80", chars.len()),
            ));
        }
        let data: String = chars[..72].iter().collect();
        match chars[72] {
            'S' | 'T' => {}
            'G' => global.push_str(&data),
            'D' => dir.push((n + 1, data)),
            'P' => par.push((n + 1, data)),
            'C' => {
                return Err(perr(
                    format!("line {}", n + 1),
                    "compressed IGES is not read; save as ASCII fixed format",
                ));
            }
            c => {
                return Err(perr(
                    format!("line {}", n + 1),
                    format!("unknown section '{c}'"),
                ));
            }
        }
    }
    // The delimiters: Global parameters 1 and 2 (`1H,` and `1H;`, or omitted for the
    // defaults).
    let g = global.trim_start();
    let (pd, rest) = match g.strip_prefix("1H").and_then(|r| r.chars().next()) {
        Some(c) => (c, &g[2 + c.len_utf8()..]),
        None => (',', g),
    };
    let rest = rest.trim_start();
    let rest = rest.strip_prefix(pd).unwrap_or(rest).trim_start();
    let rd = rest
        .strip_prefix("1H")
        .and_then(|r| r.chars().next())
        .unwrap_or(';');
    if !dir.len().is_multiple_of(2) {
        return Err(perr(
            "directory".into(),
            "the directory has an odd number of lines",
        ));
    }
    let mut out = IgesRead::default();
    for (k, pair) in dir.chunks_exact(2).enumerate() {
        let de = 2 * k + 1;
        let loc = format!("directory entry {de} (line {})", pair[0].0);
        let field = |l: &str, i: usize| l.get(i * 8..i * 8 + 8).unwrap_or("").trim().to_string();
        let ty: usize = field(&pair[0].1, 0)
            .parse()
            .map_err(|_| perr(loc.clone(), "bad entity type"))?;
        let first: usize = field(&pair[0].1, 1)
            .parse()
            .map_err(|_| perr(loc.clone(), "bad parameter data pointer"))?;
        let count: usize = field(&pair[1].1, 3)
            .parse()
            .map_err(|_| perr(loc.clone(), "bad parameter line count"))?;
        let label = field(&pair[1].1, 7);
        if ty != 128 && ty != 126 {
            if ty != 0 {
                out.unsupported.push(format!("type {ty} ({loc})"));
            }
            continue;
        }
        let end = first.checked_add(count).map(|e| e - 1);
        let Some(end) = end.filter(|&e| first > 0 && e <= par.len()) else {
            return Err(perr(loc, "the parameter data pointer is out of range"));
        };
        let data: String = par[first - 1..end]
            .iter()
            .map(|(_, l)| l.get(..64).unwrap_or(l).to_string())
            .collect();
        let fs = fields(&data, pd, rd);
        let loc = format!("entity {ty}, {loc}");
        let mut f = Fields { f: &fs, at: 0, loc };
        let t = f.int("entity type")?;
        if t != ty {
            return Err(perr(
                f.loc.clone(),
                format!("parameter data is of type {t}"),
            ));
        }
        if ty == 128 {
            out.model.surfaces.push(surface(&mut f, label)?);
        } else {
            out.model.curves.push(curve(&mut f, label)?);
        }
    }
    Ok(out)
}
