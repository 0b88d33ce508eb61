//! `polywear run SCENARIO [--out DIR] [--set K=V]... [--resume] [--progress auto|always|never]`
//!
//! The long-term wear prediction. After every iteration everything of that iteration is
//! written atomically (polygon, spectrum, channels, the resumable state last), then
//! `evolution.csv` and `manifest.json`; a run killed at any moment loses no finished
//! iteration, and `--resume` continues from the last one with the same final result.

use crate::error::{CliError, CliResult};
use crate::io::{now_rfc3339, write_atomic, Manifest};
use crate::scenario_io;
use polywear::run::{PassRecord, WearRun};
use polywear_evolution::{
    polygon_csv, polygons_csv, spectrum, spectrum_csv, summarize, wheel_name, EvolutionObserver,
    EvolutionState, IterationReport,
};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// When to draw the progress bar.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Progress {
    /// When stderr is a terminal.
    Auto,
    /// Always.
    Always,
    /// Never.
    Never,
}

/// Arguments of `polywear run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML file or preset name (`polywear preset list`).
    pub scenario: String,
    /// Output folder (default `runs/<name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a scenario key: `--set operation.speed_kmh=65` (TOML value syntax; a bare
    /// word is a string). Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Continue an interrupted run from its last finished iteration.
    #[arg(long)]
    pub resume: bool,
    /// Progress bar on stderr.
    #[arg(long, value_enum, default_value_t = Progress::Auto)]
    pub progress: Progress,
}

/// Folder of iteration `i`.
pub fn iteration_dir(out: &Path, i: usize) -> PathBuf {
    out.join("iterations").join(format!("{i:03}"))
}

/// The last iteration whose state file exists (the state is written last).
fn last_finished(out: &Path) -> Option<(usize, PathBuf)> {
    let dir = out.join("iterations");
    let mut best: Option<(usize, PathBuf)> = None;
    for e in std::fs::read_dir(&dir).ok()?.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        if let Ok(i) = name.parse::<usize>() {
            let st = e.path().join("state.json");
            if st.is_file() && best.as_ref().is_none_or(|(b, _)| i > *b) {
                best = Some((i, st));
            }
        }
    }
    best
}

/// Writes the files of a run after each iteration.
pub struct RunWriter {
    out: PathBuf,
    manifest: Manifest,
    max_order: usize,
    polygon_points: usize,
    report_wheel: usize,
    min_order: usize,
    rows: Vec<String>,
    wall_start: Instant,
    wall_before: f64,
    pass_wall_s: f64,
    pass_sim_s: f64,
    bar: Option<indicatif::ProgressBar>,
    /// `evolution.coherence_threshold > 0`: every wheel's update should have its coherence
    /// split (a wheel without one had all its wheel-locked wear scaled by k).
    split_expected: bool,
}

impl RunWriter {
    fn evolution_row(&self, state: &EvolutionState) -> CliResult<String> {
        let p = &state.polygons[self.report_wheel];
        let sp = spectrum(p, self.max_order).map_err(|e| CliError::compute(e.to_string()))?;
        let s = summarize(p, &sp, self.min_order);
        Ok(format!(
            "{},{},{},{},{},{}",
            state.iteration,
            state.mileage_km,
            s.rms_um,
            s.peak_to_peak_um,
            s.dominant_order,
            s.dominant_level_db
        ))
    }

    /// Write the files of the state's iteration (polygon, spectrum, optional channels, then
    /// the state itself).
    fn write_iteration(&self, state: &EvolutionState, record: Option<&PassRecord>) -> CliResult {
        let dir = iteration_dir(&self.out, state.iteration);
        let p = &state.polygons[self.report_wheel];
        write_atomic(
            &dir.join("polygon.csv"),
            polygon_csv(p, self.polygon_points).as_bytes(),
        )?;
        let sp = spectrum(p, self.max_order).map_err(|e| CliError::compute(e.to_string()))?;
        write_atomic(&dir.join("spectrum.csv"), spectrum_csv(&sp).as_bytes())?;
        // The reported wheel first (the plain `radius_deviation_um` column), then every wheel
        // as `radius_deviation_um_<wheel>`.
        // (`polygons_csv` names the columns after the first with `names`.)
        let names: Vec<String> = (0..state.polygons.len()).map(wheel_name).collect();
        let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let mut polys: Vec<&polywear_evolution::WheelPolygon> = vec![p];
        polys.extend(state.polygons.iter());
        write_atomic(
            &dir.join("polygon_wheels.csv"),
            polygons_csv(&polys, &name_refs, self.polygon_points).as_bytes(),
        )?;
        // The channels of a pass belong to the polygon the pass was made on (CONTRACT.md):
        // the pass of iteration N runs on the polygon of iteration N − 1.
        if let Some(rec) = record {
            if rec.channel_names.len() > 1 && state.iteration > 0 {
                let on = iteration_dir(&self.out, state.iteration - 1);
                write_atomic(&on.join("channels.csv"), rec.channels_csv().as_bytes())?;
            }
        }
        write_atomic(&dir.join("state.json"), state.to_json().as_bytes())
    }

    fn write_evolution(&self) -> CliResult {
        let mut text = String::from(
            "iteration,mileage_km,rms_um,peak_to_peak_um,dominant_order,dominant_level_db\n",
        );
        for r in &self.rows {
            text.push_str(r);
            text.push('\n');
        }
        write_atomic(&self.out.join("evolution.csv"), text.as_bytes())
    }

    fn wall_s(&self) -> f64 {
        self.wall_before + self.wall_start.elapsed().as_secs_f64()
    }
}

impl EvolutionObserver<PassRecord> for RunWriter {
    type Error = CliError;

    fn started(&mut self, state: &EvolutionState) -> Result<(), CliError> {
        if state.iteration == 0 {
            self.write_iteration(state, None)?;
            self.rows = vec![self.evolution_row(state)?];
            self.write_evolution()?;
        }
        if let Some(b) = &self.bar {
            b.set_position(state.iteration as u64);
        }
        Ok(())
    }

    fn iteration_done(
        &mut self,
        state: &EvolutionState,
        report: &IterationReport,
        record: PassRecord,
    ) -> Result<(), CliError> {
        self.pass_wall_s += record.wall_s;
        self.pass_sim_s += record.simulated_s_total;
        // the update of every wheel (k, mean loss, coherent share, bound), before state.json
        let dir = iteration_dir(&self.out, state.iteration);
        let text =
            serde_json::to_string_pretty(report).map_err(|e| CliError::compute(e.to_string()))?;
        write_atomic(&dir.join("update.json"), text.as_bytes())?;
        self.write_iteration(state, Some(&record))?;
        self.rows.truncate(state.iteration);
        self.rows.push(self.evolution_row(state)?);
        self.write_evolution()?;
        if report.bound_binding() {
            self.manifest.warnings.push(format!(
                "iteration {}: the change per iteration was bounded (evolution.max_change_*)",
                state.iteration
            ));
        }
        if self.split_expected {
            let without: Vec<String> = report
                .wheels
                .iter()
                .enumerate()
                .filter(|(_, w)| w.revolution_samples == 0)
                .map(|(i, _)| polywear_evolution::wheel_name(i))
                .collect();
            if !without.is_empty() {
                self.manifest.warnings.push(format!(
                    "iteration {}: no coherence split for wheel(s) {}: fewer than two complete revolutions were measured (or the paired passes' revolution counts differed), so all their wheel-locked wear was scaled by k (Eq. 10 as written) and the revolution-to-revolution scatter with it; set evolution.pass_revolutions >= 2 (physics.md \"Scaling a short pass\")",
                    state.iteration,
                    without.join(", ")
                ));
            }
        }
        let it = state.iteration;
        self.manifest.warnings.extend(
            record
                .warnings
                .iter()
                .map(|w| format!("iteration {it}: {w}")),
        );
        self.manifest.iterations_done = state.iteration;
        self.manifest.simulated_s = state.simulated_time_s;
        self.manifest.wall_s = self.wall_s();
        if self.pass_wall_s > 0.0 {
            self.manifest.simulated_s_per_wall_s = self.pass_sim_s / self.pass_wall_s;
        }
        self.manifest.write(&self.out)?;
        if let Some(b) = &self.bar {
            b.set_position(state.iteration as u64);
            b.set_message(format!("{:.0} km", state.mileage_km));
        }
        Ok(())
    }
}

/// Run `polywear run`.
pub fn run(args: &Args) -> CliResult {
    let loaded = scenario_io::load(&args.scenario, &args.set)?;
    let sc = &loaded.scenario;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(&sc.name));
    let resolved = sc.to_toml();
    let resolved_path = out.join("scenario.resolved.toml");

    let mut wall_before = 0.0;
    let mut started = now_rfc3339();
    let mut warnings = Vec::new();
    let state = if args.resume {
        let prev = std::fs::read_to_string(&resolved_path).map_err(|e| {
            CliError::input(format!(
                "--resume: {}: {e} (is this the folder of an earlier run?)",
                resolved_path.display()
            ))
        })?;
        // The same scenario, except that the number of iterations may grow (extending a run).
        let same = polywear::load::from_text::<polywear::Scenario>(
            &resolved_path.display().to_string(),
            &prev,
        )
        .map(|mut p| {
            p.evolution.iterations = sc.evolution.iterations;
            p == *sc
        })
        .unwrap_or(false);
        if !same {
            return Err(CliError::input(format!(
                "--resume: the scenario differs from the one in {} (resume with the same scenario and --set values — only evolution.iterations may change — or start a new run)",
                resolved_path.display()
            )));
        }
        if let Ok(m) = Manifest::read(&out) {
            wall_before = m.wall_s;
            started = m.started;
            warnings = m.warnings;
        }
        match last_finished(&out) {
            Some((_, st)) => {
                let text = std::fs::read_to_string(&st)
                    .map_err(|e| CliError::input(format!("{}: {e}", st.display())))?;
                EvolutionState::from_json(&text)
                    .map_err(|e| CliError::input(format!("{}: {e}", st.display())))?
            }
            None => {
                polywear::run::initial_state(&loaded).map_err(|e| CliError::input(e.to_string()))?
            }
        }
    } else {
        if out.join("iterations").exists() {
            // a fresh run replaces an earlier one in the same folder: say so (`--resume`
            // continues it instead)
            eprintln!(
                "note: {} held a run; starting afresh replaces it (use --resume to continue it, or --out for another folder)",
                out.display()
            );
            std::fs::remove_dir_all(out.join("iterations"))
                .map_err(|e| CliError::compute(format!("cannot clear {}: {e}", out.display())))?;
        }
        polywear::run::initial_state(&loaded).map_err(|e| CliError::input(e.to_string()))?
    };
    write_atomic(&resolved_path, resolved.as_bytes())?;

    let mut pass: WearRun =
        polywear::run::prepare(&loaded).map_err(|e| CliError::input(e.to_string()))?;

    let total = sc.evolution.iterations as u64;
    let show = match args.progress {
        Progress::Always => true,
        Progress::Never => false,
        Progress::Auto => std::io::stderr().is_terminal(),
    };
    let bar = show.then(|| {
        let b = indicatif::ProgressBar::new(total);
        if args.progress == Progress::Always {
            b.set_draw_target(indicatif::ProgressDrawTarget::stderr_with_hz(4));
        }
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} iteration {pos}/{len} [{bar:30}] {msg} · elapsed {elapsed} · ETA {eta}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        b
    });

    let manifest = Manifest {
        version: env!("CARGO_PKG_VERSION").to_string(),
        status: "running".into(),
        iterations_done: state.iteration,
        wall_s: wall_before,
        simulated_s: state.simulated_time_s,
        started,
        finished: None,
        error: None,
        warnings,
        simulated_s_per_wall_s: 0.0,
    };
    manifest.write(&out)?;
    let mut writer = RunWriter {
        out: out.clone(),
        manifest,
        max_order: sc.output.max_order,
        polygon_points: sc.output.polygon_points,
        report_wheel: sc.output.report_wheel_index(),
        min_order: sc.output.dominant_min_order,
        rows: Vec::new(),
        wall_start: Instant::now(),
        wall_before,
        pass_wall_s: 0.0,
        pass_sim_s: 0.0,
        bar,
        split_expected: sc.evolution.coherence_threshold > 0.0,
    };
    if state.iteration > 0 {
        // Rebuild the evolution rows of the finished iterations from their states.
        for i in 0..=state.iteration {
            let st = iteration_dir(&out, i).join("state.json");
            let text = std::fs::read_to_string(&st)
                .map_err(|e| CliError::input(format!("{}: {e}", st.display())))?;
            let s = EvolutionState::from_json(&text)
                .map_err(|e| CliError::input(format!("{}: {e}", st.display())))?;
            writer.rows.push(writer.evolution_row(&s)?);
        }
    }
    let result = polywear_evolution::run_evolution(&sc.evolution, state, &mut pass, &mut writer);
    if let Some(b) = &writer.bar {
        b.finish_and_clear();
    }
    match result {
        Ok(_) => {
            writer.manifest.status = "complete".into();
            writer.manifest.finished = Some(now_rfc3339());
            writer.manifest.wall_s = writer.wall_s();
            writer.manifest.write(&out)?;
            if sc.output.plots {
                crate::cmd_report::build_report(&out)?;
            }
            print_warnings(&writer.manifest.warnings);
            eprintln!(
                "polywear run: {} iterations, results in {}",
                writer.manifest.iterations_done,
                out.display()
            );
            Ok(())
        }
        Err(e) => {
            let msg = e.to_string();
            writer.manifest.status = "failed".into();
            writer.manifest.error = Some(msg.clone());
            writer.manifest.finished = Some(now_rfc3339());
            writer.manifest.wall_s = writer.wall_s();
            let _ = writer.manifest.write(&out);
            Err(CliError::compute(msg))
        }
    }
}

/// The run's warnings on stderr (all of them are in `manifest.json`): the first
/// [`MAX_PRINTED_WARNINGS`], then how many more there are.
fn print_warnings(warnings: &[String]) {
    for w in warnings.iter().take(MAX_PRINTED_WARNINGS) {
        eprintln!("warning: {w}");
    }
    if warnings.len() > MAX_PRINTED_WARNINGS {
        eprintln!(
            "warning: … and {} more (manifest.json lists them all)",
            warnings.len() - MAX_PRINTED_WARNINGS
        );
    }
}

/// Warnings printed on stderr at the end of a run.
const MAX_PRINTED_WARNINGS: usize = 10;
