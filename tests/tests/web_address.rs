//! The browser build's own unit tests, run natively: the page's address parsing
//! (`web/src/address.rs`, with its tests) compiled into this test binary. The `web` crate is
//! a workspace of its own for `wasm32-unknown-unknown`, so `cargo test --workspace` (CI)
//! reaches its tests through this file.

#[path = "../../web/src/address.rs"]
mod address;

/// The module's tests run here: a known address reads, an unknown part is named.
#[test]
fn the_web_address_module_is_compiled_here() {
    let a = address::parse_hash("#scene=default&lesson=03").unwrap();
    assert_eq!(
        (a.scene.as_deref(), a.lesson.as_deref()),
        (Some("default"), Some("03"))
    );
    assert!(address::parse_hash("#x=1").unwrap_err().contains("\"x\""));
}
