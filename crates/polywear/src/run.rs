//! The wear-prediction run: the scenario turned into the coupled system, one dynamics pass
//! per iteration as a [`WearPass`], and the single pass of `polywear simulate`.

use crate::scenario::{Flexibility, Scenario, VehicleKind};
use crate::source::LoadedScenario;
use polywear_common::Side;
use polywear_dynamics::coupled::{
    required_line_length_m, required_track_length_m, CoupledSystem, PassObserver, PassOptions,
    ProfileContact, RailIrregularity, WheelStep, WheelSurface,
};
use polywear_evolution::{
    wheel_index, EvolutionState, PassOutcome, SpeedClassWear, WearAccumulator, WearPass,
    WheelPolygon,
};
use std::fmt::Write;

/// Why a run could not be done: bad input (exit 2) or a failed computation (exit 1).
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    /// The scenario cannot be built (a parameter, a file).
    Input(String),
    /// The computation failed (blow-up, ...).
    Compute(String),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Input(m) | RunError::Compute(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for RunError {}

/// Recorded channels and figures of one pass (handed to the run's observer).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PassRecord {
    /// Column names, `time_s` first.
    pub channel_names: Vec<String>,
    /// Rows of values (one per recorded step).
    pub rows: Vec<Vec<f64>>,
    /// Wall time of the pass, s.
    pub wall_s: f64,
    /// Simulated time of the pass, s (settling included).
    pub simulated_s_total: f64,
    /// Warnings from the pass.
    pub warnings: Vec<String>,
}

impl PassRecord {
    /// The channels as CSV (`time_s` then one column a channel).
    pub fn channels_csv(&self) -> String {
        let mut s = self.channel_names.join(",");
        s.push('\n');
        for r in &self.rows {
            for (i, v) in r.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                if v.is_finite() {
                    let _ = write!(s, "{v:.9e}");
                }
            }
            s.push('\n');
        }
        s
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.channel_names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

/// A polygon seen by the dynamics as the wheel's surface, turned by `offset_m` (the wheel's
/// angular position at the start of the pass, as an arc length).
struct Surface<'a> {
    polygon: &'a WheelPolygon,
    offset_m: f64,
}

impl WheelSurface for Surface<'_> {
    fn radius_deviation_m(&self, s_m: f64) -> f64 {
        let c = self.polygon.circumference_m();
        self.polygon
            .radius_deviation_m(wrap(s_m + self.offset_m, c))
    }

    /// The spline's own slope (one interval lookup for both).
    fn radius_deviation_and_slope(&self, s_m: f64) -> (f64, f64) {
        let c = self.polygon.circumference_m();
        self.polygon
            .deviation_and_slope(wrap(s_m + self.offset_m, c))
    }
}

fn wrap(s: f64, c: f64) -> f64 {
    let r = s.rem_euclid(c);
    if r >= c {
        0.0
    } else {
        r
    }
}

/// SplitMix64: a fixed, portable hash for the per-pass wheel phases.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The wheel phases of one pass: one arc offset per wheelset (both wheels of an axle turn
/// together), a pure function of the seed and the iteration so that a resumed run
/// reproduces an uninterrupted one. Zero when the phases are not randomised.
pub fn wheel_phases_m(
    seed: u64,
    iteration: usize,
    n_wheelsets: usize,
    c: f64,
    on: bool,
) -> Vec<f64> {
    (0..n_wheelsets)
        .map(|w| {
            if !on {
                return 0.0;
            }
            let h = splitmix64(seed ^ splitmix64(((iteration as u64) << 8) | w as u64));
            (h >> 11) as f64 / (1u64 << 53) as f64 * c
        })
        .collect()
}

/// The track's generated irregularity seen by the dynamics.
struct Irregularity(polywear_track::irregularity::Irregularity);

impl RailIrregularity for Irregularity {
    fn at(&self, side: Side, x_m: f64) -> (f64, f64) {
        self.0.at(side, x_m)
    }
}

/// Collects wear per wheel and the channels during a pass.
struct Collector<'a> {
    wear: &'a mut [WearAccumulator],
    offsets_m: &'a [f64],
    names: usize,
    rows: Vec<Vec<f64>>,
}

impl PassObserver for Collector<'_> {
    fn wheel_step(&mut self, step: &WheelStep) {
        if let Some(side) = step.side {
            let w = wheel_index(step.wheelset + 1, side);
            let off = self.offsets_m.get(step.wheelset).copied().unwrap_or(0.0);
            if let Some(acc) = self.wear.get_mut(w) {
                // the patch's depth at the step's contact position s covers the step's
                // segment centred on s (midpoint rule; s itself is the end of the step)
                let s = wrap(step.s_m + off - 0.5 * step.rolled_m, acc.circumference_m());
                acc.add(s, step.rolled_m, step.wear_depth_per_pass_m);
            }
        }
    }
    fn channels(&mut self, time_s: f64, values: &[f64]) {
        if self.names == 0 {
            return;
        }
        let mut r = Vec::with_capacity(values.len() + 1);
        r.push(time_s);
        r.extend_from_slice(values);
        self.rows.push(r);
    }
}

/// The pass options of a scenario.
pub fn pass_options(sc: &Scenario, channels: Vec<String>) -> PassOptions {
    let v = sc.operation.speed_m_s();
    PassOptions {
        speed_kmh: sc.operation.speed_kmh,
        time_step_s: pass_time_step_s(sc),
        friction: sc.operation.friction,
        settle_time_s: sc.evolution.settling_distance_m / v,
        revolutions: sc.evolution.pass_revolutions,
        record_every: sc.simulation.record_every,
        channels,
        strips: sc.contact.strips,
        fastsim_elements_x: sc.contact.elements_along_x,
        wear_substeps: sc.contact.wear_substeps,
        two_point_contact: sc.contact.two_point_contact,
        rail_roll_in_geometry: sc.contact.rail_roll_in_geometry,
        beam_window_m: sc.simulation.beam_window_m,
        normal_model: sc.contact.normal_model,
        tangential_model: sc.contact.tangential_model,
        circumference_m: sc.wheelset.circumference_m,
        rail_lateral_velocity_filter_hz: sc.simulation.rail_velocity_filter_hz,
        tread_band_half_width_m: if sc.evolution.tread_band_half_width_m >= 1.0 {
            f64::INFINITY
        } else {
            sc.evolution.tread_band_half_width_m
        },
        ..PassOptions::default()
    }
}

/// The time step of a pass at the scenario's speed: `simulation.time_step_s`, scaled by
/// `V / simulation.step_scaling_speed_kmh` below that speed. The creep force damps the
/// rail head with c ∝ 1/V, and the implicit correction is linearised (Kalker's coefficient
/// with a saturation factor), so what it leaves of the explicit loop grows as Δt/V:
/// measured at Δt = 1e-4 s with the contacts of a rail solved together, no limit cycle at
/// the Nyquist frequency at 3–120 km/h on the modal rail, weak ones (1e-5–2e-4, session 7's
/// correction included) below 40 km/h on the lumped track; keeping Δt/V at its 40 km/h value
/// removes those.
pub fn pass_time_step_s(sc: &Scenario) -> f64 {
    let dt = sc.simulation.time_step_s;
    let v_ref = sc.simulation.step_scaling_speed_kmh;
    if v_ref > 0.0 && sc.operation.speed_kmh < v_ref {
        dt * sc.operation.speed_kmh / v_ref
    } else {
        dt
    }
}

/// Build the coupled system of a scenario with the channels to record.
pub fn build_system(
    loaded: &LoadedScenario,
    channels: Vec<String>,
) -> Result<CoupledSystem, RunError> {
    build_system_at(loaded, loaded.scenario.operation.speed_kmh, channels).map(|(sys, _)| sys)
}

/// Build the coupled system of a scenario running at `speed_kmh`; also returns the length of
/// track (m) it is built on (for re-sampling its irregularity).
pub fn build_system_at(
    loaded: &LoadedScenario,
    speed_kmh: f64,
    channels: Vec<String>,
) -> Result<(CoupledSystem, f64), RunError> {
    let mut sc_owned = loaded.scenario.clone();
    sc_owned.operation.speed_kmh = speed_kmh;
    let sc = &sc_owned;
    let flex = sc.model.flexibility;
    let vehicle = if flex.flexible_wheelset() {
        let ws = crate::modes::resolved_wheelset(sc, &loaded.base_dir);
        let modes = polywear_vehicle::wheelset_modes(&ws)
            .map_err(|e| RunError::Input(format!("wheelset: {e}")))?;
        polywear_vehicle::VehicleModel::flexible(&sc.vehicle, &ws, &modes)
            .map_err(|e| RunError::Input(format!("vehicle: {e}")))?
    } else {
        polywear_vehicle::VehicleModel::rigid(&sc.vehicle, &sc.wheelset)
            .map_err(|e| RunError::Input(format!("vehicle: {e}")))?
    };
    let options = pass_options(sc, channels);
    let length = required_track_length_m(&vehicle, &sc.track, &options)
        .map_err(|e| RunError::Input(format!("track: {e}")))?;
    // the irregularity covers the whole line run over (the beam may move on along it)
    let line_length = required_line_length_m(&vehicle, &sc.track, &options)
        .map_err(|e| RunError::Input(format!("track: {e}")))?;
    let track: Box<dyn polywear_track::TrackModel> = if flex.flexible_rails() {
        Box::new(
            polywear_track::modal::ModalTrack::new(&sc.track, length)
                .map_err(|e| RunError::Input(format!("track: {e}")))?,
        )
    } else {
        let sides: Vec<Side> = (0..vehicle.wheelsets.len())
            .flat_map(|_| Side::BOTH)
            .collect();
        Box::new(
            polywear_track::lumped::LumpedTrack::new(&sc.track, &sides)
                .map_err(|e| RunError::Input(format!("track: {e}")))?,
        )
    };
    let irr = polywear_track::irregularity::Irregularity::generate(&sc.track, line_length)
        .map_err(|e| match e {
            polywear_track::TrackError::File { .. } => {
                RunError::Input(format!("track.irregularity_file: {e}"))
            }
            e => RunError::Input(format!("track: {e}")),
        })?;
    let geometry = contact_geometry(loaded)?;
    let dflex = match flex {
        Flexibility::I => polywear_dynamics::coupled::Flexibility::I,
        Flexibility::II => polywear_dynamics::coupled::Flexibility::II,
        Flexibility::III => polywear_dynamics::coupled::Flexibility::III,
    };
    let sys = CoupledSystem::new(
        dflex,
        vehicle,
        track,
        geometry,
        Box::new(Irregularity(irr)),
        options,
    )
    .map_err(|e| RunError::Input(format!("{}: {e}", loaded.origin.label())))?;
    // a step too large for the modes kept is bad input (exit 2), found before any pass
    let f_max = sys.highest_frequency_hz();
    if let Err(polywear_dynamics::DynamicsError::TimeStep {
        dt_s,
        f_max_hz,
        allowed_s,
        ..
    }) = polywear_dynamics::zhai::check_time_step(pass_time_step_s(sc), f_max)
    {
        return Err(RunError::Input(format!(
            "simulation.time_step_s = {dt_s:e}: too large for the highest frequency kept, {f_max_hz:.1} Hz (rail modes to track.cutoff_frequency_hz = {} Hz, the wheelset's modes, the contact spring); allowed: 0 < time_step_s <= {allowed_s:.3e} s (Zhai's explicit method with its margin), or lower track.cutoff_frequency_hz",
            sc.track.cutoff_frequency_hz
        )));
    }
    Ok((sys, line_length))
}

/// The irregularity seed of iteration `iteration`'s pass: the scenario's seed for the first
/// iteration, a fixed hash of it and the iteration after (another sample of the same
/// spectrum, so that the wear of many iterations represents many kilometres of track, not
/// one stretch repeated).
pub fn pass_irregularity_seed(seed: u64, iteration: usize) -> u64 {
    if iteration <= 1 {
        seed
    } else {
        splitmix64(seed ^ splitmix64(0x7261_696c_0000_0000 | iteration as u64))
    }
}

/// The wheel/rail contact geometry of the scenario's profiles (`[contact]`), tabulated once.
pub fn contact_geometry(
    loaded: &LoadedScenario,
) -> Result<Box<dyn polywear_dynamics::coupled::ContactGeometrySource>, RunError> {
    use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup};
    use polywear_contact::profile::{Profile, ProfileKind};
    let sc = &loaded.scenario;
    let c = &sc.contact;
    let resolve = |name: &str| -> String {
        let p = loaded.base_dir.join(name);
        if p.is_file() {
            p.to_string_lossy().to_string()
        } else {
            name.to_string()
        }
    };
    let wheel = Profile::from_name_or_path(&resolve(&c.wheel_profile), ProfileKind::Wheel)
        .map_err(|e| RunError::Input(format!("contact.wheel_profile: {e}")))?;
    let rail = Profile::from_name_or_path(&resolve(&c.rail_profile), ProfileKind::Rail)
        .map_err(|e| RunError::Input(format!("contact.rail_profile: {e}")))?;
    let setup = WheelsetSetup {
        track_gauge_m: sc.track.gauge_m,
        nominal_radius_m: sc.wheelset.circumference_m / (2.0 * std::f64::consts::PI),
        rail_cant_rad: sc.track.rail_cant_rad,
        ..WheelsetSetup::default()
    };
    let table = ContactGeometryTable::build(&wheel, &rail, &setup)
        .map_err(|e| RunError::Input(format!("contact: {e}")))?;
    let pc = ProfileContact::new(table, c.young_modulus_pa, c.poisson_ratio).map_err(|e| {
        RunError::Input(format!(
            "contact.{}: {} (allowed {})",
            e.key, e.value, e.allowed
        ))
    })?;
    Ok(Box::new(pc))
}

/// One pass of `sys` over `polygons`: wear per wheel and the record.
fn one_pass(
    sys: &mut CoupledSystem,
    polygons: &[WheelPolygon],
    offsets_m: &[f64],
    settle_s: f64,
) -> Result<(Vec<WearAccumulator>, f64, PassRecord), RunError> {
    let mut wear: Vec<WearAccumulator> =
        polygons.iter().map(WearAccumulator::for_polygon).collect();
    let surfaces: Vec<Surface> = polygons
        .iter()
        .enumerate()
        .map(|(i, p)| Surface {
            polygon: p,
            offset_m: offsets_m.get(i / 2).copied().unwrap_or(0.0),
        })
        .collect();
    let refs: Vec<&dyn WheelSurface> = surfaces.iter().map(|s| s as &dyn WheelSurface).collect();
    let mut names = vec!["time_s".to_string()];
    names.extend(sys.channel_names().iter().cloned());
    let mut col = Collector {
        wear: &mut wear,
        offsets_m,
        names: names.len() - 1,
        rows: Vec::new(),
    };
    let summary = sys
        .run_pass(&refs, &mut col)
        .map_err(|e| RunError::Compute(e.to_string()))?;
    let rows = std::mem::take(&mut col.rows);
    let distance = wear
        .iter()
        .map(|w| w.rolled_distance_m())
        .fold(0.0, f64::max);
    let mut warnings = summary.warnings.clone();
    if summary.loss_of_contact_steps > 0 {
        warnings.push(format!(
            "{} time steps had at least one wheel out of contact",
            summary.loss_of_contact_steps
        ));
    }
    let record = PassRecord {
        channel_names: names,
        rows,
        wall_s: summary.wall_s,
        // Settling is simulated too: count it, as the wall time does.
        simulated_s_total: summary.simulated_s + settle_s,
        warnings,
    };
    Ok((wear, distance, record))
}

/// The dynamics pass of every iteration (a [`WearPass`] for the evolution loop): one
/// coupled system per speed class of the operation.
pub struct WearRun {
    systems: Vec<(f64, f64, CoupledSystem)>,
    phase_seed: u64,
    randomise_phase: bool,
    settle_s: Vec<f64>,
    /// Track parameters and track lengths per system, to re-sample the irregularity.
    track: polywear_track::TrackParams,
    track_lengths_m: Vec<f64>,
    vary_track: bool,
    /// Pair every pass with the same pass on round wheels (evolution.paired_round_pass).
    paired: bool,
    /// The systems of the round-wheel reference passes (one per speed class when paired),
    /// run on a second thread beside the main pass.
    reference_systems: Vec<CoupledSystem>,
    /// Round wheels on the polygons' grid, for the reference pass (built on the first pass).
    round: Vec<WheelPolygon>,
}

/// The pass on the current wheels and, when `reference` is given, the same pass on round
/// wheels on a second thread (the two systems are independent and deterministic, so the
/// result does not depend on the threads).
#[allow(clippy::type_complexity)]
fn paired_passes(
    sys: &mut CoupledSystem,
    reference: Option<&mut CoupledSystem>,
    polygons: &[WheelPolygon],
    round: &[WheelPolygon],
    offsets_m: &[f64],
    settle_s: f64,
) -> Result<
    (
        (Vec<WearAccumulator>, f64, PassRecord),
        Option<(Vec<WearAccumulator>, f64, PassRecord)>,
    ),
    RunError,
> {
    match reference {
        None => Ok((one_pass(sys, polygons, offsets_m, settle_s)?, None)),
        Some(r) => {
            let (main, refp) = std::thread::scope(|scope| {
                let h = scope.spawn(|| one_pass(r, round, offsets_m, settle_s));
                let main = one_pass(sys, polygons, offsets_m, settle_s);
                let refp = h.join().unwrap_or_else(|_| {
                    Err(RunError::Compute("the reference pass panicked".into()))
                });
                (main, refp)
            });
            Ok((main?, Some(refp?)))
        }
    }
}

impl std::fmt::Debug for WearRun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WearRun")
            .field("speed_classes", &self.systems.len())
            .finish()
    }
}

impl WearPass for WearRun {
    type Error = RunError;
    type Record = PassRecord;

    fn pass(
        &mut self,
        iteration: usize,
        polygons: &[WheelPolygon],
    ) -> Result<PassOutcome<PassRecord>, RunError> {
        if self.vary_track
            && self.track.irregularity_class != 0
            && self.track.irregularity_file.is_none()
        {
            let mut tp = self.track.clone();
            tp.irregularity_seed = pass_irregularity_seed(self.track.irregularity_seed, iteration);
            for (k, ((_, _, sys), len)) in self
                .systems
                .iter_mut()
                .zip(&self.track_lengths_m)
                .enumerate()
            {
                let irr = polywear_track::irregularity::Irregularity::generate(&tp, *len)
                    .map_err(|e| RunError::Compute(format!("track irregularity: {e}")))?;
                if let Some(r) = self.reference_systems.get_mut(k) {
                    r.set_irregularity(Box::new(Irregularity(irr.clone())));
                }
                sys.set_irregularity(Box::new(Irregularity(irr)));
            }
        }
        let c = polygons[0].circumference_m();
        let offsets = wheel_phases_m(
            self.phase_seed,
            iteration,
            polygons.len() / 2,
            c,
            self.randomise_phase,
        );
        // the round wheels of the reference pass: built once, on the polygons' grid
        if self.paired && self.round.len() != polygons.len() {
            self.round = polygons
                .iter()
                .map(|p| WheelPolygon::round(p.circumference_m(), p.n_points()))
                .collect::<Result<_, _>>()
                .map_err(|e| RunError::Compute(e.to_string()))?;
        }
        if self.systems.len() == 1 {
            let ((wear, distance, mut record), refp) = paired_passes(
                &mut self.systems[0].2,
                self.reference_systems.first_mut(),
                polygons,
                &self.round,
                &offsets,
                self.settle_s[0],
            )?;
            if distance.is_nan() || distance <= 0.0 {
                return Err(RunError::Compute("the pass rolled no distance".into()));
            }
            // simulated time of both passes; the wall time is the main pass's (the reference
            // ran beside it)
            let reference_wear = refp.map(|(w0, _, r0)| {
                record.simulated_s_total += r0.simulated_s_total;
                w0
            });
            return Ok(PassOutcome {
                wear,
                reference_wear,
                classes: Vec::new(),
                simulated_distance_m: distance,
                simulated_time_s: record.simulated_s_total,
                record,
            });
        }
        // Several speed classes: every class's own accumulators go to the update (`classes`),
        // each with k_i = m_i M / d_i, its revolution samples and its reference, so the split
        // and the √k_i scaling are those of a single-speed pass, class by class.
        let mut record: Option<PassRecord> = None;
        let mut sim_s = 0.0;
        let mut wall_s = 0.0;
        let mut warnings = Vec::new();
        let mut classes = Vec::with_capacity(self.systems.len());
        for (k, (speed, frac, sys)) in self.systems.iter_mut().enumerate() {
            let ((wear, distance, rec), refp) = paired_passes(
                sys,
                self.reference_systems.get_mut(k),
                polygons,
                &self.round,
                &offsets,
                self.settle_s[k],
            )?;
            if distance.is_nan() || distance <= 0.0 {
                return Err(RunError::Compute(format!(
                    "the pass at {speed} km/h rolled no distance"
                )));
            }
            sim_s += rec.simulated_s_total;
            wall_s += rec.wall_s;
            warnings.extend(rec.warnings.iter().map(|w| format!("{speed} km/h: {w}")));
            if record.is_none() {
                record = Some(rec);
            }
            let reference_wear = refp.map(|(w0, _, r0)| {
                sim_s += r0.simulated_s_total;
                w0
            });
            classes.push(SpeedClassWear {
                mileage_fraction: *frac,
                wear,
                reference_wear,
                simulated_distance_m: distance,
            });
        }
        let mut record = record.unwrap_or_default();
        record.simulated_s_total = sim_s;
        record.wall_s = wall_s;
        record.warnings = warnings;
        let total_distance_m = classes.iter().map(|c| c.simulated_distance_m).sum();
        Ok(PassOutcome {
            wear: Vec::new(),
            reference_wear: None,
            classes,
            simulated_distance_m: total_distance_m,
            simulated_time_s: sim_s,
            record,
        })
    }
}

/// Build the run of a scenario (locomotive scenarios only).
pub fn prepare(loaded: &LoadedScenario) -> Result<WearRun, RunError> {
    if loaded.scenario.model.vehicle == VehicleKind::Quarter {
        return Err(RunError::Input(
            "model.vehicle = \"quarter\" is the vertical benchmark: run it with `polywear simulate` (a wear run needs the locomotive)".into(),
        ));
    }
    let mut systems = Vec::new();
    let mut reference_systems = Vec::new();
    let mut track_lengths_m = Vec::new();
    for (k, (speed, frac)) in loaded
        .scenario
        .operation
        .speed_classes()
        .into_iter()
        .enumerate()
    {
        let channels = if k == 0 {
            loaded.scenario.output.channels.clone()
        } else {
            Vec::new()
        };
        let (sys, length) = build_system_at(loaded, speed, channels)?;
        systems.push((speed, frac, sys));
        track_lengths_m.push(length);
        if loaded.scenario.evolution.paired_round_pass {
            reference_systems.push(build_system_at(loaded, speed, Vec::new())?.0);
        }
    }
    let settle_s = systems
        .iter()
        .map(|(v, _, _)| loaded.scenario.evolution.settling_distance_m / (v / 3.6))
        .collect();
    Ok(WearRun {
        systems,
        settle_s,
        track: loaded.scenario.track.clone(),
        track_lengths_m,
        vary_track: loaded.scenario.simulation.vary_track_per_iteration,
        paired: loaded.scenario.evolution.paired_round_pass,
        reference_systems,
        round: Vec::new(),
        phase_seed: loaded.scenario.track.irregularity_seed,
        randomise_phase: loaded.scenario.simulation.randomise_wheel_phase,
    })
}

/// The initial state of the run: every wheel's initial out-of-roundness.
pub fn initial_state(loaded: &LoadedScenario) -> Result<EvolutionState, RunError> {
    let sc = &loaded.scenario;
    let base = loaded.base_dir.clone();
    let mut read = |path: &str| -> Result<String, String> {
        let p = std::path::Path::new(path);
        let full = if p.is_absolute() {
            p.to_path_buf()
        } else {
            base.join(p)
        };
        std::fs::read_to_string(&full).map_err(|e| format!("{}: {e}", full.display()))
    };
    let polys = sc
        .wheel
        .build(4, sc.wheelset.circumference_m, &mut read)
        .map_err(|e| {
            RunError::Input(format!(
                "{}: [wheel] (a `path` is relative to the scenario's folder `{}`): {e}",
                loaded.origin.label(),
                if base.as_os_str().is_empty() {
                    std::path::Path::new(".").display()
                } else {
                    base.display()
                }
            ))
        })?;
    Ok(EvolutionState::initial(polys))
}

/// What `polywear simulate` produces.
#[derive(Clone, Debug, Default)]
pub struct Simulation {
    /// The recorded channels.
    pub record: PassRecord,
    /// Extra summary entries (e.g. the vertical benchmark's figures).
    pub extra: Vec<(String, serde_json::Value)>,
}

/// The standard channel set of `simulate` when none is named.
pub fn standard_channels() -> Vec<String> {
    let mut v = Vec::new();
    for w in 1..=4 {
        v.push(format!("wheelset_accel_z_{w}"));
        for s in ['l', 'r'] {
            for q in [
                "normal_force",
                "lateral_force",
                "creepage_x",
                "creepage_y",
                "spin",
                "wear_number",
                "axlebox_accel_z",
            ] {
                v.push(format!("{q}_{w}{s}"));
            }
        }
    }
    v
}

/// One dynamics pass on the initial wheels, no wear update.
pub fn simulate(loaded: &LoadedScenario) -> Result<Simulation, RunError> {
    let sc = &loaded.scenario;
    if sc.model.vehicle == VehicleKind::Quarter {
        return crate::benchmark::simulate_quarter(sc);
    }
    let channels = if sc.output.channels.is_empty() {
        standard_channels()
    } else {
        sc.output.channels.clone()
    };
    let mut sys = build_system(loaded, channels)?;
    let state = initial_state(loaded)?;
    let settle = sc.evolution.settling_distance_m / sc.operation.speed_m_s();
    let (_, _, record) = one_pass(&mut sys, &state.polygons, &[], settle)?;
    Ok(Simulation {
        record,
        extra: Vec::new(),
    })
}

/// Run a scenario's whole evolution in memory (no files, no observer): the initial state,
/// `evolution.iterations` iterations, the final state. For scripts and tests; `polywear run`
/// adds the files, the checkpoints and the progress bar.
///
/// ```no_run
/// let loaded = polywear::source::load_scenario(
///     "paper-flat-model-i",
///     &["evolution.iterations=2".to_string()],
/// )
/// .unwrap();
/// let end = polywear::run::evolve(&loaded).unwrap();
/// assert_eq!(end.iteration, 2);
/// ```
pub fn evolve(loaded: &LoadedScenario) -> Result<EvolutionState, RunError> {
    let state = initial_state(loaded)?;
    let mut pass = prepare(loaded)?;
    polywear_evolution::run_evolution(
        &loaded.scenario.evolution,
        state,
        &mut pass,
        &mut polywear_evolution::NoObserver,
    )
    .map_err(|e| RunError::Compute(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The phases are reproducible (a pure function of seed, iteration, wheelset), inside
    /// one circumference, different between wheelsets and iterations, and zero when off.
    #[test]
    fn wheel_phases_are_reproducible_and_spread() {
        let c = 3.927;
        let a = wheel_phases_m(1, 3, 4, c, true);
        assert_eq!(a, wheel_phases_m(1, 3, 4, c, true));
        assert!(a.iter().all(|p| (0.0..c).contains(p)));
        assert_ne!(a, wheel_phases_m(1, 4, 4, c, true));
        assert_ne!(a, wheel_phases_m(2, 3, 4, c, true));
        assert!(a[0] != a[1] && a[1] != a[2]);
        assert_eq!(wheel_phases_m(1, 3, 4, c, false), vec![0.0; 4]);
        // Spread: 2000 phases fill the circumference evenly (each quarter within ±15 % of
        // its expected 500, about 5 standard deviations of a binomial count).
        let mut q = [0usize; 4];
        for it in 0..500 {
            for p in wheel_phases_m(7, it, 4, c, true) {
                q[((p / c) * 4.0) as usize] += 1;
            }
        }
        assert!(q.iter().all(|n| (425..=575).contains(n)), "{q:?}");
    }

    #[test]
    fn wrap_stays_inside_the_circumference() {
        assert_eq!(wrap(-1e-18, 3.927), 0.0);
        assert!((wrap(4.0, 3.927) - 0.073).abs() < 1e-12);
    }

    /// The round-wheel reference pass on its own thread gives exactly (bit for bit) the wear
    /// of running it on the main system after the main pass: both are deterministic functions
    /// of the surfaces on identically built systems. Model-I, class 5 track, a 2-revolution
    /// pass after 3 m of settling (small but with irregularity and flange contacts). Two
    /// revolutions, not one: on round wheels the wear of a tangent-track pass comes from
    /// sparse slip events (the refined FASTSIM grid has no slip zone at small creepage), and
    /// a variant of the implicit creep solve left the one-revolution track with none on
    /// wheel 1l (the assertion that some wear was compared would then fail for a reason
    /// that is not the threading's).
    #[test]
    fn threaded_reference_pass_is_bit_identical_to_sequential() {
        let o: Vec<String> = [
            "model.flexibility=\"I\"",
            "evolution.pass_revolutions=2",
            "evolution.settling_distance_m=3.0",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let loaded = crate::source::load_scenario("paper-flat-model-i", &o).unwrap();
        let state = initial_state(&loaded).unwrap();
        let mut run = prepare(&loaded).unwrap();
        let out = run.pass(1, &state.polygons).unwrap();
        let threaded = out.reference_wear.expect("paired by default");
        // sequential: the main system again, on round wheels, same phases (iteration 1 uses
        // the scenario's own irregularity sample)
        let c = state.polygons[0].circumference_m();
        let offsets = wheel_phases_m(run.phase_seed, 1, 4, c, run.randomise_phase);
        let round: Vec<WheelPolygon> = state
            .polygons
            .iter()
            .map(|p| WheelPolygon::round(c, p.n_points()).unwrap())
            .collect();
        let (seq, _, _) =
            one_pass(&mut run.systems[0].2, &round, &offsets, run.settle_s[0]).unwrap();
        assert_eq!(threaded.len(), seq.len());
        for (a, b) in threaded.iter().zip(&seq) {
            assert!(a
                .depth_m()
                .iter()
                .zip(b.depth_m())
                .all(|(x, y)| x.to_bits() == y.to_bits()));
        }
        assert!(threaded[0].depth_m().iter().any(|d| *d > 0.0));
    }
}
