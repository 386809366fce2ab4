//! `include/tension.h` is what cbindgen generates from this crate now: a changed function or type
//! without a regenerated header fails here, with the command that regenerates it.

use std::path::{Path, PathBuf};

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn generate() -> String {
    let dir = crate_dir();
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("crates/ffi/cbindgen.toml parses");
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .expect("cbindgen reads the crate");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("the header is UTF-8")
}

#[test]
fn the_committed_header_is_what_cbindgen_generates() {
    let generated = generate();
    let path: &Path = &crate_dir().join("../../include/tension.h");
    if std::env::var_os("TENSION_BLESS_HEADER").is_some() {
        std::fs::write(path, &generated).expect("include/tension.h is writable");
        return;
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    if committed != generated {
        let line = committed
            .lines()
            .zip(generated.lines())
            .position(|(a, b)| a != b)
            .map_or(committed.lines().count().min(generated.lines().count()) + 1, |i| i + 1);
        panic!(
            "include/tension.h is not what cbindgen generates from crates/ffi (first difference at line {line}); \
             regenerate it with:\n    TENSION_BLESS_HEADER=1 cargo test -p tension-ffi --test header"
        );
    }
}

/// The names of the functions the crate exports: every `extern "C"` function in its sources.
fn exported_functions() -> Vec<String> {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(crate_dir().join("src")).expect("src/ lists") {
        let text = std::fs::read_to_string(entry.expect("src/ lists").path()).expect("a source file reads");
        for line in text.lines() {
            let line = line.trim_start();
            if let Some(rest) = line
                .strip_prefix("pub unsafe extern \"C\" fn ")
                .or_else(|| line.strip_prefix("pub extern \"C\" fn "))
            {
                names.push(rest.split('(').next().unwrap_or_default().to_string());
            }
        }
    }
    names.sort();
    names
}

#[test]
fn the_header_declares_the_abi_version_and_every_exported_function() {
    let header = generate();
    assert!(
        header.contains(&format!(
            "#define TENSION_ABI_VERSION {}",
            tension_ffi::TENSION_ABI_VERSION
        )),
        "{header}"
    );
    let functions = exported_functions();
    assert!(functions.len() > 40, "found the exported functions: {functions:?}");
    for function in &functions {
        assert!(function.starts_with("tension_"), "{function} has the library's prefix");
        assert!(
            header.contains(&format!(" *{function}(")) || header.contains(&format!(" {function}(")),
            "{function} is missing from the header"
        );
    }
    assert!(
        header.contains("TENSION_STATUS_NOTATION = 5"),
        "status codes are numbered in the header"
    );
    assert!(header.contains("#define TENSION_LANDMARK_COUNT 68"));
}
