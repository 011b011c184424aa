//! STEP (ISO 10303-21 physical file, application protocol 214) writer and B-spline reader.
//!
//! Every surface is a `B_SPLINE_SURFACE_WITH_KNOTS` (ISO 10303-42 §4.4.2: degrees, the
//! control points `control_points_list[i][j]` with i along u, the distinct knots and their
//! multiplicities), a rational one the complex entity `(BOUNDED_SURFACE() B_SPLINE_SURFACE(…)
//! B_SPLINE_SURFACE_WITH_KNOTS(…) GEOMETRIC_REPRESENTATION_ITEM() RATIONAL_B_SPLINE_SURFACE(…)
//! REPRESENTATION_ITEM(…) SURFACE())`; curves likewise with `B_SPLINE_CURVE_WITH_KNOTS` and
//! `RATIONAL_B_SPLINE_CURVE`. All of them are the items of one `GEOMETRIC_SET` in a
//! `GEOMETRICALLY_BOUNDED_SURFACE_SHAPE_REPRESENTATION` of one product, in millimetres (the
//! scene's units are taken as millimetres). Reals are the shortest round-trip decimals
//! ([`super::real`]), so [`read`] gives back the same control points bit for bit.

use super::bspline::{expand_knots, multiplicities};
use super::{CadCurve, CadError, CadModel, CadSurface, real};
use blossom::glam::DVec3;
use std::collections::BTreeMap;
use std::fmt::Write;

/// A STEP string literal: `'` doubled, `\` doubled, characters outside printable ASCII as
/// `\X2\hhhh\X0\` (UTF-16, ISO 10303-21 §7.3.3).
pub fn string_literal(s: &str) -> String {
    let mut out = String::from("'");
    for c in s.chars() {
        match c {
            '\'' => out.push_str("''"),
            '\\' => out.push_str("\\\\"),
            ' '..='~' => out.push(c),
            _ => {
                let mut buf = [0u16; 2];
                out.push_str("\\X2\\");
                for u in c.encode_utf16(&mut buf) {
                    let _ = write!(out, "{u:04X}");
                }
                out.push_str("\\X0\\");
            }
        }
    }
    out.push('\'');
    out
}

fn r(x: f64) -> String {
    real(x, 'E')
}

fn list<T>(items: impl IntoIterator<Item = T>, f: impl Fn(T) -> String) -> String {
    let v: Vec<String> = items.into_iter().map(f).collect();
    format!("({})", v.join(","))
}

struct Writer {
    out: String,
    next: usize,
}

impl Writer {
    fn entity(&mut self, body: &str) -> usize {
        let id = self.next;
        self.next += 1;
        let _ = writeln!(self.out, "#{id}={body};");
        id
    }

    fn point(&mut self, p: DVec3) -> usize {
        self.entity(&format!(
            "CARTESIAN_POINT('',({},{},{}))",
            r(p.x),
            r(p.y),
            r(p.z)
        ))
    }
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

fn check_surface(s: &CadSurface) -> Result<(), CadError> {
    s.check().map_err(|message| CadError::Compose {
        what: s.name.clone(),
        message,
    })?;
    finite(&s.name, s.knots.iter().flatten().copied())
}

fn check_curve(c: &CadCurve) -> Result<(), CadError> {
    c.check().map_err(|message| CadError::Compose {
        what: c.name.clone(),
        message,
    })
}

/// The STEP file of `model`; `file_name` goes into the header's `FILE_NAME`.
pub fn write(model: &CadModel, file_name: &str) -> Result<String, CadError> {
    let mut w = Writer {
        out: String::new(),
        next: 1,
    };
    let _ = write!(
        w.out,
        "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('Blossom: exact B-spline geometry'),'2;1');\n\
         FILE_NAME({},'',(''),(''),'Blossom','Blossom','');\n\
         FILE_SCHEMA(('AUTOMOTIVE_DESIGN {{ 1 0 10303 214 1 1 1 1 }}'));\nENDSEC;\nDATA;\n",
        string_literal(file_name)
    );
    let app =
        w.entity("APPLICATION_CONTEXT('core data for automotive mechanical design processes')");
    w.entity(&format!(
        "APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#{app})"
    ));
    let pc = w.entity(&format!("PRODUCT_CONTEXT('',#{app},'mechanical')"));
    let pdc = w.entity(&format!(
        "PRODUCT_DEFINITION_CONTEXT('part definition',#{app},'design')"
    ));
    let product = w.entity(&format!(
        "PRODUCT({0},{0},'',(#{pc}))",
        string_literal(if file_name.is_empty() {
            "blossom"
        } else {
            file_name
        })
    ));
    let pdf = w.entity(&format!("PRODUCT_DEFINITION_FORMATION('','',#{product})"));
    let pd = w.entity(&format!("PRODUCT_DEFINITION('design','',#{pdf},#{pdc})"));
    let pds = w.entity(&format!("PRODUCT_DEFINITION_SHAPE('','',#{pd})"));
    let mm = w.entity("(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.))");
    let rad = w.entity("(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.))");
    let sr = w.entity("(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT())");
    let unc = w.entity(&format!(
        "UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#{mm},'distance_accuracy_value',\
         'confusion accuracy')"
    ));
    let ctx = w.entity(&format!(
        "(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{unc}))\
         GLOBAL_UNIT_ASSIGNED_CONTEXT((#{mm},#{rad},#{sr}))REPRESENTATION_CONTEXT('',''))"
    ));
    let mut items = Vec::new();
    for s in &model.surfaces {
        check_surface(s)?;
        let (nu, nv) = s.counts();
        let ids: Vec<usize> = s.points.iter().map(|p| w.point(*p)).collect();
        let rows = list(0..nu, |i| {
            list(&ids[i * nv..(i + 1) * nv], |id| format!("#{id}"))
        });
        let (ku, mu) = multiplicities(&s.knots[0]);
        let (kv, mv) = multiplicities(&s.knots[1]);
        let ints = |m: &[usize]| list(m, |x| x.to_string());
        let reals = |k: &[f64]| list(k, |x| r(*x));
        let [p, q] = s.degree;
        let knots = format!(
            "{},{},{},{},.UNSPECIFIED.",
            ints(&mu),
            ints(&mv),
            reals(&ku),
            reals(&kv)
        );
        let name = string_literal(&s.name);
        let id = match &s.weights {
            None => w.entity(&format!(
                "B_SPLINE_SURFACE_WITH_KNOTS({name},{p},{q},{rows},.UNSPECIFIED.,.F.,.F.,.F.,\
                 {knots})"
            )),
            Some(wt) => {
                let wrows = list(0..nu, |i| list(&wt[i * nv..(i + 1) * nv], |x| r(*x)));
                w.entity(&format!(
                    "(BOUNDED_SURFACE()B_SPLINE_SURFACE({p},{q},{rows},.UNSPECIFIED.,.F.,.F.,\
                     .F.)B_SPLINE_SURFACE_WITH_KNOTS({knots})GEOMETRIC_REPRESENTATION_ITEM()\
                     RATIONAL_B_SPLINE_SURFACE({wrows})REPRESENTATION_ITEM({name})SURFACE())"
                ))
            }
        };
        items.push(id);
    }
    for c in &model.curves {
        check_curve(c)?;
        let ids: Vec<usize> = c.points.iter().map(|p| w.point(*p)).collect();
        let pts = list(&ids, |id| format!("#{id}"));
        let (k, m) = multiplicities(&c.knots);
        let knots = format!(
            "{},{},.UNSPECIFIED.",
            list(&m, |x| x.to_string()),
            list(&k, |x| r(*x))
        );
        let (p, name) = (c.degree, string_literal(&c.name));
        let id = match &c.weights {
            None => w.entity(&format!(
                "B_SPLINE_CURVE_WITH_KNOTS({name},{p},{pts},.UNSPECIFIED.,.F.,.F.,{knots})"
            )),
            Some(wt) => w.entity(&format!(
                "(BOUNDED_CURVE()B_SPLINE_CURVE({p},{pts},.UNSPECIFIED.,.F.,.F.)\
                 B_SPLINE_CURVE_WITH_KNOTS({knots})CURVE()GEOMETRIC_REPRESENTATION_ITEM()\
                 RATIONAL_B_SPLINE_CURVE({})REPRESENTATION_ITEM({name}))",
                list(wt, |x| r(*x))
            )),
        };
        items.push(id);
    }
    let set = w.entity(&format!(
        "GEOMETRIC_SET('',{})",
        list(&items, |id| format!("#{id}"))
    ));
    let rep = w.entity(&format!(
        "GEOMETRICALLY_BOUNDED_SURFACE_SHAPE_REPRESENTATION('',(#{set}),#{ctx})"
    ));
    w.entity(&format!("SHAPE_DEFINITION_REPRESENTATION(#{pds},#{rep})"));
    w.out.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
    Ok(w.out)
}

// ---------------------------------------------------------------------------------------
// Reading.

/// A parameter of an entity instance.
#[derive(Debug, Clone, PartialEq)]
enum Param {
    Ref(u64),
    Num(f64, bool),
    Str(String),
    Enum(String),
    Unset,
    List(Vec<Param>),
    Typed(String, Vec<Param>),
}

/// One entity instance: its partial entities (one for a simple instance) and its line.
struct Instance {
    line: usize,
    parts: Vec<(String, Vec<Param>)>,
}

struct Lexer<'a> {
    s: &'a [u8],
    i: usize,
    line: usize,
}

fn perr(line: usize, message: impl Into<String>) -> CadError {
    CadError::Parse {
        format: "STEP",
        location: format!("line {line}"),
        message: message.into(),
    }
}

impl Lexer<'_> {
    fn skip(&mut self) -> Result<(), CadError> {
        loop {
            match self.s.get(self.i) {
                Some(b'\n') => {
                    self.line += 1;
                    self.i += 1;
                }
                Some(c) if c.is_ascii_whitespace() => self.i += 1,
                Some(b'/') if self.s.get(self.i + 1) == Some(&b'*') => {
                    let start = self.line;
                    self.i += 2;
                    loop {
                        match self.s.get(self.i) {
                            None => return Err(perr(start, "unterminated comment")),
                            Some(b'*') if self.s.get(self.i + 1) == Some(&b'/') => {
                                self.i += 2;
                                break;
                            }
                            Some(b'\n') => {
                                self.line += 1;
                                self.i += 1;
                            }
                            _ => self.i += 1,
                        }
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    fn peek(&mut self) -> Result<Option<u8>, CadError> {
        self.skip()?;
        Ok(self.s.get(self.i).copied())
    }

    fn expect(&mut self, c: u8) -> Result<(), CadError> {
        match self.peek()? {
            Some(x) if x == c => {
                self.i += 1;
                Ok(())
            }
            Some(x) => Err(perr(
                self.line,
                format!("expected '{}', found '{}'", c as char, x as char),
            )),
            None => Err(perr(
                self.line,
                format!("expected '{}', found the end", c as char),
            )),
        }
    }

    fn word(&mut self) -> String {
        let start = self.i;
        while let Some(c) = self.s.get(self.i) {
            if c.is_ascii_alphanumeric() || *c == b'_' || *c == b'-' {
                self.i += 1;
            } else {
                break;
            }
        }
        String::from_utf8_lossy(&self.s[start..self.i]).to_ascii_uppercase()
    }

    fn string(&mut self) -> Result<String, CadError> {
        let start = self.line;
        self.i += 1;
        let mut raw = Vec::new();
        loop {
            match self.s.get(self.i) {
                None => return Err(perr(start, "unterminated string")),
                Some(b'\'') if self.s.get(self.i + 1) == Some(&b'\'') => {
                    raw.push(b'\'');
                    self.i += 2;
                }
                Some(b'\'') => {
                    self.i += 1;
                    break;
                }
                Some(&c) => {
                    if c == b'\n' {
                        self.line += 1;
                    } else {
                        raw.push(c);
                    }
                    self.i += 1;
                }
            }
        }
        Ok(decode_string(&String::from_utf8_lossy(&raw)))
    }

    fn param(&mut self) -> Result<Param, CadError> {
        let line = self.line;
        match self.peek()? {
            Some(b'#') => {
                self.i += 1;
                let w = self.word();
                w.parse()
                    .map(Param::Ref)
                    .map_err(|_| perr(line, format!("bad reference #{w}")))
            }
            Some(b'\'') => self.string().map(Param::Str),
            Some(b'.')
                if self
                    .s
                    .get(self.i + 1)
                    .is_some_and(|c| c.is_ascii_alphabetic()) =>
            {
                self.i += 1;
                let w = self.word();
                self.expect(b'.')?;
                Ok(Param::Enum(w))
            }
            Some(b'$') | Some(b'*') => {
                self.i += 1;
                Ok(Param::Unset)
            }
            Some(b'(') => self.list().map(Param::List),
            Some(c) if c.is_ascii_digit() || c == b'-' || c == b'+' || c == b'.' => {
                let start = self.i;
                while let Some(c) = self.s.get(self.i) {
                    if c.is_ascii_alphanumeric() || matches!(c, b'.' | b'-' | b'+') {
                        self.i += 1;
                    } else {
                        break;
                    }
                }
                let t = String::from_utf8_lossy(&self.s[start..self.i]).into_owned();
                let x =
                    super::parse_real(&t).ok_or_else(|| perr(line, format!("bad number {t}")))?;
                Ok(Param::Num(x, !t.contains(['.', 'E', 'e'])))
            }
            Some(c) if c.is_ascii_alphabetic() => {
                let name = self.word();
                let args = self.list()?;
                Ok(Param::Typed(name, args))
            }
            Some(c) => Err(perr(line, format!("unexpected '{}'", c as char))),
            None => Err(perr(line, "unexpected end of file")),
        }
    }

    fn list(&mut self) -> Result<Vec<Param>, CadError> {
        self.expect(b'(')?;
        let mut out = Vec::new();
        if self.peek()? == Some(b')') {
            self.i += 1;
            return Ok(out);
        }
        loop {
            out.push(self.param()?);
            match self.peek()? {
                Some(b',') => self.i += 1,
                Some(b')') => {
                    self.i += 1;
                    return Ok(out);
                }
                _ => return Err(perr(self.line, "expected ',' or ')' in a list")),
            }
        }
    }
}

fn decode_string(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(k) = rest.find('\\') {
        out.push_str(&rest[..k]);
        rest = &rest[k..];
        if let Some(r) = rest.strip_prefix("\\\\") {
            out.push('\\');
            rest = r;
        } else if let Some(r) = rest.strip_prefix("\\X2\\") {
            let end = r.find("\\X0\\").unwrap_or(r.len());
            let units: Vec<u16> = r.as_bytes()[..end]
                .chunks(4)
                .filter_map(|c| u16::from_str_radix(std::str::from_utf8(c).ok()?, 16).ok())
                .collect();
            out.push_str(&String::from_utf16_lossy(&units));
            rest = r.get(end + 4..).unwrap_or("");
        } else {
            out.push('\\');
            rest = &rest[1..];
        }
    }
    out.push_str(rest);
    out
}

/// Parses the DATA section into instances by id.
fn instances(text: &str) -> Result<BTreeMap<u64, Instance>, CadError> {
    let start = text
        .find("DATA;")
        .ok_or_else(|| perr(1, "no DATA section: not an ISO 10303-21 file"))?;
    let line0 = text[..start].matches('\n').count() + 1;
    let mut lx = Lexer {
        s: &text.as_bytes()[start + 5..],
        i: 0,
        line: line0,
    };
    let mut out = BTreeMap::new();
    loop {
        match lx.peek()? {
            Some(b'#') => {}
            Some(b'E') => break, // ENDSEC
            Some(c) => return Err(perr(lx.line, format!("unexpected '{}'", c as char))),
            None => return Err(perr(lx.line, "the DATA section has no ENDSEC")),
        }
        let line = lx.line;
        lx.i += 1;
        let w = lx.word();
        let id: u64 = w
            .parse()
            .map_err(|_| perr(line, format!("bad entity name #{w}")))?;
        lx.expect(b'=')?;
        let mut parts = Vec::new();
        if lx.peek()? == Some(b'(') {
            lx.i += 1;
            while lx.peek()? != Some(b')') {
                let name = lx.word();
                if name.is_empty() {
                    return Err(perr(lx.line, format!("#{id}: expected an entity name")));
                }
                parts.push((name, lx.list()?));
            }
            lx.i += 1;
        } else {
            let name = lx.word();
            if name.is_empty() {
                return Err(perr(line, format!("#{id}: expected an entity name")));
            }
            parts.push((name, lx.list()?));
        }
        lx.expect(b';')?;
        if out.insert(id, Instance { line, parts }).is_some() {
            return Err(perr(line, format!("#{id} is defined twice")));
        }
    }
    Ok(out)
}

/// What [`read`] found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepRead {
    /// The B-spline surfaces and curves.
    pub model: CadModel,
    /// Curve and surface entities that were not read, as `TYPE #id (line n)`.
    pub unsupported: Vec<String>,
}

struct Ctx<'a> {
    inst: &'a BTreeMap<u64, Instance>,
    id: u64,
    line: usize,
}

impl Ctx<'_> {
    fn err(&self, message: impl Into<String>) -> CadError {
        CadError::Parse {
            format: "STEP",
            location: format!("entity #{} (line {})", self.id, self.line),
            message: message.into(),
        }
    }

    fn int(&self, p: Option<&Param>, what: &str) -> Result<usize, CadError> {
        match p {
            Some(Param::Num(x, _)) if *x >= 0.0 && x.fract() == 0.0 && *x < 1e9 => Ok(*x as usize),
            _ => Err(self.err(format!("{what}: expected a non-negative integer"))),
        }
    }

    fn list<'p>(&self, p: Option<&'p Param>, what: &str) -> Result<&'p [Param], CadError> {
        match p {
            Some(Param::List(v)) => Ok(v),
            _ => Err(self.err(format!("{what}: expected a list"))),
        }
    }

    fn reals(&self, p: Option<&Param>, what: &str) -> Result<Vec<f64>, CadError> {
        self.list(p, what)?
            .iter()
            .map(|x| match x {
                Param::Num(v, _) => Ok(*v),
                _ => Err(self.err(format!("{what}: expected numbers"))),
            })
            .collect()
    }

    fn ints(&self, p: Option<&Param>, what: &str) -> Result<Vec<usize>, CadError> {
        self.list(p, what)?
            .iter()
            .map(|x| self.int(Some(x), what))
            .collect()
    }

    fn point(&self, p: &Param) -> Result<DVec3, CadError> {
        let Param::Ref(id) = p else {
            return Err(self.err("control points: expected references to CARTESIAN_POINT"));
        };
        let inst = self
            .inst
            .get(id)
            .ok_or_else(|| self.err(format!("control point #{id} is not defined")))?;
        match inst.parts.as_slice() {
            [(name, args)] if name == "CARTESIAN_POINT" => {
                let c = self.reals(args.get(1), &format!("CARTESIAN_POINT #{id}"))?;
                match c.as_slice() {
                    [x, y] => Ok(DVec3::new(*x, *y, 0.0)),
                    [x, y, z] => Ok(DVec3::new(*x, *y, *z)),
                    _ => {
                        Err(self.err(format!("CARTESIAN_POINT #{id} has {} coordinates", c.len())))
                    }
                }
            }
            _ => Err(self.err(format!("control point #{id} is not a CARTESIAN_POINT"))),
        }
    }

    fn knots(
        &self,
        mult: Option<&Param>,
        knots: Option<&Param>,
        what: &str,
    ) -> Result<Vec<f64>, CadError> {
        let m = self.ints(mult, &format!("{what} knot multiplicities"))?;
        let k = self.reals(knots, &format!("{what} knots"))?;
        if m.len() != k.len() {
            return Err(self.err(format!(
                "{what}: {} multiplicities for {} knots",
                m.len(),
                k.len()
            )));
        }
        if m.iter().sum::<usize>() > 1 << 20 {
            return Err(self.err(format!("{what}: too many knots")));
        }
        Ok(expand_knots(&k, &m))
    }
}

fn part<'a>(inst: &'a Instance, name: &str) -> Option<&'a [Param]> {
    inst.parts
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, a)| a.as_slice())
}

fn name_of(p: Option<&Param>) -> String {
    match p {
        Some(Param::Str(s)) => s.clone(),
        _ => String::new(),
    }
}

fn read_surface(c: &Ctx, inst: &Instance) -> Result<Option<CadSurface>, CadError> {
    // Simple instance: (name, p, q, points, form, uc, vc, si, um, vm, uk, vk, spec); complex:
    // B_SPLINE_SURFACE(p, q, points, form, uc, vc, si) + B_SPLINE_SURFACE_WITH_KNOTS(um, vm,
    // uk, vk, spec) [+ RATIONAL_B_SPLINE_SURFACE(weights)] + REPRESENTATION_ITEM(name).
    let (name, base, knots, weights) = match inst.parts.as_slice() {
        [(n, a)] if n == "B_SPLINE_SURFACE_WITH_KNOTS" => (
            name_of(a.first()),
            &a[1.min(a.len())..],
            &a[8.min(a.len())..],
            None,
        ),
        _ => match (
            part(inst, "B_SPLINE_SURFACE"),
            part(inst, "B_SPLINE_SURFACE_WITH_KNOTS"),
        ) {
            (Some(b), Some(k)) => (
                name_of(part(inst, "REPRESENTATION_ITEM").and_then(|a| a.first())),
                b,
                k,
                part(inst, "RATIONAL_B_SPLINE_SURFACE"),
            ),
            _ => return Ok(None),
        },
    };
    let p = c.int(base.first(), "u degree")?;
    let q = c.int(base.get(1), "v degree")?;
    let rows = c.list(base.get(2), "control points")?;
    let mut points = Vec::new();
    let mut nv = None;
    for row in rows {
        let row = c.list(Some(row), "control point row")?;
        if *nv.get_or_insert(row.len()) != row.len() {
            return Err(c.err("control point rows differ in length"));
        }
        for x in row {
            points.push(c.point(x)?);
        }
    }
    let weights = match weights {
        None => None,
        Some(a) => {
            let mut w = Vec::new();
            for row in c.list(a.first(), "weights")? {
                w.extend(c.reals(Some(row), "weights")?);
            }
            Some(w)
        }
    };
    let s = CadSurface {
        name,
        degree: [p, q],
        knots: [
            c.knots(knots.first(), knots.get(2), "u")?,
            c.knots(knots.get(1), knots.get(3), "v")?,
        ],
        points,
        weights,
    };
    s.check().map_err(|e| c.err(e))?;
    Ok(Some(s))
}

fn read_curve(c: &Ctx, inst: &Instance) -> Result<Option<CadCurve>, CadError> {
    let (name, base, knots, weights) = match inst.parts.as_slice() {
        [(n, a)] if n == "B_SPLINE_CURVE_WITH_KNOTS" => (
            name_of(a.first()),
            &a[1.min(a.len())..],
            &a[6.min(a.len())..],
            None,
        ),
        _ => match (
            part(inst, "B_SPLINE_CURVE"),
            part(inst, "B_SPLINE_CURVE_WITH_KNOTS"),
        ) {
            (Some(b), Some(k)) => (
                name_of(part(inst, "REPRESENTATION_ITEM").and_then(|a| a.first())),
                b,
                k,
                part(inst, "RATIONAL_B_SPLINE_CURVE"),
            ),
            _ => return Ok(None),
        },
    };
    let degree = c.int(base.first(), "degree")?;
    let points = c
        .list(base.get(1), "control points")?
        .iter()
        .map(|x| c.point(x))
        .collect::<Result<Vec<_>, _>>()?;
    let weights = match weights {
        None => None,
        Some(a) => Some(c.reals(a.first(), "weights")?),
    };
    let k = CadCurve {
        name,
        degree,
        knots: c.knots(knots.first(), knots.get(1), "curve")?,
        points,
        weights,
    };
    k.check().map_err(|e| c.err(e))?;
    Ok(Some(k))
}

/// Entity types of curves and surfaces that [`read`] does not convert (reported by name).
const GEOMETRY: &[&str] = &[
    "BEZIER_SURFACE",
    "UNIFORM_SURFACE",
    "QUASI_UNIFORM_SURFACE",
    "PLANE",
    "CYLINDRICAL_SURFACE",
    "CONICAL_SURFACE",
    "SPHERICAL_SURFACE",
    "TOROIDAL_SURFACE",
    "SURFACE_OF_REVOLUTION",
    "SURFACE_OF_LINEAR_EXTRUSION",
    "OFFSET_SURFACE",
    "RECTANGULAR_TRIMMED_SURFACE",
    "CURVE_BOUNDED_SURFACE",
    "BEZIER_CURVE",
    "UNIFORM_CURVE",
    "QUASI_UNIFORM_CURVE",
    "LINE",
    "CIRCLE",
    "ELLIPSE",
    "PARABOLA",
    "HYPERBOLA",
    "POLYLINE",
    "TRIMMED_CURVE",
    "COMPOSITE_CURVE",
    "OFFSET_CURVE_3D",
    "SURFACE_CURVE",
    "PCURVE",
];

/// Reads the B-spline surfaces (`B_SPLINE_SURFACE_WITH_KNOTS`, rational too) and curves
/// (`B_SPLINE_CURVE_WITH_KNOTS`, rational too) of a STEP file, in the order of their entity
/// ids; other curve and surface entities are listed in [`StepRead::unsupported`].
pub fn read(text: &str) -> Result<StepRead, CadError> {
    let inst = instances(text)?;
    let mut out = StepRead::default();
    for (&id, i) in &inst {
        let c = Ctx {
            inst: &inst,
            id,
            line: i.line,
        };
        if let Some(s) = read_surface(&c, i)? {
            out.model.surfaces.push(s);
        } else if let Some(k) = read_curve(&c, i)? {
            out.model.curves.push(k);
        } else if let Some((n, _)) = i.parts.iter().find(|(n, _)| GEOMETRY.contains(&n.as_str())) {
            out.unsupported.push(format!("{n} #{id} (line {})", i.line));
        }
    }
    Ok(out)
}
