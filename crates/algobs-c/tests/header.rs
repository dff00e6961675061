//! The committed header `include/algobs.h` is what cbindgen generates from `src/lib.rs` now.
//! `ALGOBS_BLESS_HEADER=1 cargo test -p algobs-c --test header` rewrites it.

use std::path::Path;

#[test]
fn committed_header_is_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut fresh = Vec::new();
    bindings.write(&mut fresh);
    let fresh = String::from_utf8(fresh).expect("UTF-8 header");
    let path = dir.join("include/algobs.h");
    if std::env::var_os("ALGOBS_BLESS_HEADER").is_some() {
        std::fs::write(&path, &fresh).expect("write include/algobs.h");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "crates/algobs-c/include/algobs.h is stale: regenerate it with \
         `ALGOBS_BLESS_HEADER=1 cargo test -p algobs-c --test header` and commit it"
    );
}
