//! Compiles the capturing FMI logger (C, because the FMI 2.0 logger is C-variadic, which
//! stable Rust cannot define) into a static library linked into the harness.
fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .compile("uuv_it_logger");
}
