//! The real `blossom` binary on bad input: a non-zero exit code and one line on stderr, never
//! a panic; a closed stdout is not a panic either. The inputs are files of the bad-input
//! corpus `tests/bad_inputs/` (see `tests/tests/bad_inputs.rs` for the library-level checks).
//! Cargo builds the binary for these tests (`CARGO_BIN_EXE_blossom`), so they never skip.

use std::path::{Path, PathBuf};

fn binary() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_blossom"))
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad_inputs")
}

#[test]
fn the_binary_exits_non_zero_with_one_stderr_line() {
    let bin = binary();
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
fn a_closed_stdout_is_not_a_panic() {
    // `blossom dimension … | head -c 10` closed the pipe before the output was written, and
    // `println!` panicked ("failed printing to stdout: Broken pipe") with a backtrace.
    let bin = binary();
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/cli/dimension-ct.json");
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
