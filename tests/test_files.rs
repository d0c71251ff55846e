//! Every file of a package's `tests/` is built. Each package turns cargo's
//! automatic test targets off (`autotests = false`) so that the files of
//! `tests/` are modules of one binary, `tests/tests.rs`; a file added there
//! without its `mod` line in `tests.rs` (or a `[[test]]` of its own in the
//! package's Cargo.toml) would then be neither compiled nor run, silently.

use crate::common::root;
use std::fs;
use std::path::Path;

/// The names of the `mod NAME;` lines of `tests.rs`.
fn modules(tests_rs: &str) -> Vec<String> {
    tests_rs
        .lines()
        .filter_map(|l| l.trim().strip_prefix("mod "))
        .filter_map(|l| l.strip_suffix(';'))
        .map(str::to_string)
        .collect()
}

/// The `path = "tests/..."` of the package's `[[test]]` targets.
fn test_targets(cargo_toml: &str) -> Vec<String> {
    cargo_toml
        .lines()
        .filter_map(|l| l.trim().strip_prefix("path = \"tests/"))
        .filter_map(|l| l.strip_suffix('"'))
        .map(str::to_string)
        .collect()
}

/// What of `pkg`'s `tests/` is neither a module of `tests/tests.rs` nor a
/// test target of its own.
fn unbuilt(pkg: &Path) -> Vec<String> {
    let manifest = fs::read_to_string(pkg.join("Cargo.toml")).unwrap();
    assert!(
        manifest.contains("\nautotests = false\n"),
        "{}: expected autotests = false",
        pkg.display()
    );
    let targets = test_targets(&manifest);
    assert!(
        targets.iter().any(|t| t == "tests.rs"),
        "{}: no [[test]] for tests/tests.rs",
        pkg.display()
    );
    let mods = modules(&fs::read_to_string(pkg.join("tests/tests.rs")).unwrap());
    let mut missing = Vec::new();
    for entry in fs::read_dir(pkg.join("tests")).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name().to_string_lossy().into_owned();
        let module = if entry.file_type().unwrap().is_dir() {
            // A module folder (tests/common/mod.rs, tests/hostile/mod.rs).
            if !entry.path().join("mod.rs").exists() {
                continue;
            }
            name.clone()
        } else if let Some(stem) = name.strip_suffix(".rs") {
            stem.to_string()
        } else {
            continue;
        };
        if !(mods.contains(&module) || targets.contains(&name) || name == "tests.rs") {
            let rel = pkg
                .strip_prefix(root())
                .unwrap_or(pkg)
                .join("tests")
                .join(&name);
            missing.push(rel.display().to_string());
        }
    }
    missing.sort();
    missing
}

#[test]
fn every_file_of_every_tests_folder_is_a_module_or_a_test_binary() {
    let root = root();
    let mut packages = vec![root.clone()];
    for entry in fs::read_dir(root.join("crates")).unwrap() {
        let dir = entry.unwrap().path();
        if dir.join("Cargo.toml").exists() && dir.join("tests").exists() {
            packages.push(dir);
        }
    }
    assert!(packages.len() >= 4, "packages found: {packages:?}");
    let missing: Vec<String> = packages.iter().flat_map(|p| unbuilt(p)).collect();
    assert!(
        missing.is_empty(),
        "not built (add a `mod` line to its tests/tests.rs): {missing:?}"
    );
}
