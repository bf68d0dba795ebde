//! Picks the board's memory.x, and passes the linker scripts to the binary only (so host tools
//! that build this crate's dependencies stay clean).
use std::{env, fs, path::PathBuf};

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
    let memory = if env::var_os("CARGO_FEATURE_BOARD_NETDUINOPLUS2").is_some() {
        "memory-netduinoplus2.x"
    } else {
        "memory-mps2-an386.x"
    };
    fs::copy(memory, out.join("memory.x")).expect("copy memory.x");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed={memory}");
    println!("cargo:rerun-if-changed=vectors");
    println!("cargo:rustc-link-arg-bins=--nmagic");
    println!("cargo:rustc-link-arg-bins=-Tlink.x");
    println!("cargo:rustc-link-arg-bins=-Tdefmt.x");
}
