//! Builds the example scenes and lessons into the page: `bundle.rs` in `OUT_DIR` lists every
//! `assets/*.json` and `assets/lessons/*.json` of the repository with its text
//! (`include_str!`), so the Examples menu and the Learn panel work without a file system and
//! without fetching anything.

use std::path::{Path, PathBuf};

fn json_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|e| e == "json"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let assets = manifest.join("../assets");
    println!("cargo:rerun-if-changed={}", assets.display());
    println!(
        "cargo:rerun-if-changed={}",
        assets.join("lessons").display()
    );
    let mut code = String::from(
        "/// The built-in files: (path, text).\npub static FILES: &[(&str, &str)] = &[\n",
    );
    for (rel, dir) in [
        ("assets", assets.clone()),
        ("assets/lessons", assets.join("lessons")),
    ] {
        for p in json_files(&dir) {
            let name = p
                .file_name()
                .expect("a file name")
                .to_string_lossy()
                .into_owned();
            let abs = std::fs::canonicalize(&p).expect("the file exists");
            code.push_str(&format!(
                "    ({:?}, include_str!({:?})),\n",
                format!("{rel}/{name}"),
                abs
            ));
        }
    }
    code.push_str("];\n");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it")).join("bundle.rs");
    std::fs::write(out, code).expect("OUT_DIR is writable");
}
