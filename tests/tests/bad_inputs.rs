//! The bad-input corpus (`tests/bad_inputs/`, issue 11): every file is fed to the consumer its
//! name prefix names (`compose_`, `join_`, `dimension_`, `ct_` = clough-tocher, `doc_` = the
//! document loader) inside `catch_unwind`. Each must give an `Err` — never a panic, never an
//! `Ok` — whose message is one line and contains one of the keywords listed for the file in
//! `tests/bad_inputs/expect.txt` (so the message names the field or the problem). A few files
//! also go through the real `blossom` binary: non-zero exit, one line on stderr.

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

/// `target/<profile>/blossom` beside this test's executable, if it has been built.
fn binary() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let dir = exe.parent()?.parent()?;
    let bin = dir.join(format!("blossom{}", std::env::consts::EXE_SUFFIX));
    bin.is_file().then_some(bin)
}

#[test]
fn the_binary_exits_non_zero_with_one_stderr_line() {
    let Some(bin) = binary() else {
        eprintln!("note: target/debug/blossom is not built; skipping the binary check");
        return;
    };
    let cases = [
        ("compose", "compose_truncated.json"),
        ("compose", "compose_string_overflows_f64.json"),
        ("compose", "compose_degree_over_limit.json"),
        ("clough-tocher", "ct_unknown_scheme.json"),
        ("dimension", "dimension_truncated.json"),
    ];
    for (cmd, file) in cases {
        let out = std::process::Command::new(&bin)
            .arg(cmd)
            .arg(corpus_dir().join(file))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{file}: exit status {}", out.status);
        assert_eq!(out.status.code(), Some(1), "{file}: {stderr}");
        assert!(out.stdout.is_empty(), "{file}: printed on stdout");
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "{file}: stderr {stderr:?}"
        );
        assert!(stderr.starts_with("blossom: "), "{file}: {stderr:?}");
    }
    // A missing file is also one line.
    let out = std::process::Command::new(&bin)
        .args(["compose", "/nonexistent/blossom-input.json"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr:?}");
    assert!(stderr.contains("cannot read"), "{stderr:?}");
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

#[test]
fn a_closed_stdout_is_not_a_panic() {
    // `blossom dimension … | head -c 10` closed the pipe before the output was written, and
    // `println!` panicked ("failed printing to stdout: Broken pipe") with a backtrace.
    let Some(bin) = binary() else {
        eprintln!("note: target/debug/blossom is not built; skipping the closed-pipe check");
        return;
    };
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cli/dimension-ct.json");
    let mut child = std::process::Command::new(&bin)
        .arg("dimension")
        .arg(&input)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Close the reading end at once: the computation takes longer than this.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.lines().count() <= 1, "{stderr}");
}
