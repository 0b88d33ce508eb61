//! Simulated seconds per wall second of the vertical benchmark and of the coupled
//! Model-I/II/III at the default step, single thread:
//! `cargo run --release -p polywear-dynamics --example pass_bench`.

use polywear_common::Side;
use polywear_dynamics::coupled::{
    required_track_length_m, ConicalContact, ConicalGeometry, CoupledSystem, Flexibility,
    HarmonicWheel, PassObserver, PassOptions, SmoothTrack, WheelStep, WheelSurface,
};
use polywear_dynamics::vertical::{run_vertical_benchmark, VerticalBenchmarkParams};
use polywear_track::{lumped::LumpedTrack, modal::ModalTrack, TrackModel, TrackParams};
use polywear_vehicle::{wheelset_modes, LocomotiveParams, VehicleModel, WheelsetParams};

struct Null;
impl PassObserver for Null {
    fn wheel_step(&mut self, _s: &WheelStep) {}
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // `PASS_BENCH_ONLY=<substring>` runs only the cases whose label contains it (for profiling).
    let only = std::env::var("PASS_BENCH_ONLY").unwrap_or_default();
    let wanted = |label: &str| label.contains(only.as_str());
    for (name, p) in [
        ("vertical smooth", VerticalBenchmarkParams::default()),
        ("vertical flat", VerticalBenchmarkParams::flat_preset()),
    ] {
        if !wanted(name) {
            continue;
        }
        let r = run_vertical_benchmark(&p, &mut ())?;
        let s = &r.summary;
        println!(
            "{name}: {:.1} simulated s per wall s ({} rail modes, {} steps); peak {:.1} kN at {:.4} s, min {:.1} kN at {:.4} s, post-impact {:.2} Hz zeta {:.3}, mean {:.1} kN, sleeper-passing {:.1} N at {:.2} Hz",
            1.0 / s.wall_per_simulated_s,
            s.rail_modes,
            s.steps,
            s.peak_force_n / 1e3,
            s.peak_force_time_s,
            s.min_force_n / 1e3,
            s.min_force_time_s,
            s.post_impact_frequency_hz,
            s.post_impact_damping_ratio,
            s.mean_force_n / 1e3,
            s.sleeper_passing_amplitude_n,
            s.sleeper_passing_frequency_hz
        );
    }
    let loco = LocomotiveParams::default();
    let wsp = WheelsetParams::default();
    let modes = wheelset_modes(&wsp)?;
    let tp = TrackParams {
        irregularity_class: 0,
        cutoff_frequency_hz: 2000.0,
        ..TrackParams::default()
    };
    let wheel = HarmonicWheel {
        circumference_m: 3.927,
        harmonics: (17..=24).map(|n| (n, 10e-6, 0.3 * n as f64)).collect(),
    };
    let surfaces: [&dyn WheelSurface; 1] = [&wheel];
    for flex in [Flexibility::I, Flexibility::II, Flexibility::III] {
        if !wanted(&format!("Model-{flex:?}:")) {
            continue;
        }
        let v = match flex {
            Flexibility::II => VehicleModel::rigid(&loco, &wsp)?,
            _ => VehicleModel::flexible(&loco, &wsp, &modes)?,
        };
        let opts = PassOptions {
            revolutions: 4,
            // the scenario's default moving beam (no effect on Model-I's lumped track)
            beam_window_m: 10.0,
            ..PassOptions::default()
        };
        let track: Box<dyn TrackModel> = match flex {
            Flexibility::I => {
                let sides: Vec<Side> = (0..v.wheelsets.len()).flat_map(|_| Side::BOTH).collect();
                Box::new(LumpedTrack::new(&tp, &sides)?)
            }
            _ => Box::new(ModalTrack::new(
                &tp,
                required_track_length_m(&v, &tp, &opts)?,
            )?),
        };
        let n_modes: usize = v.wheelsets.iter().map(|w| w.modes.len()).sum();
        let nt = track.n_dof();
        let geom = Box::new(ConicalContact::new(ConicalGeometry::default())?);
        let mut sys = CoupledSystem::new(flex, v, track, geom, Box::new(SmoothTrack), opts)?;
        let s = sys.run_pass(&surfaces, &mut Null)?;
        let total = s.simulated_s + sys_settle();
        println!(
            "Model-{flex:?}: {:.2} simulated s per wall s ({} vehicle DOFs incl. {n_modes} wheelset modes, {nt} track DOFs; {} steps + settling)",
            total / s.wall_s,
            sys.vehicle.n_dof,
            s.steps
        );
    }
    // Model-III on the profile geometry (S1002 / 60E1) with each contact model: CPU time of
    // this process (/proc/self/stat, so machine load does not inflate it)
    use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup};
    use polywear_contact::params::{NormalModel, TangentialModel};
    use polywear_contact::profile::Profile;
    let table = ContactGeometryTable::build(
        &Profile::builtin("S1002")?,
        &Profile::builtin("60E1")?,
        &WheelsetSetup {
            nominal_radius_m: 0.625,
            ..WheelsetSetup::default()
        },
    )?;
    for (nm, tm) in [
        (NormalModel::Hertz, TangentialModel::Fastsim),
        (NormalModel::Hertz, TangentialModel::Fastrip),
        (NormalModel::KikPiotrowski, TangentialModel::Fastsim),
        (NormalModel::KikPiotrowski, TangentialModel::Fastrip),
    ] {
        if !wanted(&format!("Model-III profile {nm:?}+{tm:?}")) {
            continue;
        }
        let opts = PassOptions {
            revolutions: 2,
            beam_window_m: 10.0,
            normal_model: nm,
            tangential_model: tm,
            ..PassOptions::default()
        };
        let (total, cpu, s, _) = profile_model_iii_pass(&loco, &wsp, &modes, &tp, &table, opts)?;
        println!(
            "Model-III profile {nm:?}+{tm:?}: {:.2} simulated s per CPU s ({:.2} per wall s)",
            total / cpu,
            total / s.wall_s
        );
    }
    // the moving beam (`beam_window_m`) against the beam under the whole pass: Model-III,
    // Hertz + FASTSIM, 10 and 40 revolutions
    for (revs, window) in [(10u32, 0.0), (10, 10.0), (40, 0.0), (40, 10.0)] {
        let label = format!("Model-III beam {revs} rev window {window} m");
        if !wanted(&label) {
            continue;
        }
        let opts = PassOptions {
            revolutions: revs,
            beam_window_m: window,
            ..PassOptions::default()
        };
        let (total, cpu, s, length) =
            profile_model_iii_pass(&loco, &wsp, &modes, &tp, &table, opts)?;
        println!(
            "{label}: {:.2} simulated s per CPU s ({:.2} per wall s; beam {length:.1} m, moved {:.1} m)",
            total / cpu,
            total / s.wall_s,
            s.beam_moved_m
        );
    }
    Ok(())
}

/// One smooth-track pass of Model-III on the profile geometry `table` under the Figure 5
/// type polygon: (simulated s with the settling, CPU s, the summary, the beam's length).
fn profile_model_iii_pass(
    loco: &LocomotiveParams,
    wsp: &WheelsetParams,
    modes: &polywear_vehicle::ModalSet,
    tp: &TrackParams,
    table: &polywear_contact::geometry::ContactGeometryTable,
    opts: PassOptions,
) -> Result<(f64, f64, polywear_dynamics::coupled::PassSummary, f64), Box<dyn std::error::Error>> {
    let wheel = HarmonicWheel {
        circumference_m: 3.927,
        harmonics: (17..=24).map(|n| (n, 10e-6, 0.3 * n as f64)).collect(),
    };
    let surfaces: [&dyn WheelSurface; 1] = [&wheel];
    let v = VehicleModel::flexible(loco, wsp, modes)?;
    let length = required_track_length_m(&v, tp, &opts)?;
    let track = Box::new(ModalTrack::new(tp, length)?);
    let geom = Box::new(polywear_dynamics::coupled::ProfileContact::new(
        table.clone(),
        2.06e11,
        0.28,
    )?);
    let mut sys = CoupledSystem::new(
        Flexibility::III,
        v,
        track,
        geom,
        Box::new(SmoothTrack),
        opts,
    )?;
    let c0 = cpu_s();
    let s = sys.run_pass(&surfaces, &mut Null)?;
    let cpu = cpu_s() - c0;
    Ok((s.simulated_s + sys_settle(), cpu, s, length))
}

/// User + system CPU time of this process, s (Linux /proc; 0 elsewhere).
fn cpu_s() -> f64 {
    let Ok(st) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    let rest = st.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    // fields 14 and 15 of stat (utime, stime) are 11 and 12 after the ')' , in 1/100 s
    (tick(11) + tick(12)) / 100.0
}

fn sys_settle() -> f64 {
    PassOptions::default().settle_time_s
}
