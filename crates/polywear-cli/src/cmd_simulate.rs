//! `polywear simulate SCENARIO [--out DIR] [--set K=V]...`: one dynamics pass on the
//! scenario's initial wheel, with no wear update (the seed's Figures 7–12).

use crate::error::{CliError, CliResult};
use crate::io::write_atomic;
use crate::scenario_io;
use std::path::PathBuf;

/// Arguments of `polywear simulate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML file or preset name.
    pub scenario: String,
    /// Output folder (default `runs/<name>-simulate`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a scenario key (repeatable), as for `polywear run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Single-sided amplitude spectrum of a uniformly sampled signal (mean removed):
/// frequencies (Hz) and amplitudes `2|X_k|/N` in the signal's unit.
pub fn amplitude_spectrum(time_s: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = y.len().min(time_s.len());
    if n < 8 {
        return (Vec::new(), Vec::new());
    }
    let dt = (time_s[n - 1] - time_s[0]) / (n - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        return (Vec::new(), Vec::new());
    }
    let mean = y[..n].iter().sum::<f64>() / n as f64;
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut input: Vec<f64> = y[..n]
        .iter()
        .map(|v| if v.is_finite() { v - mean } else { 0.0 })
        .collect();
    let mut out = fft.make_output_vec();
    if fft.process(&mut input, &mut out).is_err() {
        return (Vec::new(), Vec::new());
    }
    let df = 1.0 / (n as f64 * dt);
    let f = (0..out.len()).map(|k| k as f64 * df).collect();
    let a = out.iter().map(|c| 2.0 * c.norm() / n as f64).collect();
    (f, a)
}

/// Frequency of the largest spectral peak above `f_min_hz`.
pub fn peak_frequency(time_s: &[f64], y: &[f64], f_min_hz: f64) -> Option<f64> {
    let (f, a) = amplitude_spectrum(time_s, y);
    f.iter()
        .zip(&a)
        .filter(|(f, _)| **f > f_min_hz)
        .max_by(|x, y| x.1.total_cmp(y.1))
        .map(|(f, _)| *f)
}

/// `summary.json` of a set of channels: per channel rms, min, max, the peak frequency
/// above 5 Hz and the resolution of that frequency (the spectrum's bin width 1/T: a short
/// record cannot place a peak better than this).
pub fn channel_summary(
    names: &[String],
    time_s: &[f64],
    columns: &[Vec<f64>],
) -> serde_json::Value {
    let mut map = serde_json::Map::new();
    for (name, y) in names.iter().zip(columns) {
        let n = y.len().max(1) as f64;
        let rms = (y.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
        let min = y.iter().copied().fold(f64::INFINITY, f64::min);
        let max = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let peak = peak_frequency(time_s, y, 5.0);
        // The spectrum's bin width 1/T: a peak frequency is known only to this.
        let span = match (time_s.first(), time_s.last()) {
            (Some(a), Some(b)) if b > a => b - a,
            _ => 0.0,
        };
        let n = time_s.len().max(2) as f64;
        let resolution = if span > 0.0 {
            (n - 1.0) / (n * span)
        } else {
            0.0
        };
        map.insert(
            name.clone(),
            serde_json::json!({
                "rms": rms,
                "min": if min.is_finite() { min } else { 0.0 },
                "max": if max.is_finite() { max } else { 0.0 },
                "peak_frequency_hz": peak,
                "frequency_resolution_hz": resolution,
            }),
        );
    }
    serde_json::Value::Object(map)
}

/// Run `polywear simulate`.
pub fn run(args: &Args) -> CliResult {
    let loaded = scenario_io::load(&args.scenario, &args.set)?;
    let sc = &loaded.scenario;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("{}-simulate", sc.name)));
    write_atomic(&out.join("scenario.resolved.toml"), sc.to_toml().as_bytes())?;
    let sim = polywear::run::simulate(&loaded).map_err(|e| match e {
        polywear::run::RunError::Input(m) => CliError::input(m),
        polywear::run::RunError::Compute(m) => CliError::compute(m),
    })?;
    for w in &sim.record.warnings {
        eprintln!("warning: {w}");
    }
    write_atomic(
        &out.join("channels.csv"),
        sim.record.channels_csv().as_bytes(),
    )?;
    let time = sim.record.column("time_s").unwrap_or_default();
    let names: Vec<String> = sim
        .record
        .channel_names
        .iter()
        .filter(|n| *n != "time_s")
        .cloned()
        .collect();
    let cols: Vec<Vec<f64>> = names
        .iter()
        .map(|n| sim.record.column(n).unwrap_or_default())
        .collect();
    let mut summary = serde_json::Map::new();
    summary.insert("channels".into(), channel_summary(&names, &time, &cols));
    for (k, v) in &sim.extra {
        summary.insert(k.clone(), v.clone());
    }
    summary.insert("wall_s".into(), serde_json::json!(sim.record.wall_s));
    summary.insert(
        "simulated_s".into(),
        serde_json::json!(sim.record.simulated_s_total),
    );
    summary.insert(
        "simulated_s_per_wall_s".into(),
        serde_json::json!(if sim.record.wall_s > 0.0 {
            sim.record.simulated_s_total / sim.record.wall_s
        } else {
            0.0
        }),
    );
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(summary))
        .map_err(|e| CliError::compute(e.to_string()))?;
    write_atomic(&out.join("summary.json"), text.as_bytes())?;
    if sc.output.plots {
        let t = crate::cmd_report::Table::read(&out.join("channels.csv"))?;
        for (name, svg) in crate::cmd_report::channel_figures(&t, "pass") {
            write_atomic(&out.join("plots").join(name), svg.as_bytes())?;
        }
    }
    eprintln!("polywear simulate: results in {}", out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 100 Hz sine of amplitude 2 sampled at 10 kHz over exactly 1 s sits on one FFT bin:
    /// its single-sided amplitude is 2 to round-off, the peak at 100 Hz exactly.
    #[test]
    fn spectrum_of_a_sine() {
        let t: Vec<f64> = (0..10_000).map(|i| i as f64 * 1e-4).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| 2.0 * (2.0 * std::f64::consts::PI * 100.0 * t).sin())
            .collect();
        let (f, a) = amplitude_spectrum(&t, &y);
        let k = a
            .iter()
            .enumerate()
            .max_by(|x, y| x.1.total_cmp(y.1))
            .unwrap()
            .0;
        assert!((f[k] - 100.0).abs() < 0.2, "{}", f[k]);
        assert!((a[k] - 2.0).abs() < 1e-3 * 2.0, "{}", a[k]);
        assert!((peak_frequency(&t, &y, 5.0).unwrap() - 100.0).abs() < 0.2);
    }
}
