//! Compiles the capturing C logger used by the integration tests (the FMI logger is
//! C-variadic, which stable Rust cannot define). It is linked into test binaries only.
fn main() {
    println!("cargo:rerun-if-changed=tests/support/test_logger.c");
    let objects = cc::Build::new()
        .file("tests/support/test_logger.c")
        .warnings(true)
        .compile_intermediates();
    for o in objects {
        println!("cargo:rustc-link-arg-tests={}", o.display());
    }
}
