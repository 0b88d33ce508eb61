//! The `polywear` binary: long-term polygonal wear of railway wheels.
//!
//! Each command lives in its own module `cmd_<name>.rs` with a clap `Args` struct and a
//! `run(&Args) -> CliResult` function. Exit codes: 0 success, 1 computation failed,
//! 2 bad input (CONTRACT.md).

mod cmd_compare;
mod cmd_contact;
mod cmd_field;
mod cmd_modes;
mod cmd_preset;
mod cmd_report;
mod cmd_run;
mod cmd_simulate;
mod cmd_spectrum;
mod cmd_sweep;
mod error;
mod io;
mod scenario_io;
mod svg;

use clap::{Parser, Subcommand};
use error::CliResult;

/// polywear — a validated simulator of the long-term polygonal wear of railway wheels.
#[derive(Parser, Debug)]
#[command(name = "polywear", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run the long-term polygonal wear prediction of a scenario.
    Run(cmd_run::Args),
    /// One dynamics pass on the scenario's initial wheel, with no wear update.
    Simulate(cmd_simulate::Args),
    /// Run a parameter sweep: the cartesian product of the values under [vary].
    Sweep(cmd_sweep::Args),
    /// Natural frequencies of the wheelset and characteristic frequencies of the track.
    Modes(cmd_modes::Args),
    /// Evaluate one wheel/rail contact patch: normal, tangential contact and wear.
    Contact(cmd_contact::Args),
    /// Harmonic analysis of a wheel out-of-roundness (polygon) file.
    Spectrum(cmd_spectrum::Args),
    /// Rebuild report.html and plots/ of a run.
    Report(cmd_report::Args),
    /// Overlay several runs (models, speeds) in one set of figures.
    Compare(cmd_compare::Args),
    /// List or show the built-in scenario presets.
    Preset(cmd_preset::Args),
    /// Countermeasure analyses: operation strategy and re-profiling.
    Field(cmd_field::Args),
}

fn dispatch(cli: &Cli) -> CliResult {
    match &cli.command {
        Command::Run(a) => cmd_run::run(a),
        Command::Simulate(a) => cmd_simulate::run(a),
        Command::Sweep(a) => cmd_sweep::run(a),
        Command::Modes(a) => cmd_modes::run(a),
        Command::Contact(a) => cmd_contact::run(a),
        Command::Spectrum(a) => cmd_spectrum::run(a),
        Command::Report(a) => cmd_report::run(a),
        Command::Compare(a) => cmd_compare::run(a),
        Command::Preset(a) => cmd_preset::run(a),
        Command::Field(a) => cmd_field::run(a),
    }
}

fn main() {
    // Rust ignores SIGPIPE, so a print to a closed pipe (`polywear modes | head -3`) would
    // panic; with the default action the process ends quietly, as a Unix tool does
    #[cfg(unix)]
    // SAFETY: called first in main, before any thread exists; SIG_DFL is a valid handler.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // clap prints help/version with exit 0 and usage errors with exit 2.
            e.exit();
        }
    };
    if let Err(e) = dispatch(&cli) {
        eprintln!("{e}");
        std::process::exit(e.exit_code());
    }
}
