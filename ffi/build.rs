//! Names the shared library `libsordalen.so` inside its own file (its ELF SONAME), the name
//! CMakeLists.txt installs it under, so that a program linked against it records that name
//! rather than the path it was linked from.

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo::rustc-cdylib-link-arg=-Wl,-soname,libsordalen.so");
    }
}
