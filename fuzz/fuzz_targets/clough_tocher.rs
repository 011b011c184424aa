//! `blossom clough-tocher`'s input: any text must give `Ok` or a one-line error, never a panic,
//! a hang or unbounded memory.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match blossom_app::cli::clough_tocher::run(text, None) {
        Ok(_) => {}
        Err(e) => blossom_fuzz::assert_one_line(&e),
    }
});
