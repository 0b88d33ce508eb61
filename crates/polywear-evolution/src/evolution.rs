//! The iteration loop (seed §2.1 steps 2–5), generic over the dynamics pass.

use serde::{Deserialize, Serialize};

use crate::error::EvolutionError;
use crate::polygon::WheelPolygon;
use crate::update::{apply_update_classes, ClassUpdate, EvolutionParams, UpdateReport};
use crate::wear::WearAccumulator;

/// What one dynamics pass returns.
#[derive(Clone, Debug)]
pub struct PassOutcome<R = ()> {
    /// Accumulated wear per wheel (same order and grids as the polygons passed in), recorded
    /// over the pass after settling.
    pub wear: Vec<WearAccumulator>,
    /// The same pass on round wheels (same track, same wheel phases), when the pass was paired
    /// ([`EvolutionParams::paired_round_pass`]): the reference whose wear is not locked to the
    /// out-of-roundness. `None`: the wear is used as it is.
    pub reference_wear: Option<Vec<WearAccumulator>>,
    /// Distance the vehicle travelled while the wear was recorded, m (the denominator of k).
    pub simulated_distance_m: f64,
    /// Simulated time of the whole pass (settling included), s.
    pub simulated_time_s: f64,
    /// Anything else the caller wants handed to the observer (channels, statistics).
    pub record: R,
    /// When the pass ran several speed classes (an operation's speed distribution): each
    /// class's own wear, used for the update instead of `wear`, `reference_wear` and
    /// `simulated_distance_m` (which are then not read). Empty for one speed.
    pub classes: Vec<SpeedClassWear>,
}

/// The wear of one speed class of a pass.
#[derive(Clone, Debug)]
pub struct SpeedClassWear {
    /// Share of the iteration's mileage run at this speed (0 < share ≤ 1).
    pub mileage_fraction: f64,
    /// Accumulated wear per wheel of this class's pass.
    pub wear: Vec<WearAccumulator>,
    /// The same pass on round wheels, when paired.
    pub reference_wear: Option<Vec<WearAccumulator>>,
    /// Distance of this class's pass while the wear was recorded, m.
    pub simulated_distance_m: f64,
}

/// One dynamics pass over the current polygons (implemented by the coupled dynamics).
///
/// Must be a pure function of `(iteration, polygons)` and the caller's fixed configuration
/// (no state carried between passes, e.g. an RNG re-seeded per pass), so that a resumed run
/// reproduces an uninterrupted one bit for bit.
pub trait WearPass {
    /// The pass's error.
    type Error: std::fmt::Display + std::fmt::Debug;
    /// Extra data handed to the observer.
    type Record;
    /// Run the pass of `iteration` (1-based) on `polygons` (one per wheel).
    fn pass(
        &mut self,
        iteration: usize,
        polygons: &[WheelPolygon],
    ) -> Result<PassOutcome<Self::Record>, Self::Error>;
}

/// The state of an evolution after a finished iteration: everything needed to resume.
///
/// Serialise it with [`EvolutionState::to_json`] (exact: serde_json with `float_roundtrip`)
/// or any serde format that round-trips `f64` exactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvolutionState {
    /// Iterations done (0 = the initial state).
    pub iteration: usize,
    /// Mileage run, km (iteration × mileage per iteration).
    pub mileage_km: f64,
    /// Out-of-roundness of every wheel (order 1l, 1r, 2l, …).
    pub polygons: Vec<WheelPolygon>,
    /// Accumulated mean radius reduction of every wheel, m (kept apart from the polygon).
    pub mean_radius_loss_m: Vec<f64>,
    /// Simulated time of all passes so far, s.
    pub simulated_time_s: f64,
}

impl EvolutionState {
    /// The initial state from the initial polygons.
    pub fn initial(polygons: Vec<WheelPolygon>) -> Self {
        let n = polygons.len();
        EvolutionState {
            iteration: 0,
            mileage_km: 0.0,
            polygons,
            mean_radius_loss_m: vec![0.0; n],
            simulated_time_s: 0.0,
        }
    }

    /// Exact JSON text of the state (every f64 round-trips bit for bit).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("an EvolutionState always serialises")
    }

    /// Read a state written by [`to_json`](Self::to_json).
    pub fn from_json(text: &str) -> Result<Self, serde_json::Error> {
        serde_json::from_str(text)
    }
}

/// What an iteration did (handed to the observer with the new state).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IterationReport {
    /// The iteration just finished (1-based).
    pub iteration: usize,
    /// Simulated distance of its pass (after settling), m.
    pub simulated_distance_m: f64,
    /// Simulated time of its pass, s.
    pub simulated_time_s: f64,
    /// Per wheel: the update (k, mean loss, bound).
    pub wheels: Vec<UpdateReport>,
}

impl IterationReport {
    /// Whether the change bound reduced the update of any wheel.
    pub fn bound_binding(&self) -> bool {
        self.wheels.iter().any(|w| w.bound_binding)
    }
}

/// Receives the state after each iteration (writes files, draws progress).
pub trait EvolutionObserver<R> {
    /// The observer's error.
    type Error: std::fmt::Display + std::fmt::Debug;
    /// Called once before the first pass with the state the loop starts from (iteration 0
    /// for a fresh run, the last finished iteration on resume). Default: nothing.
    fn started(&mut self, _state: &EvolutionState) -> Result<(), Self::Error> {
        Ok(())
    }
    /// Called after every finished iteration with the new state, its report and the pass's record.
    fn iteration_done(
        &mut self,
        state: &EvolutionState,
        report: &IterationReport,
        record: R,
    ) -> Result<(), Self::Error>;
}

/// An observer that does nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoObserver;

impl<R> EvolutionObserver<R> for NoObserver {
    type Error = std::convert::Infallible;
    fn iteration_done(
        &mut self,
        _: &EvolutionState,
        _: &IterationReport,
        _: R,
    ) -> Result<(), Self::Error> {
        Ok(())
    }
}

/// Run the evolution from `state` until `params.iterations` are done.
///
/// Each iteration: `pass` on the current polygons → per wheel `k = mileage / simulated
/// distance`, [`apply_update`](crate::update::apply_update) (Eq. 10) → new state → `observer.iteration_done`. Resuming is
/// calling this again with the last state the observer saw: the result is bit-identical to an
/// uninterrupted run when the pass is deterministic.
///
/// Errors: invalid parameters; a state with more iterations than asked, or mismatched vectors;
/// a failed pass or observer; an outcome with the wrong number of wheels or grids, non-finite
/// or negative wear, rejected steps, or a non-positive distance.
#[allow(clippy::type_complexity)]
pub fn run_evolution<P, O>(
    params: &EvolutionParams,
    mut state: EvolutionState,
    pass: &mut P,
    observer: &mut O,
) -> Result<EvolutionState, EvolutionError<P::Error, O::Error>>
where
    P: WearPass,
    O: EvolutionObserver<P::Record>,
{
    params.validate().map_err(EvolutionError::Param)?;
    if state.iteration > params.iterations {
        return Err(EvolutionError::State(format!(
            "the state has {} iterations done, more than evolution.iterations = {}",
            state.iteration, params.iterations
        )));
    }
    if state.mean_radius_loss_m.len() != state.polygons.len() || state.polygons.is_empty() {
        return Err(EvolutionError::State(format!(
            "{} polygons but {} mean radius losses",
            state.polygons.len(),
            state.mean_radius_loss_m.len()
        )));
    }
    observer
        .started(&state)
        .map_err(|source| EvolutionError::Observer {
            iteration: state.iteration,
            source,
        })?;
    let mut scratch = Vec::new();
    while state.iteration < params.iterations {
        let iteration = state.iteration + 1;
        let outcome = pass
            .pass(iteration, &state.polygons)
            .map_err(|source| EvolutionError::Pass { iteration, source })?;
        let invalid = |reason: String| EvolutionError::InvalidOutcome { iteration, reason };
        // one speed, or every class of a speed distribution: (share, wear, reference, distance)
        let classes: Vec<(
            f64,
            &Vec<WearAccumulator>,
            Option<&Vec<WearAccumulator>>,
            f64,
        )> = if outcome.classes.is_empty() {
            vec![(
                1.0,
                &outcome.wear,
                outcome.reference_wear.as_ref(),
                outcome.simulated_distance_m,
            )]
        } else {
            outcome
                .classes
                .iter()
                .map(|c| {
                    (
                        c.mileage_fraction,
                        &c.wear,
                        c.reference_wear.as_ref(),
                        c.simulated_distance_m,
                    )
                })
                .collect()
        };
        for (i, (share, wear, reference, d)) in classes.iter().enumerate() {
            let label = if outcome.classes.is_empty() {
                String::new()
            } else {
                format!("speed class {i}: ")
            };
            check_class(*share, wear, *reference, *d, &state.polygons)
                .map_err(|e| invalid(format!("{label}{e}")))?;
        }
        let mut wheels = Vec::with_capacity(state.polygons.len());
        for (w, poly) in state.polygons.iter_mut().enumerate() {
            let updates: Vec<ClassUpdate<'_>> = classes
                .iter()
                .map(|(share, wear, reference, d)| ClassUpdate {
                    k: share * params.mileage_per_iteration_m() / d,
                    wear: &wear[w],
                    reference: reference.map(|r| &r[w]),
                })
                .collect();
            let r = apply_update_classes(poly, &updates, params, &mut scratch)
                .map_err(|e| invalid(format!("wheel {}: {e}", crate::wheel_name(w))))?;
            state.mean_radius_loss_m[w] += r.mean_radius_loss_m;
            wheels.push(r);
        }
        let d: f64 = classes.iter().map(|c| c.3).sum();
        state.iteration = iteration;
        state.mileage_km = iteration as f64 * params.mileage_per_iteration_km;
        state.simulated_time_s += outcome.simulated_time_s;
        let report = IterationReport {
            iteration,
            simulated_distance_m: d,
            simulated_time_s: outcome.simulated_time_s,
            wheels,
        };
        observer
            .iteration_done(&state, &report, outcome.record)
            .map_err(|source| EvolutionError::Observer { iteration, source })?;
    }
    Ok(state)
}

/// Check one speed class of an outcome: its share, one accumulator per wheel on the wheel's
/// grid (and as many for the reference), finite non-negative wear, no rejected steps, a
/// positive distance.
fn check_class(
    share: f64,
    wear: &[WearAccumulator],
    reference: Option<&Vec<WearAccumulator>>,
    distance_m: f64,
    polygons: &[WheelPolygon],
) -> Result<(), String> {
    if !(share > 0.0 && share <= 1.0) {
        return Err(format!("mileage share {share}: must be in (0, 1]"));
    }
    if !(distance_m.is_finite() && distance_m > 0.0) {
        return Err(format!(
            "simulated distance {distance_m} m: must be finite and > 0"
        ));
    }
    for (what, accs) in
        std::iter::once(("", wear)).chain(reference.map(|r| ("round-wheel reference: ", &r[..])))
    {
        if accs.len() != polygons.len() {
            return Err(format!(
                "{what}{} wear accumulators for {} wheels",
                accs.len(),
                polygons.len()
            ));
        }
        for (w, (acc, poly)) in accs.iter().zip(polygons).enumerate() {
            let name = crate::wheel_name(w);
            if acc.n_bins() != poly.n_points() {
                return Err(format!(
                    "{what}wheel {name}: {} wear bins for a grid of {}",
                    acc.n_bins(),
                    poly.n_points()
                ));
            }
            if acc.rejected_steps() > 0 {
                return Err(format!(
                    "{what}wheel {name}: {} time steps had a non-finite or negative wear depth",
                    acc.rejected_steps()
                ));
            }
            if let Some(v) = acc.depth_m().iter().find(|v| !v.is_finite() || **v < 0.0) {
                return Err(format!("{what}wheel {name}: accumulated depth {v}"));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::spectrum;
    use crate::update::smoothing_bins;
    use std::f64::consts::PI;

    const C: f64 = 3.927;
    const N: usize = 1024;

    /// A toy pass: per revolution, bin i receives `base − beta·z_i` (z the current deviation,
    /// so troughs wear more: growth), one bin per step starting at the bin edge; `revs`
    /// revolutions; the simulated distance is revs·C. Optionally "continuous" steps that do not
    /// align with the bins (for the round-wheel test).
    struct ToyPass {
        base: f64,
        beta: f64,
        revs: usize,
        steps_per_rev: usize,
        calls: usize,
    }

    impl WearPass for ToyPass {
        type Error = String;
        type Record = usize;
        fn pass(
            &mut self,
            iteration: usize,
            polygons: &[WheelPolygon],
        ) -> Result<PassOutcome<usize>, String> {
            self.calls += 1;
            let mut wear = Vec::new();
            for p in polygons {
                let mut acc = WearAccumulator::for_polygon(p);
                let ds = C / self.steps_per_rev as f64;
                let s0 = -0.5 * p.bin_width_m();
                for k in 0..self.revs * self.steps_per_rev {
                    let s = s0 + (k % self.steps_per_rev) as f64 * ds;
                    let z = if self.steps_per_rev == p.n_points() {
                        p.samples_m()[k % self.steps_per_rev]
                    } else {
                        p.radius_deviation_m(s + 0.5 * ds)
                    };
                    acc.add(s, ds, (self.base - self.beta * z).max(0.0));
                }
                wear.push(acc);
            }
            Ok(PassOutcome {
                wear,
                reference_wear: None,
                classes: Vec::new(),
                simulated_distance_m: self.revs as f64 * C,
                simulated_time_s: 1.0,
                record: iteration,
            })
        }
    }

    struct Collect(Vec<(EvolutionState, usize)>);
    impl EvolutionObserver<usize> for Collect {
        type Error = String;
        fn iteration_done(
            &mut self,
            s: &EvolutionState,
            r: &IterationReport,
            rec: usize,
        ) -> Result<(), String> {
            assert_eq!(r.iteration, rec);
            self.0.push((s.clone(), rec));
            Ok(())
        }
    }

    fn harmonic(order: usize, a: f64) -> WheelPolygon {
        WheelPolygon::from_fn(C, N, |s| a * (2.0 * PI * order as f64 * s / C).cos()).unwrap()
    }

    /// Growth of a harmonic: with wear base − β z per revolution, Eq. 10 gives
    /// z ← z + (M/C)·β·H_n·z, H_n = sin(π n m/N)/(m sin(π n/N)) the moving-average gain, so the
    /// amplitude follows A_0 g^i with g = 1 + (M/C)βH_n (a geometric series). Exact up to
    /// round-off (~1e-14 per iteration): we demand 1e-9 relative after 8 iterations.
    #[test]
    fn toy_growth_follows_geometric_series() {
        let order = 18;
        let a0 = 5e-6;
        let params = EvolutionParams {
            iterations: 8,
            mileage_per_iteration_km: 1.0,
            max_change_per_iteration_um: 1e4,
            ..Default::default()
        };
        let beta = 1e-3; // per revolution: depth = 1e-7 − 1e-3·z, positive while |z| < 100 µm
        let base = 1e-7;
        let mut pass = ToyPass {
            base,
            beta,
            revs: 3,
            steps_per_rev: N,
            calls: 0,
        };
        let poly = vec![harmonic(order, a0), WheelPolygon::round(C, N).unwrap()];
        let mut obs = Collect(Vec::new());
        let end =
            run_evolution(&params, EvolutionState::initial(poly), &mut pass, &mut obs).unwrap();
        let m = smoothing_bins(params.smoothing_window_m, C / N as f64);
        let h = (PI * (order * m) as f64 / N as f64).sin()
            / (m as f64 * (PI * order as f64 / N as f64).sin());
        let g = 1.0 + params.mileage_per_iteration_m() / C * beta * h;
        assert_eq!(
            obs.0.len(),
            params.iterations,
            "one observation per iteration"
        );
        for (i, (s, _)) in obs.0.iter().enumerate() {
            let a = spectrum(&s.polygons[0], 40).unwrap().amplitude_um[order - 1] * 1e-6;
            let expect = a0 * g.powi(i as i32 + 1);
            eprintln!(
                "toy growth it {}: A = {a:e}, A0 g^i = {expect:e}, rel {:e}",
                i + 1,
                (a - expect) / expect
            );
            assert!(
                ((a - expect) / expect).abs() < 1e-9,
                "iteration {}: {a} vs {expect}",
                i + 1
            );
            // mean loss: base per revolution × M/C per iteration (the harmonic has zero mean)
            let loss = base * params.mileage_per_iteration_m() / C * (i + 1) as f64;
            assert!(((s.mean_radius_loss_m[0] - loss) / loss).abs() < 1e-9);
            assert!(((s.mean_radius_loss_m[1] - loss) / loss).abs() < 1e-9);
        }
        assert!(g > 1.2, "the test must show growth: g = {g}");
        assert_eq!(end.iteration, 8);
        assert!((end.mileage_km - 8.0).abs() < 1e-12);
        // the round wheel stayed round
        assert!(end.polygons[1].peak_to_peak_m() < 1e-12 * end.mean_radius_loss_m[1]);
    }

    /// A round wheel with uniform wear stays round, with steps that straddle bins. The
    /// accumulated depth is uniform to ~1e-13 relative (see the wear test), so the residual
    /// out-of-roundness must stay below 1e-11 of the mean loss.
    #[test]
    fn round_wheel_with_uniform_wear_stays_round() {
        let params = EvolutionParams {
            iterations: 5,
            ..Default::default()
        };
        let mut pass = ToyPass {
            base: 2e-8,
            beta: 0.0,
            revs: 4,
            steps_per_rev: 1777,
            calls: 0,
        };
        let poly = vec![WheelPolygon::round(C, N).unwrap(); 8];
        let end = run_evolution(
            &params,
            EvolutionState::initial(poly),
            &mut pass,
            &mut NoObserver,
        )
        .unwrap();
        for (p, loss) in end.polygons.iter().zip(&end.mean_radius_loss_m) {
            eprintln!(
                "round wheel: pp {:e} m, mean loss {loss:e} m",
                p.peak_to_peak_m()
            );
            assert!(*loss > 0.0);
            assert!(
                p.peak_to_peak_m() < 1e-11 * loss,
                "{} vs {loss}",
                p.peak_to_peak_m()
            );
        }
    }

    /// 6 iterations straight vs 3, JSON round trip of the state, 3 more: the same bits.
    #[test]
    fn resume_is_bit_identical() {
        let params = EvolutionParams {
            iterations: 6,
            mileage_per_iteration_km: 0.5,
            ..Default::default()
        };
        let init = || {
            vec![
                WheelPolygon::from_fn(C, N, |s| {
                    crate::initial::rounded_flat_m(s, C, 0.15, 1e-4, 0.3)
                        + 3e-6 * (2.0 * PI * 7.0 * s / C).sin()
                })
                .unwrap(),
                harmonic(20, 2e-6),
            ]
        };
        let mk = || ToyPass {
            base: 1e-7,
            beta: 2e-3,
            revs: 2,
            steps_per_rev: 1531,
            calls: 0,
        };
        let mut p1 = mk();
        let full = run_evolution(
            &params,
            EvolutionState::initial(init()),
            &mut p1,
            &mut NoObserver,
        )
        .unwrap();
        let half_params = EvolutionParams {
            iterations: 3,
            ..params.clone()
        };
        let mut p2 = mk();
        let half = run_evolution(
            &half_params,
            EvolutionState::initial(init()),
            &mut p2,
            &mut NoObserver,
        )
        .unwrap();
        let resumed_state = EvolutionState::from_json(&half.to_json()).unwrap();
        let mut p3 = mk();
        let resumed = run_evolution(&params, resumed_state, &mut p3, &mut NoObserver).unwrap();
        assert_eq!(p3.calls, 3);
        let bits = |s: &EvolutionState| -> Vec<u64> {
            let mut v: Vec<u64> = s
                .polygons
                .iter()
                .flat_map(|p| p.samples_m().iter().map(|x| x.to_bits()))
                .collect();
            v.extend(s.mean_radius_loss_m.iter().map(|x| x.to_bits()));
            v.push(s.mileage_km.to_bits());
            v.push(s.simulated_time_s.to_bits());
            v
        };
        assert_eq!(bits(&full), bits(&resumed));
        assert_ne!(bits(&full), bits(&half));
        // resuming a finished state does nothing (no pass, the same bits); more iterations
        // done than asked is an error
        let mut p5 = mk();
        let again = run_evolution(&params, full.clone(), &mut p5, &mut NoObserver).unwrap();
        assert_eq!(p5.calls, 0);
        assert_eq!(bits(&again), bits(&full));
        let mut p4 = mk();
        assert!(run_evolution(&half_params, full.clone(), &mut p4, &mut NoObserver).is_err());
    }

    #[test]
    fn invalid_outcomes_are_refused() {
        struct Bad;
        impl WearPass for Bad {
            type Error = String;
            type Record = ();
            fn pass(&mut self, _: usize, p: &[WheelPolygon]) -> Result<PassOutcome, String> {
                let mut acc = WearAccumulator::for_polygon(&p[0]);
                acc.add(0.0, 0.01, f64::NAN);
                Ok(PassOutcome {
                    wear: vec![acc],
                    reference_wear: None,
                    classes: Vec::new(),
                    simulated_distance_m: 1.0,
                    simulated_time_s: 0.1,
                    record: (),
                })
            }
        }
        let params = EvolutionParams {
            iterations: 1,
            ..Default::default()
        };
        let st = EvolutionState::initial(vec![WheelPolygon::round(C, N).unwrap()]);
        let e = run_evolution(&params, st, &mut Bad, &mut NoObserver)
            .unwrap_err()
            .to_string();
        assert!(e.contains("iteration 1") && e.contains("non-finite"), "{e}");
    }
}
