//! The C ABI from its hosts: `tests/c/smoke.c`, compiled with the system C compiler against
//! `include/tension.h` and the static library, and `tests/python/test_ctypes.py` through the shared
//! library. Each poses the default head `6+12E` and checks that the mouth corners rose.
//!
//! The libraries are the ones `cargo test` built for this run: cargo compiles this crate's
//! `staticlib` and `cdylib` next to the test binaries (`target/<profile>/deps`, whatever
//! `CARGO_TARGET_DIR` is), where they are looked up from this binary's own path.
//!
//! Without a C compiler (`$CC` or `cc`) or `python3` these tests print "skipped" and pass, unless
//! `TENSION_REQUIRE_FFI_TOOLS=1` (as `.ci/run` sets) makes that a failure.

use std::path::{Path, PathBuf};
use std::process::Command;

fn crate_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The library file `name` cargo built for this test run: beside this binary in `deps/`, or in
/// the profile folder above it (after a `cargo build`).
fn built_library(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("the test binary's path");
    let deps = exe.parent().expect("target/<profile>/deps");
    let candidates = [deps.join(name), deps.parent().expect("target/<profile>").join(name)];
    candidates.iter().find(|p| p.is_file()).cloned().unwrap_or_else(|| {
        panic!(
            "{name} is in neither {} nor {}: cargo builds it with this crate's tests (crate-type \
             staticlib and cdylib), or run `cargo build -p tension-ffi`",
            candidates[0].display(),
            candidates[1].display()
        )
    })
}

/// Whether `program --version` runs; if not, fails when the tools are required and otherwise
/// says the test is skipped.
fn tool_present(program: &str, install: &str) -> bool {
    let present = Command::new(program)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !present {
        assert!(
            std::env::var("TENSION_REQUIRE_FFI_TOOLS").as_deref() != Ok("1"),
            "TENSION_REQUIRE_FFI_TOOLS=1 but `{program}` does not run (install {install})"
        );
        println!("skipped: `{program}` is not installed");
    }
    present
}

fn run(command: &mut Command) -> String {
    let output = command
        .output()
        .unwrap_or_else(|e| panic!("cannot run {command:?}: {e}"));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        output.status.success(),
        "{command:?} failed ({}):\n{text}",
        output.status
    );
    text
}

/// The native libraries a Rust static library needs on this platform, as
/// `cargo rustc -p tension-ffi --lib --crate-type staticlib -- --print native-static-libs` says.
fn native_static_libs() -> &'static [&'static str] {
    if cfg!(target_os = "linux") {
        &["-lgcc_s", "-lutil", "-lrt", "-lpthread", "-lm", "-ldl", "-lc"]
    } else if cfg!(target_os = "macos") {
        &["-lSystem", "-lc", "-lm", "-framework", "CoreFoundation"]
    } else {
        &["-lpthread", "-lm", "-ldl", "-lc"]
    }
}

#[test]
fn a_c_program_linked_statically_poses_6_12e_and_the_mouth_corners_rise() {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    if !tool_present(&cc, "a C compiler: gcc and libc6-dev") {
        return;
    }
    let lib = built_library(if cfg!(windows) {
        "tension_ffi.lib"
    } else {
        "libtension_ffi.a"
    });
    let dir = tempfile::tempdir().expect("a temporary folder");
    let exe = dir.path().join("smoke");
    run(Command::new(&cc)
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-I"])
        .arg(crate_dir().join("../../include"))
        .arg(crate_dir().join("tests/c/smoke.c"))
        .arg(&lib)
        .args(native_static_libs())
        .arg("-o")
        .arg(&exe));
    let out = run(&mut Command::new(&exe));
    assert!(out.contains("corner rise right"), "{out}");
    assert!(out.contains("at byte 2"), "the refusal carries the place: {out}");
    assert!(out.trim_end().ends_with("ok"), "{out}");
}

#[test]
fn python_ctypes_through_the_shared_library_poses_6_12e_and_the_mouth_corners_rise() {
    if !tool_present("python3", "python3") {
        return;
    }
    let name = format!(
        "{}tension_ffi{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    let lib = built_library(&name);
    let out = run(Command::new("python3")
        .arg(crate_dir().join("tests/python/test_ctypes.py"))
        .arg(&lib));
    assert!(out.contains("corner rise right"), "{out}");
    assert!(out.trim_end().ends_with("ok"), "{out}");
}
