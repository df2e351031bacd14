//! `cargo xtask regen | check | stats`.

use std::process::ExitCode;

use xtask::{generate, project_root, stale_files, write_files};

const USAGE: &str = "usage: cargo xtask <command>

commands:
  regen    derive every model and write generated/
  check    fail when the checked-in generated/ differs from what regen would write
  stats    print, per generated function, operations before and after CSE, sin/cos calls
           and lines of code";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = project_root();
    match args.first().map(String::as_str) {
        Some("regen") if args.len() == 1 => {
            let g = generate(&model::all());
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
            let g = generate(&model::all());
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
            let g = generate(&model::all());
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
        _ => {
            eprintln!("{USAGE}");
            ExitCode::FAILURE
        }
    }
}
