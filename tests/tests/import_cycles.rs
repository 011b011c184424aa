//! No import cycles between the source files of a crate, and no import from the pictures up
//! to the lessons.
//!
//! The graph: an edge from file A to file B when A's code outside its test module names an
//! item of B through a `crate::`, `super::` or `self::` path (a `use` or a path in the code);
//! a name re-exported by a module (`pub use child::Item`) leads to the file that defines it.
//! Declaring or re-exporting a child module is not an edge. A cycle is a strongly connected
//! set of more than one file. The cycles that are known and not yet broken are listed in
//! [`KNOWN_CYCLES`]; a new cycle fails, and so does a listed one that is gone (take it off the
//! list).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Cycles that exist today, by crate directory and files (relative to its `src/`), sorted.
const KNOWN_CYCLES: &[(&str, &[&str])] = &[
    // The browser's uploads and downloads (wasm32 only) and the file dialogs they serve.
    ("crates/app", &["gui/files.rs", "gui/web.rs"]),
    // `workspace::of` hands out the triangles workspace, which implements `WorkspaceUi`.
    ("crates/app", &["gui/triangles/mod.rs", "gui/workspace.rs"]),
];

/// Files of `picture/` that import from `lesson/` today (the animations of lessons).
const KNOWN_UPWARD: &[&str] = &["picture/animation.rs"];

type Module = Vec<String>;

/// The module path of a file relative to `src/` (`gui/triangles/mod.rs` → gui::triangles).
fn module_of(rel: &str) -> Module {
    let mut parts: Vec<String> = rel
        .trim_end_matches(".rs")
        .split('/')
        .map(String::from)
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("lib" | "main" | "mod")
    ) {
        parts.pop();
    }
    parts
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The code without comments, string and character literals, and from the first
/// `#[cfg(test)]` on.
fn code_of(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    let c: Vec<char> = text.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < c.len() {
        match c[i] {
            '/' if c.get(i + 1) == Some(&'/') => {
                while i < c.len() && c[i] != '\n' {
                    i += 1;
                }
            }
            '/' if c.get(i + 1) == Some(&'*') => {
                i += 2;
                while i + 1 < c.len() && !(c[i] == '*' && c[i + 1] == '/') {
                    i += 1;
                }
                i += 2;
            }
            'r' if c.get(i + 1) == Some(&'#') || c.get(i + 1) == Some(&'"') => {
                // A raw string r"…" or r#"…"#.
                let mut j = i + 1;
                let mut hashes = 0;
                while c.get(j) == Some(&'#') {
                    hashes += 1;
                    j += 1;
                }
                if c.get(j) != Some(&'"')
                    || (i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
                {
                    out.push(c[i]);
                    i += 1;
                    continue;
                }
                j += 1;
                while j < c.len()
                    && !(c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')))
                {
                    j += 1;
                }
                i = j + 1 + hashes;
                out.push_str("\"\"");
            }
            '"' => {
                i += 1;
                while i < c.len() && c[i] != '"' {
                    i += if c[i] == '\\' { 2 } else { 1 };
                }
                i += 1;
                out.push_str("\"\"");
            }
            '\'' if c.get(i + 1) == Some(&'\\') || c.get(i + 2) == Some(&'\'') => {
                // A character literal ('"', '\n'), not a lifetime.
                i += 1;
                while i < c.len() && c[i] != '\'' {
                    i += if c[i] == '\\' { 2 } else { 1 };
                }
                i += 1;
            }
            ch => {
                out.push(ch);
                i += 1;
            }
        }
    }
    out
}

/// The paths of a `use` tree (`a::{b, c::{d, e as f}}` → a::b, a::c::d, a::c::e).
fn expand(tree: &str) -> Vec<String> {
    // Drop the renamings (`e as f`): the path is what is imported.
    let mut words = tree.split_whitespace();
    let mut plain = String::new();
    while let Some(w) = words.next() {
        if w == "as" {
            let alias = words.next().unwrap_or("");
            plain.extend(
                alias
                    .chars()
                    .filter(|c| !(c.is_alphanumeric() || *c == '_')),
            );
        } else {
            plain.push_str(w);
        }
    }
    let tree = plain;
    let mut out = Vec::new();
    fn rec(prefix: &str, s: &str, out: &mut Vec<String>) {
        match s.find('{') {
            Some(open) => {
                let close = s.rfind('}').unwrap_or(s.len());
                let (pre, inner) = (&s[..open], &s[open + 1..close]);
                let mut depth = 0;
                let mut start = 0;
                for (k, ch) in inner.char_indices() {
                    match ch {
                        '{' => depth += 1,
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            rec(&format!("{prefix}{pre}"), &inner[start..k], out);
                            start = k + 1;
                        }
                        _ => {}
                    }
                }
                if start < inner.len() {
                    rec(&format!("{prefix}{pre}"), &inner[start..], out);
                }
            }
            None if !s.is_empty() => out.push(format!("{prefix}{s}")),
            None => {}
        }
    }
    rec("", &tree, &mut out);
    out
}

/// `path` (segments starting with crate, self or super) as an absolute module path from `m`.
fn absolute(m: &Module, segs: &[&str]) -> Module {
    let mut base: Module = match segs.first() {
        Some(&"crate") => Vec::new(),
        _ => m.clone(),
    };
    let mut rest = segs;
    if matches!(rest.first(), Some(&"crate" | &"self")) {
        rest = &rest[1..];
    }
    while rest.first() == Some(&"super") {
        base.pop();
        rest = &rest[1..];
    }
    base.extend(rest.iter().map(|s| s.to_string()));
    base
}

/// The `use` statements of `code` with whether each is `pub` (a re-export).
fn uses(code: &str) -> Vec<(bool, String)> {
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    let mut from = 0;
    while let Some(k) = code[from..].find("use ") {
        let at = from + k;
        from = at + 4;
        let word_start =
            at == 0 || !(bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_');
        if !word_start {
            continue;
        }
        let Some(end) = code[at..].find(';') else {
            break;
        };
        let line_start = code[..at].rfind(['\n', ';', '{', '}']).map_or(0, |p| p + 1);
        let public = code[line_start..at].contains("pub");
        out.push((public, code[at + 4..at + end].to_string()));
        from = at + end;
    }
    out
}

/// Paths written in the code (`crate::a::b`, `super::c`), outside `use` statements.
fn inline_paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    for start in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(k) = code[from..].find(start) {
            let at = from + k;
            from = at + start.len();
            let prev = code[..at].chars().next_back();
            if prev.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                continue;
            }
            let rest = &code[at..];
            let len = rest
                .char_indices()
                .find(|&(_, c)| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .map_or(rest.len(), |(i, _)| i);
            out.push(rest[..len].trim_end_matches(':').to_string());
        }
    }
    out
}

struct Crate {
    files: BTreeMap<Module, String>,
    code: BTreeMap<Module, String>,
    reexports: BTreeMap<Module, BTreeMap<String, Module>>,
}

impl Crate {
    fn read(src: &Path) -> Crate {
        let mut paths = Vec::new();
        rust_files(src, &mut paths);
        let mut files = BTreeMap::new();
        let mut code = BTreeMap::new();
        for p in paths {
            let rel = p
                .strip_prefix(src)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            let m = module_of(&rel);
            code.insert(m.clone(), code_of(&std::fs::read_to_string(&p).unwrap()));
            files.insert(m, rel);
        }
        let mut reexports: BTreeMap<Module, BTreeMap<String, Module>> = BTreeMap::new();
        for (m, c) in &code {
            for (public, tree) in uses(c) {
                if !public {
                    continue;
                }
                for p in expand(&tree) {
                    let mut segs: Vec<&str> = p.split("::").filter(|s| !s.is_empty()).collect();
                    if segs.len() < 2 {
                        continue;
                    }
                    if !matches!(segs[0], "crate" | "self" | "super") {
                        segs.insert(0, "self");
                    }
                    let mut abs = absolute(m, &segs);
                    let Some(item) = abs.pop() else { continue };
                    reexports.entry(m.clone()).or_default().insert(item, abs);
                }
            }
        }
        Crate {
            files,
            code,
            reexports,
        }
    }

    /// The file that defines what `path` names (through re-exports).
    fn resolve(&self, path: &Module, depth: usize) -> Option<Module> {
        if self.files.contains_key(path) {
            return Some(path.clone());
        }
        let (item, mut module) = (path.last()?.clone(), path[..path.len() - 1].to_vec());
        while !module.is_empty() && !self.files.contains_key(&module) {
            module.pop();
        }
        if depth < 4
            && let Some(target) = self.reexports.get(&module).and_then(|r| r.get(&item))
        {
            let mut p = target.clone();
            p.push(item);
            return self.resolve(&p, depth + 1);
        }
        self.files.contains_key(&module).then_some(module)
    }

    fn edges(&self) -> BTreeMap<Module, BTreeSet<Module>> {
        let mut edges: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
        for (m, c) in &self.code {
            let mut paths: Vec<String> = uses(c)
                .into_iter()
                .filter(|(_, t)| {
                    t.starts_with("crate::") || t.starts_with("super::") || t.starts_with("self::")
                })
                .flat_map(|(_, t)| expand(&t))
                .collect();
            paths.extend(inline_paths(c));
            for p in paths {
                let segs: Vec<&str> = p
                    .split("::")
                    .filter(|s| !s.is_empty() && *s != "*")
                    .collect();
                if segs.len() < 2 {
                    continue;
                }
                if let Some(t) = self.resolve(&absolute(m, &segs), 0)
                    && t != *m
                {
                    edges.entry(m.clone()).or_default().insert(t);
                }
            }
        }
        edges
    }
}

/// The strongly connected sets of more than one node (Tarjan).
fn cycles(edges: &BTreeMap<Module, BTreeSet<Module>>) -> Vec<BTreeSet<Module>> {
    struct T<'a> {
        edges: &'a BTreeMap<Module, BTreeSet<Module>>,
        index: BTreeMap<Module, usize>,
        low: BTreeMap<Module, usize>,
        stack: Vec<Module>,
        on: BTreeSet<Module>,
        out: Vec<BTreeSet<Module>>,
    }
    fn visit(t: &mut T, v: &Module) {
        let i = t.index.len();
        t.index.insert(v.clone(), i);
        t.low.insert(v.clone(), i);
        t.stack.push(v.clone());
        t.on.insert(v.clone());
        for w in t.edges.get(v).into_iter().flatten() {
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if t.on.contains(w) {
                let iw = t.index[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = BTreeSet::new();
            while let Some(w) = t.stack.pop() {
                t.on.remove(&w);
                let done = w == *v;
                comp.insert(w);
                if done {
                    break;
                }
            }
            if comp.len() > 1 {
                t.out.push(comp);
            }
        }
    }
    let mut t = T {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in edges.keys() {
        if !t.index.contains_key(v) {
            visit(&mut t, v);
        }
    }
    t.out
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn no_new_import_cycles_between_files_and_the_known_ones_are_still_there() {
    let mut found: BTreeSet<(String, Vec<String>)> = BTreeSet::new();
    for dir in ["crates/core", "crates/render", "crates/app"] {
        let krate = Crate::read(&root().join(dir).join("src"));
        assert!(krate.files.len() > 5, "{dir}: {} files", krate.files.len());
        for c in cycles(&krate.edges()) {
            let files: Vec<String> = c.iter().map(|m| krate.files[m].clone()).collect();
            found.insert((dir.to_string(), files));
        }
    }
    let known: BTreeSet<(String, Vec<String>)> = KNOWN_CYCLES
        .iter()
        .map(|(d, fs)| (d.to_string(), fs.iter().map(|f| f.to_string()).collect()))
        .collect();
    let new: Vec<_> = found.difference(&known).collect();
    let gone: Vec<_> = known.difference(&found).collect();
    assert!(
        new.is_empty() && gone.is_empty(),
        "import cycles between files: new {new:?}; listed in KNOWN_CYCLES but no longer there \
         (take them off the list) {gone:?}"
    );
}

#[test]
fn the_pictures_import_nothing_from_the_lessons_but_the_known_files() {
    let krate = Crate::read(&root().join("crates/app/src"));
    let upward: BTreeSet<String> = krate
        .edges()
        .iter()
        .filter(|(from, to)| {
            from.first().is_some_and(|s| s == "picture")
                && to.iter().any(|t| t.first().is_some_and(|s| s == "lesson"))
        })
        .map(|(from, _)| krate.files[from].clone())
        .collect();
    let known: BTreeSet<String> = KNOWN_UPWARD.iter().map(|s| s.to_string()).collect();
    assert_eq!(upward, known, "files of picture/ that import from lesson/");
}

/// The reader finds what it must: a cycle made on purpose, a re-export followed to its file,
/// a path in the code, and nothing in comments, strings or the test module.
#[test]
fn the_import_graph_reader_sees_uses_paths_and_re_exports() {
    let dir = std::env::temp_dir().join(format!("blossom-cycles-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("b")).unwrap();
    let write = |f: &str, t: &str| std::fs::write(dir.join(f), t).unwrap();
    write("lib.rs", "pub mod a;\npub mod b;\npub mod c;\n");
    write(
        "a.rs",
        "use crate::b::Thing; // crate::c::Nope\nfn f() { let _ = \"crate::c::X\"; }\n",
    );
    write("b/mod.rs", "mod inner;\npub use inner::Thing;\n");
    write(
        "b/inner.rs",
        "pub struct Thing;\nfn g() { super::super::c::h(); }\n",
    );
    write(
        "c.rs",
        "pub fn h() { crate::a::f2(); }\n#[cfg(test)]\nmod tests { use crate::b::Thing; }\n",
    );
    let krate = Crate::read(&dir);
    let edges = krate.edges();
    let named = |m: &Module| krate.files[m].clone();
    let mut pairs: Vec<(String, String)> = edges
        .iter()
        .flat_map(|(a, bs)| bs.iter().map(move |b| (a, b)))
        .map(|(a, b)| (named(a), named(b)))
        .collect();
    pairs.sort();
    let want = [
        ("a.rs", "b/inner.rs"),
        ("b/inner.rs", "c.rs"),
        ("c.rs", "a.rs"),
    ];
    assert_eq!(
        pairs,
        want.map(|(a, b)| (a.to_string(), b.to_string())).to_vec()
    );
    let found = cycles(&edges);
    assert_eq!(found.len(), 1);
    assert_eq!(found[0].len(), 3);
    std::fs::remove_dir_all(&dir).unwrap();
}
