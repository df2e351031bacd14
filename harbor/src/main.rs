//! The `harbor` command: one module per subcommand under `cli/`.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cli {
    pub mod common;
    pub mod control;
    pub mod linear_args;
    pub mod measured;
    pub mod operability;
    pub mod paper;
    pub mod response;
    pub mod ship_stats;
    pub mod simulate;
    pub mod study;
    pub mod sweep;
}

#[derive(Parser)]
#[command(
    name = "harbor",
    version,
    about = "Sea, ship motion and crane dynamics of the mobile harbor",
    after_help = "Example scenarios, one per model and trolley mode: harbor/scenarios/*.toml \
                  (harbor simulate --config harbor/scenarios/crane6_hoisting.toml --out out/hoist).\n\
                  Exit status: 0 done; 1 an error, named on standard error; 2 a command line \
                  that cannot be parsed; 141 standard output closed by its reader \
                  (e.g. `| head -1`), without a message."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Standard deviations of heave, roll and pitch in a sea state, as JSON.
    ShipStats(cli::ship_stats::Args),
    /// Simulate one scenario: time series CSV, figures (SVG, PNG), RMS/max summary.
    Simulate(cli::simulate::Args),
    /// The paper's Section 3: three seas, six figures, table, observations, index.html.
    Paper(cli::paper::Args),
    /// Headings 0-360 deg x seeds in parallel: polar plots and the recommended heading.
    Sweep(cli::sweep::Args),
    /// Held-trolley sway on a measured ship motion (t, z, phi, psi CSV), Section 4.
    Measured(cli::measured::Args),
    /// The crane's response to one sea state in the frequency domain (emitted
    /// linearization): sigma, significant amplitude, most probable maximum, as JSON.
    Response(cli::response::Args),
    /// Operability over a wave scatter diagram: time within limits per heading, limiting Hs.
    Operability(cli::operability::Args),
    /// Anti-sway control in a random sea or a point-to-point move: drives held, servo, LQR
    /// (from the emitted linearization), ship-motion feedforward, input shaping.
    Control(cli::control::Args),
    /// The paper's questions asked again: robustness, linear against nonlinear, headings.
    Study(cli::study::Args),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return cli::common::usage_exit(&e),
    };
    let result = match cli.command {
        Command::ShipStats(args) => cli::ship_stats::run(&args),
        Command::Simulate(args) => cli::simulate::run(&args),
        Command::Paper(args) => cli::paper::run(&args),
        Command::Sweep(args) => cli::sweep::run(&args),
        Command::Measured(args) => cli::measured::run(&args),
        Command::Response(args) => cli::response::run(&args),
        Command::Operability(args) => cli::operability::run(&args),
        Command::Study(args) => cli::study::run(&args),
        Command::Control(args) => cli::control::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => cli::common::fail(&*e),
    }
}
