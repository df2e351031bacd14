//! docs/writing-a-model.md, run: the worked example's model is emitted as a crate, built,
//! and tested against its independent oracle with cargo; every Rust block of the guide is
//! the code that runs here, so the guide cannot drift from what works.

#[path = "../examples/cart_pendulum.rs"]
mod example;

use std::path::Path;
use std::process::Command;

const ORACLE: &str = include_str!("writing_a_model/oracle.rs");
const EXAMPLE: &str = include_str!("../examples/cart_pendulum.rs");
const GUIDE: &str = include_str!("../../docs/writing-a-model.md");

#[test]
fn every_rust_block_of_the_guide_is_code_that_runs() {
    let sources = format!("{EXAMPLE}\n{ORACLE}");
    let normal = |s: &str| -> Vec<String> {
        s.lines()
            .map(|l| l.trim().to_string())
            .filter(|l| !l.is_empty())
            .collect()
    };
    let src = normal(&sources).join("\n");
    let mut blocks = 0;
    let mut rest = GUIDE;
    while let Some(start) = rest.find("```rust\n") {
        let body = &rest[start + 8..];
        let end = body.find("```").expect("a closed block");
        let block = normal(&body[..end]).join("\n");
        assert!(
            src.contains(&block),
            "this block of docs/writing-a-model.md is not in the example's sources:\n{block}"
        );
        blocks += 1;
        rest = &body[end + 3..];
    }
    assert!(
        blocks >= 4,
        "the guide shows the model, the emission, the oracle and the test"
    );
}

#[test]
fn the_example_crate_builds_and_passes_its_oracle_test() {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let dir = tmp.join("writing-a-model");
    let files = example::crate_files().expect("the example model emits");
    for f in &files {
        let path = dir.join(&f.path);
        std::fs::create_dir_all(path.parent().expect("a parent")).expect("create dir");
        if std::fs::read_to_string(&path).ok().as_deref() != Some(&f.contents) {
            std::fs::write(&path, &f.contents).expect("write");
        }
    }
    let oracle = dir.join("tests/oracle.rs");
    std::fs::create_dir_all(oracle.parent().expect("a parent")).expect("create dir");
    if std::fs::read_to_string(&oracle).ok().as_deref() != Some(ORACLE) {
        std::fs::write(&oracle, ORACLE).expect("write");
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("derive lives in the workspace");
    let lock = std::fs::read(root.join("Cargo.lock")).expect("the workspace lock");
    if std::fs::read(dir.join("Cargo.lock")).ok().as_deref() != Some(&lock) {
        std::fs::write(dir.join("Cargo.lock"), &lock).expect("write");
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(&cargo)
        .args(["test", "--offline", "--quiet", "--manifest-path"])
        .arg(dir.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", tmp.join("emit-target"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "the example crate's tests failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
