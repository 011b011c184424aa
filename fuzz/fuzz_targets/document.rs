//! The document loader, which every saved file and every autosave goes through: any text must
//! be refused with a one-line message or load and validate, and a document that loads must
//! save and load again to the same document — never panic, hang or take unbounded memory.
//! What a loaded document is drawn into is fuzzed by `document_render` (slower per input).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        blossom_fuzz::check_document(text);
    }
});
