//! fmi-sys defines a `callback_log` symbol for its own importer. On Linux,
//! GNU ld keeps every symbol from dependency archives out of the FMU's
//! export table, so only our fmi* functions are visible. The Windows DLL
//! exports `callback_log` all the same, and Apple's linker has no such
//! option.
fn main() {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if os == "linux" || os == "windows" {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");
    }
}
