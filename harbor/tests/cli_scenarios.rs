//! The example scenarios of `harbor/scenarios/`, and the defaults shown by `--help`.

mod cli_support;
use cli_support::*;
use harbor::config::{HoistProfile, MethodName, Scenario, TrolleyMode};
use std::path::{Path, PathBuf};

fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    assert!(
        v.iter().all(|p| p.extension().is_some_and(|e| e == "toml")),
        "only scenarios in {}: {v:?}",
        dir.display()
    );
    v
}

fn stem(p: &Path) -> String {
    p.file_stem().unwrap().to_string_lossy().into_owned()
}

/// One file per model and trolley mode; each loads, says in its name what it is, and runs
/// (briefly, on a small made-up vessel instead of the built-in one).
#[test]
fn every_example_loads_and_runs() {
    let files = examples();
    let names: Vec<String> = files.iter().map(|p| stem(p)).collect();
    for want in [
        "crane_free",
        "crane_trolley_held",
        "crane_pd",
        "crane_held",
        "crane6_hoisting",
        "crane6_damping",
        "crane_gantry_lqr",
        "crane_gantry_move",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} missing: {names:?}");
    }
    let dir = tmp("examples");
    let rao = fake_rao(&dir);
    for f in &files {
        let name = stem(f);
        let sc = Scenario::load(f).unwrap_or_else(|e| panic!("{e}"));
        let text = std::fs::read_to_string(f).unwrap();
        assert!(text.starts_with("# "), "{name}: no comment first");
        let model = if name.starts_with("crane6") {
            "crane6"
        } else if name.starts_with("crane_gantry") {
            "crane_gantry"
        } else if name == "crane_held" {
            "crane_held"
        } else {
            "crane"
        };
        assert_eq!(sc.crane.model, model, "{name}");
        let out = dir.join(&name);
        ok(&harbor(&[
            "simulate",
            "--config",
            s(f),
            "--rao",
            s(&rao),
            "--duration",
            "8",
            "--components",
            "10",
            "--out",
            s(&out),
        ]));
        let j = json_file(&out.join("summary.json"));
        assert_eq!(j["model"], model, "{name}");
        let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
        let col = |c: &str| -> Vec<f64> {
            csv_column(&csv, c)
                .iter()
                .map(|v| v.parse().unwrap())
                .collect()
        };
        match name.as_str() {
            "crane_free" => assert_eq!(j["trolley"]["mode"], "free"),
            "crane_trolley_held" => {
                assert_eq!(sc.trolley.mode, Some(TrolleyMode::Held));
                assert!(col("y_m").iter().all(|&y| y == sc.trolley.y0), "{name}");
                assert_ne!(sc.trolley.y0, 0.0);
            }
            "crane_pd" => assert_eq!(j["trolley"]["mode"], "pd"),
            "crane_held" => assert_eq!(j["trolley"]["mode"], "held"),
            "crane6_hoisting" => {
                assert_eq!(sc.hoist.profile, HoistProfile::Move);
                let l = col("l_m");
                assert_eq!(l[0], sc.crane.l);
                assert!(
                    l[l.len() - 1] < sc.crane.l - 0.5,
                    "the rope was not hoisted"
                );
            }
            "crane6_damping" => {
                assert!(sc.crane.damping > 0.0);
                assert_eq!(sc.simulation.method, MethodName::Dopri5);
                assert!(j["parameters"]["b"]["value"].as_f64().unwrap() > 0.0);
            }
            "crane_gantry_lqr" => {
                assert_eq!(j["control"]["mode"], "lqr");
                assert_eq!(j["control"]["feedforward"], "measured");
                assert!(
                    col("f_x_N").iter().any(|&f| f != 0.0),
                    "{name}: no gantry force"
                );
            }
            "crane_gantry_move" => {
                assert_eq!(j["control"]["move"]["coordinate"], "y");
                let y = col("y_m");
                assert!(y[y.len() - 1] > 0.5, "{name}: the trolley did not move");
            }
            other => panic!("{other}: an example this test does not know"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The examples are named where a user looks: `--help` and the README.
#[test]
fn examples_are_named_in_help_and_readme() {
    let help = ok(&harbor(&["simulate", "--help"]));
    let top = ok(&harbor(&["--help"]));
    assert!(top.contains("harbor/scenarios/"), "{top}");
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md"))
            .unwrap();
    let docs = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/simulation.md"),
    )
    .unwrap();
    for f in examples() {
        let name = stem(&f);
        assert!(help.contains(&name), "simulate --help does not name {name}");
        assert!(readme.contains(&name), "README.md does not name {name}");
        assert!(
            docs.contains(&name),
            "docs/simulation.md does not name {name}"
        );
    }
}

/// The value of `[default: ...]` of `flag` in a short help text (`-h`: one line a flag).
fn default_of(help: &str, flag: &str) -> String {
    let line = help
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("{flag} <")))
        .unwrap_or_else(|| panic!("{flag} not in {help}"));
    let d = line
        .find("[default: ")
        .unwrap_or_else(|| panic!("{flag}: no default shown in {line:?}"));
    let v = &line[d + 10..];
    v[..v.find(']').unwrap()].to_string()
}

/// The defaults `--help` shows are those of a scenario without the key.
#[test]
fn help_shows_the_defaults() {
    let sc = Scenario::default();
    let help = ok(&harbor(&["simulate", "-h"]));
    let num = |flag: &str| -> f64 {
        let d = default_of(&help, flag);
        d.split([',', ' '])
            .next()
            .unwrap()
            .parse()
            .unwrap_or_else(|_| panic!("{flag}: {d}"))
    };
    assert_eq!(num("--hs"), sc.sea.hs);
    assert_eq!(num("--tp"), harbor::config::Sea::DEFAULT_TP);
    assert!((num("--t1") - sc.sea.mean_period()).abs() < 0.005);
    assert_eq!(num("--components"), sc.sea.components as f64);
    assert_eq!(num("--duration"), sc.simulation.duration);
    assert_eq!(num("--step"), sc.simulation.step);
    assert_eq!(num("--damping"), sc.crane.damping);
    assert_eq!(num("--heading"), sc.sea.heading);
    assert_eq!(num("--seed"), sc.sea.seed as f64);
    assert_eq!(default_of(&help, "--model"), sc.crane.model);
    assert_eq!(default_of(&help, "--method"), "rk4");
    assert_eq!(sc.simulation.method, MethodName::Rk4);
    assert!(default_of(&help, "--trolley").starts_with("free"));
    for (sub, flag, value) in [
        ("ship-stats", "--components", "400"),
        ("ship-stats", "--seed", "1"),
        ("ship-stats", "--dt", "0.25"),
        ("paper", "--seeds", "5"),
        ("sweep", "--seeds", "3"),
        ("sweep", "--step-deg", "5"),
        ("measured", "--order", "3"),
    ] {
        let help = ok(&harbor(&[sub, "-h"]));
        assert_eq!(default_of(&help, flag), value, "{sub} {flag}");
    }
}
