//! `polywear sweep SWEEP.toml [--out DIR] [--jobs N] [--case I] [--collect]`
//!
//! The cartesian product of the values under `[vary]` (the last key varying fastest), each
//! case a `polywear run` into `DIR/case-NNN/`, in parallel over independent cases. On a
//! cluster, run one case per array task with `--case $TASK_ID`, then `--collect` once.

use crate::cmd_run::{self, Progress};
use crate::error::{CliError, CliResult};
use crate::io::write_atomic;
use crate::svg::{line_chart, Series};
use rayon::prelude::*;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Arguments of `polywear sweep`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The sweep file (`base`, `[set]`, `[vary]`).
    pub sweep: PathBuf,
    /// Output folder (default `runs/<sweep file name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Cases run at once (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run case I alone (for one task of a cluster array job).
    #[arg(long)]
    pub case: Option<usize>,
    /// Only collect `sweep.csv` and the figure from the finished cases.
    #[arg(long)]
    pub collect: bool,
    /// List the cases and exit.
    #[arg(long)]
    pub list: bool,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    base: String,
    #[serde(default)]
    set: toml::Table,
    #[serde(default)]
    vary: toml::Table,
}

/// One case: its number and its varied values.
#[derive(Clone, Debug)]
pub struct Case {
    /// 0-based number in the product order.
    pub index: usize,
    /// `(dotted key, value)` of every varied key.
    pub values: Vec<(String, toml::Value)>,
}

impl Case {
    /// Folder name.
    pub fn id(&self) -> String {
        format!("case-{:03}", self.index)
    }
}

/// The cartesian product, last key fastest.
pub fn cases(vary: &[(String, Vec<toml::Value>)]) -> Vec<Case> {
    let total: usize = vary.iter().map(|(_, v)| v.len()).product();
    (0..total)
        .map(|index| {
            let mut rem = index;
            let mut values = vec![(String::new(), toml::Value::Boolean(false)); vary.len()];
            for (k, (key, vals)) in vary.iter().enumerate().rev() {
                values[k] = (key.clone(), vals[rem % vals.len()].clone());
                rem /= vals.len();
            }
            Case { index, values }
        })
        .collect()
}

fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn flatten(prefix: &str, t: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(sub) => flatten(&key, sub, out),
            other => out.push((key, other.clone())),
        }
    }
}

/// Run `polywear sweep`.
pub fn run(args: &Args) -> CliResult {
    let label = args.sweep.display().to_string();
    let text = std::fs::read_to_string(&args.sweep)
        .map_err(|e| CliError::input(format!("{label}: {e}")))?;
    let file: SweepFile =
        polywear::load::from_text(&label, &text).map_err(|e| CliError::input(e.to_string()))?;
    let mut fixed = Vec::new();
    flatten("", &file.set, &mut fixed);
    let mut vary_flat = Vec::new();
    flatten("", &file.vary, &mut vary_flat);
    let mut vary = Vec::new();
    for (k, v) in vary_flat {
        match v {
            toml::Value::Array(a) if !a.is_empty() => vary.push((k, a)),
            _ => {
                return Err(CliError::input(format!(
                "{label}: key `vary.{k}`: a non-empty list of values is needed, e.g. [60.0, 70.0]"
            )))
            }
        }
    }
    let dir = args.sweep.parent().unwrap_or_else(|| Path::new("."));
    let base = if dir.join(&file.base).is_file() {
        dir.join(&file.base).to_string_lossy().to_string()
    } else {
        file.base.clone()
    };
    let out = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("runs").join(
            args.sweep
                .file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_else(|| "sweep".into()),
        )
    });
    let all = cases(&vary);
    let overrides = |c: &Case| -> Vec<String> {
        fixed
            .iter()
            .chain(c.values.iter())
            .map(|(k, v)| format!("{k}={v}"))
            .collect()
    };
    // Check every case's scenario before running any (exit 2 on a bad one).
    for c in &all {
        polywear::source::load_scenario(&base, &overrides(c)).map_err(|mut e| {
            // the case's values reach the scenario as overrides: a bad one is named by the
            // sweep file, the case and its [vary] values instead of `--set`
            if e.source == "--set" {
                let vals: Vec<String> = c
                    .values
                    .iter()
                    .map(|(k, v)| format!("{k}={}", value_text(v)))
                    .collect();
                e.source = format!(
                    "{label}: {} ([vary] {}; with [set])",
                    c.id(),
                    vals.join(", ")
                );
            }
            CliError::input(e.to_string())
        })?;
    }
    if args.list {
        for c in &all {
            let vals: Vec<String> = c
                .values
                .iter()
                .map(|(k, v)| format!("{k}={}", value_text(v)))
                .collect();
            println!("{}\t{}", c.index, vals.join(" "));
        }
        return Ok(());
    }
    let run_case = |c: &Case| -> CliResult {
        cmd_run::run(&cmd_run::Args {
            scenario: base.clone(),
            out: Some(out.join(c.id())),
            set: overrides(c),
            resume: false,
            progress: Progress::Never,
        })
    };
    if !args.collect {
        match args.case {
            Some(i) => {
                let c = all.get(i).ok_or_else(|| {
                    CliError::input(format!(
                        "--case {i}: the sweep has cases 0 ..= {}",
                        all.len() - 1
                    ))
                })?;
                run_case(c)?;
                if all.iter().all(|c| finished(&out.join(c.id()))) {
                    collect(&out, &all, &vary)?;
                }
                return Ok(());
            }
            None => {
                let jobs = args.jobs.unwrap_or_else(|| {
                    std::thread::available_parallelism()
                        .map(|n| n.get())
                        .unwrap_or(1)
                });
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(jobs.max(1))
                    .build()
                    .map_err(|e| CliError::compute(e.to_string()))?;
                let results: Vec<(usize, CliResult)> =
                    pool.install(|| all.par_iter().map(|c| (c.index, run_case(c))).collect());
                let failed: Vec<String> = results
                    .iter()
                    .filter_map(|(i, r)| r.as_ref().err().map(|e| format!("case {i}: {e}")))
                    .collect();
                collect(&out, &all, &vary)?;
                if !failed.is_empty() {
                    return Err(CliError::compute(failed.join("; ")));
                }
            }
        }
    } else {
        collect(&out, &all, &vary)?;
    }
    eprintln!(
        "polywear sweep: {} cases, {}",
        all.len(),
        out.join("sweep.csv").display()
    );
    Ok(())
}

fn finished(dir: &Path) -> bool {
    crate::io::Manifest::read(dir)
        .map(|m| m.status == "complete")
        .unwrap_or(false)
}

/// Write `sweep.csv` and `sweep.svg` from the cases' `evolution.csv`.
fn collect(out: &Path, all: &[Case], vary: &[(String, Vec<toml::Value>)]) -> CliResult {
    let mut csv = String::from("case");
    for (k, _) in vary {
        csv.push(',');
        csv.push_str(k);
    }
    csv.push_str(",status,dominant_order,dominant_level_db,rms_um\n");
    let mut points: Vec<Vec<(f64, f64, f64)>> = vec![Vec::new(); vary.len()];
    for c in all {
        let d = out.join(c.id());
        let status = crate::io::Manifest::read(&d)
            .map(|m| m.status)
            .unwrap_or_else(|_| "missing".into());
        let last = crate::cmd_report::Table::read(&d.join("evolution.csv"))
            .ok()
            .and_then(|t| {
                let o = t.column("dominant_order")?;
                let l = t.column("dominant_level_db")?;
                let r = t.column("rms_um")?;
                Some((*o.last()?, *l.last()?, *r.last()?))
            });
        csv.push_str(&c.index.to_string());
        for (_, v) in &c.values {
            csv.push(',');
            csv.push_str(&value_text(v));
        }
        csv.push(',');
        csv.push_str(&status);
        match last {
            Some((o, l, r)) if status == "complete" => {
                csv.push_str(&format!(",{o},{l},{r}\n"));
                for (k, (_, v)) in c.values.iter().enumerate() {
                    let x = v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
                    let x = x.unwrap_or_else(|| {
                        vary[k].1.iter().position(|w| w == v).unwrap_or(0) as f64
                    });
                    points[k].push((x, o, l));
                }
            }
            _ => csv.push_str(",,,\n"),
        }
    }
    write_atomic(&out.join("sweep.csv"), csv.as_bytes())?;
    for (k, (key, _)) in vary.iter().enumerate() {
        let mut p = points[k].clone();
        p.sort_by(|a, b| a.0.total_cmp(&b.0));
        let svg = line_chart(
            &format!("Sweep over {key}"),
            key,
            "dominant order / level (dB re 1 µm)",
            &[
                Series {
                    label: "dominant order".into(),
                    points: p.iter().map(|q| (q.0, q.1)).collect(),
                },
                Series {
                    label: "dominant level (dB)".into(),
                    points: p.iter().map(|q| (q.0, q.2)).collect(),
                },
            ],
        );
        let name = format!("sweep_{}.svg", key.replace('.', "_"));
        write_atomic(&out.join(name), svg.as_bytes())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_order_has_the_last_key_fastest() {
        let v = vec![
            (
                "a".to_string(),
                vec![toml::Value::Integer(1), toml::Value::Integer(2)],
            ),
            (
                "b".to_string(),
                vec![
                    toml::Value::String("x".into()),
                    toml::Value::String("y".into()),
                    toml::Value::String("z".into()),
                ],
            ),
        ];
        let c = cases(&v);
        assert_eq!(c.len(), 6);
        assert_eq!(value_text(&c[1].values[1].1), "y");
        assert_eq!(value_text(&c[1].values[0].1), "1");
        assert_eq!(value_text(&c[3].values[0].1), "2");
        assert_eq!(c[5].id(), "case-005");
    }

    /// CONTRACT.md's sweep example: the cases follow the file's key order (speed, then
    /// flexibility varying fastest), not the keys' alphabetical order (toml's default
    /// `BTreeMap` table would put `model.flexibility` first and make the speed vary fastest,
    /// so case 1 was 65 km/h Model-I instead of 60 km/h Model-II).
    #[test]
    fn cases_follow_the_file_order_of_the_vary_keys() {
        let text = "base = \"paper-flat-model-iii\"\n[set]\n\"evolution.iterations\" = 10\n\
                    [vary]\n\"operation.speed_kmh\" = [60.0, 65.0, 70.0, 75.0]\n\
                    \"model.flexibility\" = [\"I\", \"II\", \"III\"]\n";
        let file: SweepFile = polywear::load::from_text("sweep.toml", text).unwrap();
        let mut flat = Vec::new();
        flatten("", &file.vary, &mut flat);
        let vary: Vec<(String, Vec<toml::Value>)> = flat
            .into_iter()
            .map(|(k, v)| match v {
                toml::Value::Array(a) => (k, a),
                _ => panic!("not a list"),
            })
            .collect();
        assert_eq!(vary[0].0, "operation.speed_kmh");
        let c = cases(&vary);
        assert_eq!(c.len(), 12);
        assert_eq!(value_text(&c[1].values[0].1), "60.0");
        assert_eq!(value_text(&c[1].values[1].1), "II");
        assert_eq!(value_text(&c[3].values[0].1), "65.0");
        assert_eq!(value_text(&c[3].values[1].1), "I");
    }
}
