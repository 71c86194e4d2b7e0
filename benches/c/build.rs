//! Compiles `point_step.c` with the system C compiler at -O2 -march=native, the build the targets
//! of proofs/performance.md are stated against. Without a C compiler the crate still builds: the
//! cfg `no_c_point_step` is set and the bench skips the C side with a note.

fn main() {
    println!("cargo::rerun-if-changed=point_step.c");
    println!("cargo::rustc-check-cfg=cfg(no_c_point_step)");
    let mut build = cc::Build::new();
    // The optimisation the C side is measured at, whatever the profile of the Rust side.
    build.file("point_step.c").opt_level(2).warnings(true);
    build.flag_if_supported("-march=native");
    match build.try_compile("sordalen_point_step") {
        Ok(()) => println!("cargo::rustc-link-lib=m"),
        Err(e) => {
            println!("cargo::warning=point_step.c not compiled ({e}); the C bench is skipped");
            println!("cargo::rustc-cfg=no_c_point_step");
        }
    }
}
