//! `cargo xtask regen | check | stats`.

use std::process::ExitCode;

use std::path::{Path, PathBuf};

use xtask::{generate, generate_chain_crate, project_root, stale_files, write_files};

/// `chain K [--out DIR]`.
fn chain(root: &Path, args: &[String]) -> Result<PathBuf, String> {
    let k: usize = match args.first() {
        Some(a) => a
            .parse()
            .map_err(|_| format!("chain: K must be a whole number, got `{a}`"))?,
        None => return Err("chain: missing K".into()),
    };
    if !(1..=40).contains(&k) {
        return Err(format!("chain: K = {k} is out of range 1..=40"));
    }
    let out = match &args[1..] {
        [] => root.join(format!("target/generated-chain{k}")),
        [flag, dir] if flag == "--out" => PathBuf::from(dir),
        other => return Err(format!("chain: unexpected arguments {other:?}")),
    };
    for f in generate_chain_crate(k).map_err(|e| e.to_string())? {
        let path = out.join(&f.path);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
        }
        std::fs::write(&path, &f.contents)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(out)
}

const USAGE: &str = "usage: cargo xtask <command>

commands:
  regen    derive every model and write generated/
  check    fail when the checked-in generated/ differs from what regen would write
  stats    print, per generated function, operations before and after CSE, sin/cos calls
           and lines of code
  chain K [--out DIR]
           derive the rope as a chain of K links (1 <= K <= 40) and write it as a standalone
           crate `harbor-eom-chainK` in DIR (default target/generated-chainK); it is not checked in";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = project_root();
    match args.first().map(String::as_str) {
        Some("regen") if args.len() == 1 => {
            let g = match generate(&model::all()) {
                Ok(g) => g,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::FAILURE;
                }
            };
            match write_files(&root, &g.files) {
                Ok(changed) if changed.is_empty() => {
                    println!("generated/ is up to date ({} files)", g.files.len());
                    ExitCode::SUCCESS
                }
                Ok(changed) => {
                    for p in changed {
                        println!("wrote {}", p.display());
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: cannot write generated/: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("check") if args.len() == 1 => {
            let g = match generate(&model::all()) {
                Ok(g) => g,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::FAILURE;
                }
            };
            let stale = stale_files(&root, &g.files);
            if stale.is_empty() {
                println!("generated/ is up to date ({} files)", g.files.len());
                ExitCode::SUCCESS
            } else {
                eprintln!("error: generated code is stale:");
                for p in stale {
                    eprintln!("  {}", p.display());
                }
                eprintln!("run `cargo xtask regen` and commit the result");
                ExitCode::FAILURE
            }
        }
        Some("stats") if args.len() == 1 => {
            let g = match generate(&model::all()) {
                Ok(g) => g,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::FAILURE;
                }
            };
            println!(
                "{:<12} {:<18} {:>10} {:>10} {:>8} {:>6}",
                "model", "function", "ops before", "ops after", "sin/cos", "lines"
            );
            for (model, fns) in &g.stats {
                for f in fns {
                    println!(
                        "{:<12} {:<18} {:>10} {:>10} {:>8} {:>6}",
                        model,
                        f.name,
                        f.before_cse.arithmetic(),
                        f.after_cse.arithmetic(),
                        f.after_cse.trig,
                        f.lines
                    );
                }
            }
            ExitCode::SUCCESS
        }
        Some("chain") => match chain(&root, &args[1..]) {
            Ok(dir) => {
                println!("wrote {}", dir.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}\n\n{USAGE}");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprintln!("{USAGE}");
            ExitCode::FAILURE
        }
    }
}
