//! `polywear modes SCENARIO [--json] [--export-modes FILE]`.

use crate::error::{CliError, CliResult};
use crate::scenario_io;

/// Arguments of `polywear modes`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML file or preset name.
    pub scenario: String,
    /// Print JSON: `{"wheelset": [{"index", "frequency_hz", "name"}...], "track": {...}}`.
    #[arg(long)]
    pub json: bool,
    /// Write the wheelset's modes in the modal file format (docs/guide/modal-files.md) to FILE.
    #[arg(long, value_name = "FILE")]
    pub export_modes: Option<std::path::PathBuf>,
    /// Override a scenario key (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Run `polywear modes`.
pub fn run(args: &Args) -> CliResult {
    let loaded = scenario_io::load(&args.scenario, &args.set)?;
    let sc = &loaded.scenario;
    let report = polywear::modes::modes_in(sc, &loaded.base_dir)
        .map_err(|e| CliError::input(e.to_string()))?;
    if let Some(path) = &args.export_modes {
        let set = polywear_vehicle::wheelset_modes(&polywear::modes::resolved_wheelset(
            sc,
            &loaded.base_dir,
        ))
        .map_err(|e| CliError::input(format!("wheelset: {e}")))?;
        crate::io::write_atomic(path, set.to_json_string().as_bytes())?;
    }
    if args.json {
        let text =
            serde_json::to_string_pretty(&report).map_err(|e| CliError::compute(e.to_string()))?;
        println!("{text}");
    } else {
        println!(
            "Wheelset (free, flexible modes up to {} Hz):",
            sc.wheelset.max_mode_frequency_hz
        );
        for m in &report.wheelset {
            println!("  {:>3}  {:>8.2} Hz  {}", m.index, m.frequency_hz, m.name);
        }
        let t = &report.track;
        if t.track_model == "lumped" {
            println!("Track (the lumped track of Model-I, under one wheel):");
        } else {
            println!("Track:");
        }
        if t.track_model == "lumped" {
            println!(
                "  pinned-pinned (Euler)   {:>8.1} Hz  (a continuous rail's; the lumped track has none)",
                t.pinned_pinned_hz
            );
        } else {
            println!("  pinned-pinned (Euler)   {:>8.1} Hz", t.pinned_pinned_hz);
        }
        if let Some(f) = t.pinned_pinned_model_hz {
            println!("  pinned-pinned (model)   {f:>8.1} Hz");
        }
        println!("  rail on pad             {:>8.1} Hz", t.rail_on_pad_hz);
        println!("  full-track resonance    {:>8.1} Hz", t.full_track_hz);
        println!(
            "  P2 (unsprung {:.0} kg on {:.3e} N/m, track mass {:.0} kg)  {:>6.1} Hz",
            t.unsprung_mass_kg, t.static_stiffness_n_per_m, t.track_mass_kg, t.p2_hz
        );
        if let [_, f2, f3] = t.wheel_on_track_hz[..] {
            println!(
                "  wheel and rail on the pads against the sleeper  {f2:>6.1} Hz (the lumped track's own; then {f3:.1} Hz)"
            );
        }
        let v = sc.operation.speed_m_s();
        let c = sc.wheelset.circumference_m;
        println!(
            "Polygon orders whose passing frequency n·v/C meets a wheelset mode at {} km/h (orders up to output.max_order = {}):",
            sc.operation.speed_kmh, sc.output.max_order
        );
        if !sc.model.flexibility.flexible_wheelset() {
            println!(
                "  (model.flexibility = {:?}: the rigid wheelset of this model has none of these modes)",
                sc.model.flexibility
            );
        }
        for m in report
            .wheelset
            .iter()
            .filter(|m| m.frequency_hz * c / v <= sc.output.max_order as f64)
        {
            println!(
                "  {:>8.2} Hz  ↔  order {:.1}",
                m.frequency_hz,
                m.frequency_hz * c / v
            );
        }
        println!("  P2 {:>8.1} Hz  ↔  order {:.1}", t.p2_hz, t.p2_hz * c / v);
    }
    Ok(())
}
