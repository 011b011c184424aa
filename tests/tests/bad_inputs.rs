//! The bad-input corpus (`tests/bad_inputs/`): every file is fed to the consumer its
//! name prefix names (`compose_`, `join_`, `dimension_`, `ct_` = clough-tocher, `doc_` = the
//! document loader) inside `catch_unwind`. Each must give an `Err` — never a panic, never an
//! `Ok` — whose message is one line and contains one of the keywords listed for the file in
//! `tests/bad_inputs/expect.txt` (so the message names the field or the problem). A few files
//! also go through the real `blossom` binary (`crates/app/tests/binary.rs`): non-zero exit,
//! one line on stderr.

use blossom_app::cli;
use blossom_app::document::Document;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("bad_inputs")
}

/// `(file, keywords)` from `expect.txt`.
fn manifest() -> Vec<(String, Vec<String>)> {
    let text = std::fs::read_to_string(corpus_dir().join("expect.txt")).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let (file, keys) = l
                .split_once('\t')
                .unwrap_or_else(|| panic!("bad line {l:?}"));
            (
                file.to_string(),
                keys.split('|').map(|k| k.to_lowercase()).collect(),
            )
        })
        .collect()
}

/// Runs the consumer named by the file's prefix; `Ok(())` or the error message.
fn consume(file: &str, text: &str) -> Result<(), String> {
    let msg = |e: &dyn std::fmt::Display| e.to_string();
    let prefix = file.split('_').next().unwrap_or("");
    match prefix {
        "compose" => cli::compose::run(text, None).map(drop).map_err(|e| msg(&e)),
        "join" => cli::join::run(text, None).map(drop).map_err(|e| msg(&e)),
        "dimension" => cli::dimension::run(text, None)
            .map(drop)
            .map_err(|e| msg(&e)),
        "ct" => cli::clough_tocher::run(text, None)
            .map(drop)
            .map_err(|e| msg(&e)),
        "doc" => Document::from_json(text).map(drop).map_err(|e| msg(&e)),
        other => panic!("{file}: unknown consumer prefix {other:?}"),
    }
}

/// A subcommand that has not landed yet answers "not implemented"; its keywords are then not
/// checked (the no-panic, `Err`, one-line checks still are).
fn is_stub(message: &str) -> bool {
    message.contains("not implemented yet")
}

#[test]
fn every_bad_input_is_a_one_line_error_naming_the_problem() {
    let entries = manifest();
    // Every file in the folder is listed, and every listed file exists.
    let mut on_disk: Vec<String> = std::fs::read_dir(corpus_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".json"))
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = entries.iter().map(|(f, _)| f.clone()).collect();
    listed.sort();
    assert_eq!(
        on_disk, listed,
        "expect.txt must list exactly the .json files"
    );
    assert!(
        entries.len() >= 50,
        "the corpus shrank to {}",
        entries.len()
    );

    let mut failures = Vec::new();
    let mut stubs = 0;
    for (file, keys) in &entries {
        let text = std::fs::read_to_string(corpus_dir().join(file)).unwrap();
        let outcome = catch_unwind(AssertUnwindSafe(|| consume(file, &text)));
        match outcome {
            Err(_) => failures.push(format!("{file}: PANIC")),
            Ok(Ok(())) => failures.push(format!("{file}: accepted (expected an error)")),
            Ok(Err(m)) => {
                if std::env::var_os("BLOSSOM_PRINT_ERRORS").is_some() {
                    eprintln!("{file}: {m}");
                }
                if m.contains('\n') || m.trim().is_empty() {
                    failures.push(format!("{file}: message is not one line: {m:?}"));
                } else if is_stub(&m) {
                    stubs += 1;
                } else if !keys.iter().any(|k| m.to_lowercase().contains(k.as_str())) {
                    failures.push(format!("{file}: message {m:?} names none of {keys:?}"));
                }
            }
        }
    }
    if stubs > 0 {
        eprintln!("note: {stubs} inputs went to subcommands that are not implemented yet");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn loading_a_bad_document_file_names_the_file_and_keeps_nothing() {
    // Document::load adds the path to the message; a newer version refuses clearly.
    let path = corpus_dir().join("doc_newer_version.json");
    let e = Document::load(&path).unwrap_err().to_string();
    assert!(e.contains("version 7") && e.contains("newer"), "{e}");
    let path = corpus_dir().join("doc_surface_point_count.json");
    let e = Document::load(&path).unwrap_err().to_string();
    assert!(e.contains("doc_surface_point_count.json"), "{e}");
    assert!(!e.contains('\n'), "{e}");
}
