//! fmi-sys defines a `callback_log` symbol for its own importer; the
//! linker keeps every symbol from dependency archives out of the FMU's
//! export table, so only our fmi2* functions are visible.
fn main() {
    println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");
}
