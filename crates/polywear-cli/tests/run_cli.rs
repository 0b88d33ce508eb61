//! Whole-run tests of `polywear run`, `simulate`, `preset`, `modes` and the errors a new
//! user meets. Scenarios are cut down (one revolution per pass, short settling) so the
//! suite stays fast; the physics is tested in the crates.

use assert_cmd::Command;
use predicates::prelude::*;
use std::path::Path;

fn pw() -> Command {
    Command::cargo_bin("polywear").unwrap()
}

/// Overrides that make a pass short: a few hundred milliseconds of simulated time.
const SHORT: &[&str] = &[
    "--set",
    "evolution.pass_revolutions=1",
    "--set",
    "evolution.settling_distance_m=4.0",
    "--set",
    "output.plots=false",
    "--set",
    "track.irregularity_class=5",
    // a moving beam that moves within the short pass (7.9 m: twice), so that the resume
    // and reproducibility checks cover the move
    "--set",
    "simulation.beam_window_m=3",
];

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn run_writes_every_contract_file_and_a_killed_run_resumes_to_the_same_bits() {
    let d = tempfile::tempdir().unwrap();
    let full = d.path().join("full");
    let mut args = vec![
        "run",
        "paper-flat-model-iii",
        "--progress",
        "never",
        "--out",
    ];
    let full_s = full.to_str().unwrap().to_string();
    args.push(&full_s);
    args.extend_from_slice(SHORT);
    args.extend_from_slice(&["--set", "evolution.iterations=3"]);
    pw().args(&args).assert().success();

    // Contract files.
    let m: serde_json::Value = serde_json::from_str(&read(&full.join("manifest.json"))).unwrap();
    for k in [
        "version",
        "status",
        "iterations_done",
        "wall_s",
        "simulated_s",
        "started",
        "finished",
    ] {
        assert!(m.get(k).is_some(), "manifest lacks {k}");
    }
    assert_eq!(m["status"], "complete");
    assert_eq!(m["iterations_done"], 3);
    // one revolution per pass: no coherence split, and the run says so (once per iteration)
    let no_split = m["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|w| w.as_str().unwrap_or("").contains("no coherence split"))
        .count();
    assert_eq!(no_split, 3, "{}", m["warnings"]);
    // `polywear report` (the run itself wrote no plots) shows the wear update per iteration
    pw().args(["report", full.to_str().unwrap()])
        .assert()
        .success();
    let report = read(&full.join("report.html"));
    assert!(
        report.contains("Wear update per iteration") && report.contains("<td>3</td>"),
        "report.html lacks the update table"
    );
    let evo = read(&full.join("evolution.csv"));
    let mut lines = evo.lines();
    assert_eq!(
        lines.next().unwrap(),
        "iteration,mileage_km,rms_um,peak_to_peak_um,dominant_order,dominant_level_db"
    );
    assert_eq!(lines.count(), 4, "rows 0..=3");
    for i in 0..=3 {
        let it = full.join(format!("iterations/{i:03}"));
        let poly = read(&it.join("polygon.csv"));
        assert!(poly.starts_with("angle_deg,arc_m,radius_deviation_um\n"));
        assert!(poly.lines().count() > 1000);
        let sp = read(&it.join("spectrum.csv"));
        assert!(sp.starts_with("order,amplitude_um,level_db\n"));
        assert_eq!(sp.lines().count(), 41, "orders 1..=40");
        // the update of every wheel (k, revolutions sampled, coherent share), iterations 1..
        if i > 0 {
            let u: serde_json::Value =
                serde_json::from_str(&read(&it.join("update.json"))).unwrap();
            let wheels = u["wheels"].as_array().unwrap();
            assert_eq!(wheels.len(), 8);
            for w in wheels {
                assert!(w["k_scale"].as_f64().unwrap() > 1.0);
                let f = w["coherent_fraction"].as_f64().unwrap();
                assert!((0.0..=1.0 + 1e-9).contains(&f), "coherent share {f}");
            }
        }
        assert!(!poly.contains("NaN") && !sp.contains("inf"));
    }
    let resolved = read(&full.join("scenario.resolved.toml"));
    assert!(resolved.contains("[operation]") && resolved.contains("speed_kmh = 70.0"));

    // Kill a second run (SIGKILL) as soon as iteration 1 is on disk, then resume it.
    let part = d.path().join("part");
    let part_s = part.to_str().unwrap().to_string();
    let mut args2 = args.clone();
    let pos = args2.iter().position(|a| *a == full_s).unwrap();
    args2[pos] = &part_s;
    let bin = assert_cmd::cargo::cargo_bin("polywear");
    let mut child = std::process::Command::new(&bin)
        .args(&args2)
        .spawn()
        .unwrap();
    let marker = part.join("iterations/001/state.json");
    let t0 = std::time::Instant::now();
    while !marker.exists() {
        if let Some(st) = child.try_wait().unwrap() {
            panic!("run ended ({st}) before it could be killed");
        }
        assert!(t0.elapsed().as_secs() < 600, "no iteration in 600 s");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let mut resume = args2.clone();
    resume.push("--resume");
    pw().args(&resume).assert().success();
    assert_eq!(
        read(&full.join("evolution.csv")),
        read(&part.join("evolution.csv"))
    );
    for i in 0..=3 {
        let a = full.join(format!("iterations/{i:03}/state.json"));
        let b = part.join(format!("iterations/{i:03}/state.json"));
        assert_eq!(read(&a), read(&b), "iteration {i} differs after resume");
    }
}

#[test]
fn simulate_writes_channels_and_summary() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("sim");
    let mut args = vec![
        "simulate".to_string(),
        "paper-polygon-model-ii".to_string(),
        "--out".to_string(),
        out.to_str().unwrap().to_string(),
    ];
    args.extend(SHORT.iter().map(|s| s.to_string()));
    args.extend([
        "--set".into(),
        "output.channels=[\"normal_force_1l\",\"creepage_y_1l\"]".into(),
    ]);
    pw().args(&args).assert().success();
    let ch = read(&out.join("channels.csv"));
    assert!(
        ch.starts_with("time_s,normal_force_1l,creepage_y_1l\n"),
        "{}",
        &ch[..80.min(ch.len())]
    );
    let s: serde_json::Value = serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    let nf = &s["channels"]["normal_force_1l"];
    for k in [
        "rms",
        "min",
        "max",
        "peak_frequency_hz",
        "frequency_resolution_hz",
    ] {
        assert!(nf.get(k).is_some(), "summary lacks {k}");
    }
    // The mean wheel load of a 25 t-axle locomotive is near 120 kN: rms of the normal
    // force within 20 % (dynamic content and the actual axle load share of ±2 %).
    let rms = nf["rms"].as_f64().unwrap();
    assert!((rms - 120e3).abs() < 0.2 * 120e3, "rms normal force {rms}");
}

/// The non-Hertzian contact (MKP-Yaw + FaStrip) on the seed's polygon case (Model-II, FRA
/// class 5, 75 km/h, the default 1e-4 s) runs without a Nyquist cycle of the creep-force
/// loop. With the creep damping's saturation taken as the secant |T|/|T_lin| alone this pass
/// reported 6–7 wheels with cycles (up to 9e-4 in the lateral creepage on Model-III): under
/// spin the KPEC patch's force is far below the linear one while FaStrip's slope stays near
/// it, and the under-estimated damping left the loop explicit. Asserted: success and no
/// Nyquist warning.
#[test]
fn non_hertzian_contact_runs_without_a_nyquist_cycle() {
    let d = tempfile::tempdir().unwrap();
    let a = pw()
        .args(["simulate", "paper-polygon-model-ii", "--out"])
        .arg(d.path().join("kp"))
        .args([
            "--set",
            "contact.normal_model=\"mkp-yaw\"",
            "--set",
            "contact.tangential_model=\"fastrip\"",
            "--set",
            "evolution.pass_revolutions=2",
            "--set",
            "evolution.settling_distance_m=5",
        ])
        .assert()
        .success();
    let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    assert!(!err.contains("Nyquist"), "{err}");
}

#[test]
fn presets_list_and_show() {
    pw().args(["preset", "list"])
        .assert()
        .success()
        .stdout(predicate::str::contains("paper-flat-model-iii"));
    let out = pw()
        .args(["preset", "show", "paper-flat-model-ii"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let t: toml::Table = toml::from_str(&text).unwrap();
    assert_eq!(t["model"]["flexibility"].as_str(), Some("II"));
}

#[test]
fn modes_json_has_the_contract_keys() {
    let out = pw()
        .args(["modes", "paper-flat-model-iii", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let w = v["wheelset"].as_array().unwrap();
    assert!(!w.is_empty());
    for k in ["index", "frequency_hz", "name"] {
        assert!(w[0].get(k).is_some());
    }
    assert!(v["track"]["pinned_pinned_hz"].as_f64().unwrap() > 500.0);
}

#[test]
fn new_user_mistakes_get_exit_2_and_a_way_to_fix_them() {
    let d = tempfile::tempdir().unwrap();
    // A typo in a key: the file, the line and the closest key.
    let f = d.path().join("typo.toml");
    std::fs::write(&f, "name = \"t\"\n[operation]\nspeed_kmhh = 70.0\n").unwrap();
    pw().args(["run", f.to_str().unwrap()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(":3").and(predicate::str::contains("speed_kmh")));
    // A wrong unit / out-of-range value.
    let f = d.path().join("range.toml");
    std::fs::write(&f, "name = \"t\"\n[operation]\nfriction = 55\n").unwrap();
    pw().args(["run", f.to_str().unwrap()])
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("operation.friction").and(predicate::str::contains("allowed")),
        );
    // The wear-update keys of this session: out of range, with the key and the range.
    pw().args([
        "run",
        "paper-flat-model-iii",
        "--set",
        "evolution.coherence_threshold=12",
    ])
    .assert()
    .code(2)
    .stderr(
        predicate::str::contains("evolution.coherence_threshold")
            .and(predicate::str::contains("10")),
    );
    pw().args([
        "run",
        "paper-flat-model-iii",
        "--set",
        "evolution.tread_band_half_width_m=0",
    ])
    .assert()
    .code(2)
    .stderr(predicate::str::contains(
        "evolution.tread_band_half_width_m",
    ));
    // A time step too large for the modes kept (the default 1e-4 s against rail modes to
    // 3 kHz): bad input before any pass, naming the key and the largest allowed step.
    for cmd in ["run", "simulate"] {
        pw().args([
            cmd,
            if cmd == "run" {
                "paper-flat-model-iii"
            } else {
                "paper-polygon-model-iii"
            },
            "--set",
            "track.cutoff_frequency_hz=3000",
            "--out",
        ])
        .arg(d.path().join(format!("dt-{cmd}")))
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("simulation.time_step_s")
                .and(predicate::str::contains("allowed"))
                .and(predicate::str::contains("9.5")),
        );
    }
    // The creep-force loop's limit cycle when the implicit rail-head creep damping is
    // replaced by a (weak, 1 kHz) rail-velocity filter: a failed computation (exit 1) that
    // names the cause and the remedy, not silent garbage.
    pw().args(["simulate", "paper-flat-model-ii", "--out"])
        .arg(d.path().join("nyquist"))
        .args([
            "--set",
            "simulation.rail_velocity_filter_hz=1000",
            "--set",
            "track.irregularity_class=0",
            "--set",
            "evolution.pass_revolutions=3",
        ])
        .assert()
        .code(1)
        .stderr(
            predicate::str::contains("Nyquist")
                .and(predicate::str::contains("rail_velocity_filter_hz"))
                .and(predicate::str::contains("time_step_s")),
        );
    pw().args(["run", "no/such/file.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no such file"));
    pw().args(["run", "paper-flat-model-3"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("did you mean"));
    // A bad --set.
    pw().args([
        "run",
        "paper-flat-model-iii",
        "--set",
        "operation.speed_kmh",
    ])
    .assert()
    .code(2)
    .stderr(predicate::str::contains("KEY=VALUE"));
    // A missing measured polygon file named in the scenario.
    let f = d.path().join("poly.toml");
    std::fs::write(
        &f,
        "name = \"t\"\n[wheel.initial]\nkind = \"file\"\npath = \"missing.csv\"\n",
    )
    .unwrap();
    pw().args(["run", f.to_str().unwrap()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("missing.csv"));
    // Resume of a folder that holds no run.
    pw().args([
        "run",
        "paper-flat-model-iii",
        "--resume",
        "--out",
        d.path().join("empty").to_str().unwrap(),
    ])
    .assert()
    .code(2)
    .stderr(predicate::str::contains("--resume"));
}

#[test]
fn compare_overlays_runs_and_rejects_a_folder_without_a_run() {
    let d = tempfile::tempdir().unwrap();
    let mut dirs = Vec::new();
    for m in ["I", "II"] {
        let out = d.path().join(format!("m{m}"));
        let mut args = vec![
            "run".to_string(),
            "paper-flat-model-iii".to_string(),
            "--progress".into(),
            "never".into(),
            "--out".into(),
            out.to_str().unwrap().to_string(),
            "--set".into(),
            format!("model.flexibility={m}"),
            "--set".into(),
            "evolution.iterations=1".into(),
        ];
        args.extend(SHORT.iter().map(|s| s.to_string()));
        pw().args(&args).assert().success();
        dirs.push(out.to_str().unwrap().to_string());
    }
    let cmp = d.path().join("cmp");
    let mut args = vec!["compare".to_string()];
    args.extend(dirs.iter().cloned());
    args.extend(["--out".into(), cmp.to_str().unwrap().to_string()]);
    pw().args(&args).assert().success();
    let html = read(&cmp.join("compare.html"));
    assert!(html.contains("mI") && html.contains("mII") && html.contains("<svg"));
    pw().args(["compare", d.path().to_str().unwrap()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("evolution.csv"));
}

/// Issue 7: the residual polygon of a lathe pass (`field lathe --toml`) starts a wear run as
/// it is, so that one cut and two cuts can be compared as regrowth. The residual after two
/// cuts is ρ² against ρ per order, so its 17th–24th order content is smaller, and one
/// iteration later it still is (the run starts from it and adds the same kind of wear).
#[test]
fn lathe_residual_starts_a_run_and_two_cuts_leave_less() {
    let d = tempfile::tempdir().unwrap();
    let poly = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/polygons/paper-figure5-assumed.csv"
    );
    let mut band = Vec::new();
    for cuts in ["1", "2"] {
        let out = pw()
            .args([
                "field", "lathe", poly, "--type", "Q", "--cuts", cuts, "--toml",
            ])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let section = String::from_utf8(out.stdout).unwrap();
        assert!(section.contains("[wheel.initial]") && section.contains("harmonics"));
        let f = d.path().join(format!("cut{cuts}.toml"));
        std::fs::write(&f, format!("name = \"cut{cuts}\"\n{section}")).unwrap();
        let run_dir = d.path().join(format!("run{cuts}"));
        let mut args = vec![
            "run".to_string(),
            f.to_str().unwrap().to_string(),
            "--progress".into(),
            "never".into(),
            "--out".into(),
            run_dir.to_str().unwrap().to_string(),
            "--set".into(),
            "evolution.iterations=1".into(),
        ];
        args.extend(SHORT.iter().map(|s| s.to_string()));
        pw().args(&args).assert().success();
        let sp = read(&run_dir.join("iterations/001/spectrum.csv"));
        let energy: f64 = sp
            .lines()
            .skip(1)
            .filter_map(|l| {
                let v: Vec<f64> = l.split(',').filter_map(|x| x.parse().ok()).collect();
                (v.len() == 3 && (17.0..=24.0).contains(&v[0])).then(|| v[1] * v[1])
            })
            .sum();
        band.push(energy.sqrt());
    }
    assert!(
        band[1] < band[0],
        "17-24 content after 1 cut {} µm, after 2 cuts {} µm",
        band[0],
        band[1]
    );
}

/// A run's warnings reach the user on stderr, not only `manifest.json`: traction with no
/// train to hold the speed (20 kN m on each wheelset accelerates the bare locomotive by
/// 1.6 % over this short pass, above the warning's 1 %; 13 % over the default 10 revolutions)
/// warns of the speed drift, naming the key that fixes it; the same run pulling 50 wagons
/// does not.
#[test]
fn run_prints_its_warnings_and_names_the_fix_for_unbalanced_traction() {
    let d = tempfile::tempdir().unwrap();
    for (wagons, warns) in [(0, true), (50, false)] {
        let out = d.path().join(format!("w{wagons}"));
        let mut args = vec![
            "run".to_string(),
            "paper-flat-model-i".into(),
            "--progress".into(),
            "never".into(),
            "--out".into(),
            out.to_str().unwrap().into(),
            "--set".into(),
            "evolution.iterations=1".into(),
            "--set".into(),
            "vehicle.traction_torque_nm=[20000.0, 20000.0, 20000.0, 20000.0]".into(),
            "--set".into(),
            format!("vehicle.wagons.count={wagons}"),
        ];
        args.extend(SHORT.iter().map(|s| s.to_string()));
        let assert = pw().args(&args).assert().success();
        let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
        let manifest = read(&out.join("manifest.json"));
        assert_eq!(
            stderr.contains("speed drifted"),
            warns,
            "{wagons} wagons, stderr: {stderr}"
        );
        assert_eq!(manifest.contains("speed drifted"), warns, "{manifest}");
        if warns {
            assert!(stderr.contains("vehicle.wagons.count"), "{stderr}");
        }
    }
}

/// Output into a closed pipe (`polywear preset list | true`) ends the process quietly (by
/// SIGPIPE on Unix, as a Unix tool does), never with a panic (exit 101, "failed printing to
/// stdout"). The reader is closed before the program writes; should it write first, the
/// lines go into the pipe's buffer and it exits 0, which passes too.
#[test]
fn output_into_a_closed_pipe_does_not_panic() {
    use std::process::Stdio;
    let bin = assert_cmd::cargo::cargo_bin("polywear");
    for args in [
        &["preset", "list"][..],
        &["modes", "paper-flat-model-iii"][..],
    ] {
        let mut child = std::process::Command::new(&bin)
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_ne!(out.status.code(), Some(101), "{args:?}: {err}");
    }
}
