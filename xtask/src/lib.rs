//! `cargo xtask regen | check | stats`: derive every model and write `generated/`.
//!
//! The pipeline: model (plain data) -> Lagrange's method -> emitted tokens -> formatted text
//! -> header -> write or compare. The xtask never reads what it generates, so a broken
//! `generated/` can always be regenerated.

use std::path::{Path, PathBuf};

use derive::{FunctionStats, System};

/// One file of the generated crate: its path relative to the repository root and contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeneratedFile {
    /// Relative path, `generated/src/crane.rs`.
    pub path: PathBuf,
    /// Full contents.
    pub contents: String,
}

/// What regen derives: the files and the statistics of every emitted function.
pub struct Generation {
    /// The files.
    pub files: Vec<GeneratedFile>,
    /// Per model: its name and the statistics of its functions.
    pub stats: Vec<(String, Vec<FunctionStats>)>,
}

const ROOT_DOC: &str = "Equations of motion of the ship-mounted container crane of the \
mobile harbor, derived symbolically by Lagrange's method and emitted by `cargo xtask regen`.\n\n\
Each module is one model in the form `M(q, s) q'' + c(q, q', s, s', s'') = f`, where q are the \
generalized coordinates and s = (z, phi, psi) the prescribed heave, roll and pitch of the ship. \
Row i of M and c is the Euler-Lagrange expression d/dt(dL/dq_i') - dL/dq_i of coordinate q_i, \
not divided or rescaled. Units are SI, angles in radians.";

/// Derive and emit every model in `systems`.
pub fn generate(systems: &[System]) -> Generation {
    let mut files = Vec::new();
    let mut stats = Vec::new();
    let refs: Vec<&System> = systems.iter().collect();
    let (lib, common) = derive::emit_root(ROOT_DOC, &refs);
    files.push(GeneratedFile {
        path: PathBuf::from("generated/src/lib.rs"),
        contents: lib,
    });
    files.push(GeneratedFile {
        path: PathBuf::from("generated/src/common.rs"),
        contents: common,
    });
    for sys in systems {
        let eom = sys.equations_of_motion();
        let module = derive::emit_system(sys, &eom);
        files.push(GeneratedFile {
            path: PathBuf::from(format!("generated/src/{}.rs", module.name)),
            contents: module.source,
        });
        stats.push((module.name, module.stats));
    }
    Generation { files, stats }
}

/// Files whose checked-in contents under `root` differ from `files` (missing ones included),
/// and generated files on disk that regen would no longer write.
pub fn stale_files(root: &Path, files: &[GeneratedFile]) -> Vec<PathBuf> {
    let mut stale: Vec<PathBuf> = files
        .iter()
        .filter(|f| {
            std::fs::read_to_string(root.join(&f.path)).ok().as_deref() != Some(&f.contents)
        })
        .map(|f| f.path.clone())
        .collect();
    if let Ok(dir) = std::fs::read_dir(root.join("generated/src")) {
        let mut orphans: Vec<PathBuf> = dir
            .filter_map(|e| e.ok())
            .map(|e| PathBuf::from("generated/src").join(e.file_name()))
            .filter(|p| !files.iter().any(|f| &f.path == p))
            .collect();
        orphans.sort();
        stale.extend(orphans);
    }
    stale
}

/// Write `files` under `root`, removing generated sources that are no longer produced.
/// Returns the paths that changed.
pub fn write_files(root: &Path, files: &[GeneratedFile]) -> std::io::Result<Vec<PathBuf>> {
    let stale = stale_files(root, files);
    for path in &stale {
        let full = root.join(path);
        match files.iter().find(|f| &f.path == path) {
            Some(f) => {
                if let Some(parent) = full.parent() {
                    std::fs::create_dir_all(parent)?;
                }
                std::fs::write(&full, &f.contents)?;
            }
            None => std::fs::remove_file(&full)?,
        }
    }
    Ok(stale)
}

/// The repository root (the parent of this crate's directory).
pub fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the repository root")
        .to_path_buf()
}
