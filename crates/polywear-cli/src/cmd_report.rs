//! `polywear report DIR`: rebuild `report.html` and `plots/*.svg` of a finished or
//! interrupted run, from the files the run wrote.

use crate::error::{CliError, CliResult};
use crate::io::{write_atomic, Manifest};
use crate::svg::{level_map, line_chart, polar_chart, Series};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Arguments of `polywear report`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The run folder (the `--out` of `polywear run`).
    pub dir: PathBuf,
}

/// Run `polywear report`.
pub fn run(args: &Args) -> CliResult {
    if !args.dir.join("manifest.json").is_file() {
        return Err(CliError::input(format!(
            "{}: no manifest.json here (is it the folder of a `polywear run`?)",
            args.dir.display()
        )));
    }
    build_report(&args.dir)?;
    println!("{}", args.dir.join("report.html").display());
    Ok(())
}

/// A numeric CSV table: header and rows.
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Read a CSV with a header line and numeric fields (empty fields → NaN).
    pub fn read(path: &Path) -> CliResult<Table> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
        let mut lines = text
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| CliError::input(format!("{}: empty file", path.display())))?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let mut rows = Vec::new();
        for (i, l) in lines.enumerate() {
            let row: Vec<f64> = l
                .split(',')
                .map(|s| s.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect();
            if row.len() != header.len() {
                return Err(CliError::input(format!(
                    "{}:{}: {} fields, the header has {}",
                    path.display(),
                    i + 2,
                    row.len(),
                    header.len()
                )));
            }
            rows.push(row);
        }
        Ok(Table { header, rows })
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.header.iter().position(|h| h == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

fn iteration_dirs(dir: &Path) -> Vec<(usize, PathBuf)> {
    let mut v: Vec<(usize, PathBuf)> = std::fs::read_dir(dir.join("iterations"))
        .map(|rd| {
            rd.flatten()
                .filter_map(|e| {
                    let i = e.file_name().to_string_lossy().parse::<usize>().ok()?;
                    e.path()
                        .join("polygon.csv")
                        .is_file()
                        .then(|| (i, e.path()))
                })
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The iterations shown as separate curves: the first, a few in between and the last.
fn chosen(its: &[(usize, PathBuf)]) -> Vec<(usize, PathBuf)> {
    if its.len() <= 5 {
        return its.to_vec();
    }
    let n = its.len() - 1;
    let mut idx: Vec<usize> = (0..5).map(|k| k * n / 4).collect();
    idx.dedup();
    idx.into_iter().map(|k| its[k].clone()).collect()
}

/// Build `plots/*.svg` and `report.html` in `dir`.
pub fn build_report(dir: &Path) -> CliResult {
    let plots = dir.join("plots");
    let manifest = Manifest::read(dir).ok();
    let its = iteration_dirs(dir);
    let show = chosen(&its);
    let mut figures: Vec<(String, String)> = Vec::new();

    // Polygon, orthogonal and polar (seed Figures 5, 13 left).
    let mut ortho = Vec::new();
    for (i, d) in &show {
        let t = Table::read(&d.join("polygon.csv"))?;
        let (Some(a), Some(r)) = (t.column("angle_deg"), t.column("radius_deviation_um")) else {
            continue;
        };
        ortho.push(Series {
            label: format!("iteration {i}"),
            points: a.into_iter().zip(r).collect(),
        });
    }
    if !ortho.is_empty() {
        figures.push((
            "polygon.svg".into(),
            line_chart(
                "Wheel out-of-roundness (reported wheel)",
                "angle around the wheel (deg)",
                "radius deviation (µm)",
                &ortho,
            ),
        ));
        figures.push((
            "polygon_polar.svg".into(),
            polar_chart("Wheel out-of-roundness, polar", "µm", &ortho),
        ));
    }

    // Levels by order per iteration (seed Figure 13 right).
    let mut levels = Vec::new();
    for (i, d) in &show {
        let t = Table::read(&d.join("spectrum.csv"))?;
        if let (Some(o), Some(l)) = (t.column("order"), t.column("level_db")) {
            levels.push(Series {
                label: format!("iteration {i}"),
                points: o.into_iter().zip(l).collect(),
            });
        }
    }
    if !levels.is_empty() {
        figures.push((
            "levels.svg".into(),
            line_chart(
                "Roughness level by harmonic order",
                "harmonic order",
                "level (dB re 1 µm, rms)",
                &levels,
            ),
        ));
    }

    // Order × iteration level map.
    let mut z = Vec::new();
    let mut orders = Vec::new();
    let mut rows = Vec::new();
    for (i, d) in &its {
        let t = Table::read(&d.join("spectrum.csv"))?;
        if let (Some(o), Some(l)) = (t.column("order"), t.column("level_db")) {
            orders = o;
            z.push(l);
            rows.push(*i as f64);
        }
    }
    if !z.is_empty() {
        figures.push((
            "evolution_map.svg".into(),
            level_map(
                "Evolution of the harmonic levels",
                "harmonic order",
                "iteration",
                &orders,
                &rows,
                &z,
                "dB re 1 µm",
            ),
        ));
    }

    // Evolution table and curve.
    let evo = Table::read(&dir.join("evolution.csv")).ok();
    if let Some(t) = &evo {
        if let (Some(m), Some(rms), Some(dl)) = (
            t.column("mileage_km"),
            t.column("rms_um"),
            t.column("dominant_level_db"),
        ) {
            figures.push((
                "evolution.svg".into(),
                line_chart(
                    "Growth of the out-of-roundness",
                    "mileage (km)",
                    "rms (µm) / dominant level (dB re 1 µm)",
                    &[
                        Series {
                            label: "rms (µm)".into(),
                            points: m.iter().copied().zip(rms).collect(),
                        },
                        Series {
                            label: "dominant level (dB)".into(),
                            points: m.iter().copied().zip(dl).collect(),
                        },
                    ],
                ),
            ));
        }
    }

    // Channels of the last iteration that has them (seed Figures 7–12).
    if let Some((i, d)) = its
        .iter()
        .rev()
        .find(|(_, d)| d.join("channels.csv").is_file())
    {
        let t = Table::read(&d.join("channels.csv"))?;
        figures.extend(channel_figures(&t, &format!("iteration {i}")));
    }
    if dir.join("channels.csv").is_file() {
        let t = Table::read(&dir.join("channels.csv"))?;
        figures.extend(channel_figures(&t, "pass"));
    }

    for (name, svg) in &figures {
        write_atomic(&plots.join(name), svg.as_bytes())?;
    }
    let html = report_html(dir, manifest.as_ref(), evo.as_ref(), &figures);
    write_atomic(&dir.join("report.html"), html.as_bytes())
}

/// Time-history and spectrum figures of recorded channels (at most a handful).
pub fn channel_figures(t: &Table, label: &str) -> Vec<(String, String)> {
    let Some(time) = t.column("time_s") else {
        return Vec::new();
    };
    let mut figs = Vec::new();
    for name in t.header.iter().filter(|h| *h != "time_s").take(8) {
        let Some(y) = t.column(name) else { continue };
        figs.push((
            format!("channel_{name}.svg"),
            line_chart(
                &format!("{name} ({label})"),
                "time (s)",
                name,
                &[Series {
                    label: name.clone(),
                    points: time.iter().copied().zip(y.iter().copied()).collect(),
                }],
            ),
        ));
        let (f, a) = crate::cmd_simulate::amplitude_spectrum(&time, &y);
        if !f.is_empty() {
            figs.push((
                format!("spectrum_{name}.svg"),
                line_chart(
                    &format!("Spectrum of {name} ({label})"),
                    "frequency (Hz)",
                    "amplitude",
                    &[Series {
                        label: name.clone(),
                        points: f.into_iter().zip(a).filter(|(f, _)| *f <= 500.0).collect(),
                    }],
                ),
            ));
        }
    }
    figs
}

fn report_html(
    dir: &Path,
    m: Option<&Manifest>,
    evo: Option<&Table>,
    figures: &[(String, String)],
) -> String {
    let esc = crate::svg::esc;
    let mut h = String::new();
    let title = dir
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| "run".into());
    let _ = writeln!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>polywear — {t}</title>\n<style>body{{font-family:Helvetica,Arial,sans-serif;max-width:1000px;margin:2em auto;color:#222}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 8px;text-align:right}}pre{{background:#f6f6f6;padding:1em;overflow:auto;max-height:30em}}figure{{margin:1em 0}}</style></head><body>\n<h1>polywear run: {t}</h1>",
        t = esc(&title)
    );
    if let Some(m) = m {
        let _ = writeln!(
            h,
            "<h2>Run</h2><table><tr><th>status</th><td>{}</td></tr><tr><th>iterations done</th><td>{}</td></tr><tr><th>wall time</th><td>{:.1} s</td></tr><tr><th>simulated time</th><td>{:.2} s</td></tr><tr><th>simulated s per wall s</th><td>{:.2}</td></tr><tr><th>started</th><td>{}</td></tr><tr><th>finished</th><td>{}</td></tr><tr><th>version</th><td>{}</td></tr></table>",
            esc(&m.status),
            m.iterations_done,
            m.wall_s,
            m.simulated_s,
            m.simulated_s_per_wall_s,
            esc(&m.started),
            esc(m.finished.as_deref().unwrap_or("–")),
            esc(&m.version)
        );
        if let Some(e) = &m.error {
            let _ = writeln!(h, "<p><b>Error:</b> {}</p>", esc(e));
        }
        if !m.warnings.is_empty() {
            h.push_str("<h3>Warnings</h3><ul>");
            for w in &m.warnings {
                let _ = write!(h, "<li>{}</li>", esc(w));
            }
            h.push_str("</ul>\n");
        }
    }
    h.push_str("<h2>Figures</h2>\n");
    for (name, svg) in figures {
        let _ = writeln!(
            h,
            "<figure>{svg}<figcaption>{}</figcaption></figure>",
            esc(name)
        );
    }
    if let Some(t) = evo {
        h.push_str("<h2>Evolution</h2><table><tr>");
        for c in &t.header {
            let _ = write!(h, "<th>{}</th>", esc(c));
        }
        h.push_str("</tr>");
        for r in &t.rows {
            h.push_str("<tr>");
            for v in r {
                let _ = write!(h, "<td>{}</td>", crate::io::num(*v));
            }
            h.push_str("</tr>");
        }
        h.push_str("</table>\n");
    }
    update_table(&mut h, dir);
    if let Ok(s) = std::fs::read_to_string(dir.join("scenario.resolved.toml")) {
        let _ = writeln!(h, "<h2>Resolved scenario</h2><pre>{}</pre>", esc(&s));
    }
    h.push_str("</body></html>\n");
    h
}

/// The wear update of every iteration (`iterations/NNN/update.json`), over the 8 wheels: k,
/// the largest change applied, whether the bound bound, the revolutions sampled and the range
/// of the coherent share (physics.md, "Scaling a short pass without scaling its noise").
fn update_table(h: &mut String, dir: &Path) {
    let mut rows = Vec::new();
    for (i, d) in iteration_dirs(dir) {
        let Ok(text) = std::fs::read_to_string(d.join("update.json")) else {
            continue;
        };
        let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else {
            continue;
        };
        let Some(wheels) = v["wheels"].as_array() else {
            continue;
        };
        let f = |w: &serde_json::Value, k: &str| w[k].as_f64().unwrap_or(f64::NAN);
        let k = wheels.first().map(|w| f(w, "k_scale")).unwrap_or(f64::NAN);
        let change = wheels
            .iter()
            .map(|w| f(w, "change_max_um"))
            .fold(0.0, f64::max);
        let bound = wheels
            .iter()
            .any(|w| w["bound_binding"].as_bool() == Some(true));
        let revs = wheels
            .iter()
            .map(|w| w["revolution_samples"].as_u64().unwrap_or(0))
            .min()
            .unwrap_or(0);
        let coh = wheels.iter().map(|w| f(w, "coherent_fraction"));
        let (lo, hi) = coh.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            (a.min(c), b.max(c))
        });
        rows.push((i, k, change, bound, revs, lo, hi));
    }
    if rows.is_empty() {
        return;
    }
    h.push_str("<h2>Wear update per iteration</h2><table><tr><th>iteration</th><th>k</th><th>largest change (µm, all wheels)</th><th>bounded</th><th>revolutions sampled</th><th>coherent share (min–max over wheels)</th></tr>");
    for (i, k, change, bound, revs, lo, hi) in rows {
        let _ = write!(
            h,
            "<tr><td>{i}</td><td>{k:.3e}</td><td>{change:.3}</td><td>{}</td><td>{revs}</td><td>{lo:.3}–{hi:.3}</td></tr>",
            if bound { "yes" } else { "no" }
        );
    }
    h.push_str("</table>\n");
}
