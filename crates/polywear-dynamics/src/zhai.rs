//! Zhai's explicit two-step integrator (Zhai 1996, IJNME 39:4199–4214).
//!
//! With `X`, `V`, `A` the displacements, velocities and accelerations:
//!
//! ```text
//! X_{n+1} = X_n + V_n Δt + (1/2 + ψ) A_n Δt² − ψ A_{n−1} Δt²
//! V_{n+1} = V_n + (1 + φ) A_n Δt − φ A_{n−1} Δt
//! A_{n+1} = a(t_{n+1}, X_{n+1}, V_{n+1})
//! ```
//!
//! with ψ = φ = 1/2, and ψ = φ = 0 at the first step (no `A_{n−1}` yet). No matrix is solved:
//! the accelerations come from the system ([`SecondOrderSystem`]), which for a diagonal mass
//! matrix is one force evaluation per step. Undamped, the scheme is conditionally stable up to
//! ω_max Δt = 2 and has no numerical damping below it (parameters.md §11, checked by the tests
//! below). The step allocates nothing.

use crate::error::{DynamicsError, StepError};

/// Safety factor on the stability limit used by [`check_time_step`]: Δt must not exceed
/// `TIME_STEP_SAFETY × 2/ω_max` (damping lowers the limit to ω Δt ≈ 1.92 at 2 % damping).
pub const TIME_STEP_SAFETY: f64 = 0.9;

/// A system of second-order ODEs `ẍ = a(t, x, ẋ)` (mass matrix already inverted).
pub trait SecondOrderSystem {
    /// Number of degrees of freedom.
    fn n_dof(&self) -> usize;
    /// Write the accelerations at time `t_s` and state (`x`, `v`) into `a`.
    /// Must not allocate (it is called once per time step).
    fn accelerations(
        &mut self,
        t_s: f64,
        x: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<(), StepError>;
    /// The mechanical energy of the state (J), if the system can compute it cheaply; used to
    /// detect energy growth (instability). Default: not available.
    fn energy_j(&self, _x: &[f64], _v: &[f64]) -> Option<f64> {
        None
    }
    /// Told just before each [`SecondOrderSystem::accelerations`] call how the accelerations
    /// about to be computed (a_n) and the previous ones (a_{n−1}) will enter the next
    /// velocity update, `v_{n+1} = v_n + c_a a_n − c_p a_{n−1}` (Zhai: c_a = (1 + φ)Δt,
    /// c_p = φΔt; the first step c_a = Δt, c_p = 0). A system that treats a stiff damping
    /// term implicitly (the coupled system's rail-head creep damping) needs them; the
    /// default ignores them.
    fn velocity_update_coefficients(&mut self, _c_a: f64, _c_p: f64) {}
}

/// Check a time step against the highest natural frequency kept, before a run:
/// Zhai's scheme (ψ = φ = 1/2) is stable for ω_max Δt < 2; this demands
/// Δt ≤ [`TIME_STEP_SAFETY`] × 2/ω_max. Returns ω_max Δt when the step is acceptable.
pub fn check_time_step(dt_s: f64, f_max_hz: f64) -> Result<f64, DynamicsError> {
    polywear_common::check_positive("time_step_s", dt_s)?;
    polywear_common::check_positive("highest_frequency_hz", f_max_hz)?;
    let omega = 2.0 * std::f64::consts::PI * f_max_hz;
    let limit_s = 2.0 / omega;
    let allowed_s = TIME_STEP_SAFETY * limit_s;
    if dt_s > allowed_s {
        return Err(DynamicsError::TimeStep {
            dt_s,
            f_max_hz,
            limit_s,
            allowed_s,
        });
    }
    Ok(omega * dt_s)
}

/// Zhai's two-step explicit integrator holding the state and its scratch buffers.
#[derive(Clone, Debug)]
pub struct ZhaiIntegrator {
    dt_s: f64,
    psi: f64,
    phi: f64,
    t_s: f64,
    step: u64,
    x: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    a_prev: Vec<f64>,
    initialised: bool,
    f_max_hz: Option<f64>,
    energy_ref_j: Option<f64>,
    energy_growth_limit: f64,
    energy_floor_j: f64,
    energy_check_interval: u64,
}

impl ZhaiIntegrator {
    /// An integrator for `n_dof` unknowns with time step `dt_s` and ψ = φ = 1/2.
    pub fn new(n_dof: usize, dt_s: f64) -> Result<Self, DynamicsError> {
        Self::with_parameters(n_dof, dt_s, 0.5, 0.5)
    }

    /// An integrator with explicit ψ, φ (for studies; ψ = φ = 1/2 is Zhai's recommended
    /// choice; other values are accepted in 0 ..= 1).
    pub fn with_parameters(
        n_dof: usize,
        dt_s: f64,
        psi: f64,
        phi: f64,
    ) -> Result<Self, DynamicsError> {
        polywear_common::check_positive("time_step_s", dt_s)?;
        polywear_common::check_range("zhai_psi", psi, 0.0, 1.0)?;
        polywear_common::check_range("zhai_phi", phi, 0.0, 1.0)?;
        Ok(ZhaiIntegrator {
            dt_s,
            psi,
            phi,
            t_s: 0.0,
            step: 0,
            x: vec![0.0; n_dof],
            v: vec![0.0; n_dof],
            a: vec![0.0; n_dof],
            a_prev: vec![0.0; n_dof],
            initialised: false,
            f_max_hz: None,
            energy_ref_j: None,
            energy_growth_limit: 1.0e4,
            energy_floor_j: 1.0e-12,
            energy_check_interval: 64,
        })
    }

    /// Declare the highest natural frequency of the system (Hz): used in the diagnosis of a
    /// blow-up (Δt compared with 2/ω_max).
    pub fn set_highest_frequency_hz(&mut self, f_max_hz: f64) {
        self.f_max_hz = Some(f_max_hz);
    }

    /// Energy-growth detection: a blow-up is declared when the system's energy exceeds
    /// `factor` × max(initial energy, `floor_j`). Checked every `interval` steps.
    pub fn set_energy_check(&mut self, factor: f64, floor_j: f64, interval: u64) {
        self.energy_growth_limit = factor;
        self.energy_floor_j = floor_j;
        self.energy_check_interval = interval.max(1);
    }

    /// Set the initial state (t0, x0, v0) and evaluate the initial accelerations.
    pub fn initialise<S: SecondOrderSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0_s: f64,
        x0: &[f64],
        v0: &[f64],
    ) -> Result<(), DynamicsError> {
        let n = self.x.len();
        if sys.n_dof() != n || x0.len() != n || v0.len() != n {
            return Err(DynamicsError::Model(format!(
                "state size mismatch: integrator {n}, system {}, x0 {}, v0 {}",
                sys.n_dof(),
                x0.len(),
                v0.len()
            )));
        }
        self.t_s = t0_s;
        self.step = 0;
        self.x.copy_from_slice(x0);
        self.v.copy_from_slice(v0);
        // a_0 enters the first step with ψ = φ = 0
        sys.velocity_update_coefficients(self.dt_s, 0.0);
        sys.accelerations(t0_s, &self.x, &self.v, &mut self.a)
            .map_err(|e| self.blowup(e.to_string()))?;
        self.check_finite()?;
        self.a_prev.copy_from_slice(&self.a);
        self.energy_ref_j = sys.energy_j(&self.x, &self.v);
        self.initialised = true;
        Ok(())
    }

    /// Advance one time step. Allocates nothing (except when building an error).
    pub fn step<S: SecondOrderSystem + ?Sized>(
        &mut self,
        sys: &mut S,
    ) -> Result<(), DynamicsError> {
        if !self.initialised {
            return Err(DynamicsError::Model(
                "ZhaiIntegrator::step called before initialise".into(),
            ));
        }
        let dt = self.dt_s;
        let dt2 = dt * dt;
        // Zhai 1996, Eq. (2): first step with ψ = φ = 0 (no A_{n−1}).
        let (psi, phi) = if self.step == 0 {
            (0.0, 0.0)
        } else {
            (self.psi, self.phi)
        };
        let cx_a = (0.5 + psi) * dt2;
        let cx_p = psi * dt2;
        let cv_a = (1.0 + phi) * dt;
        let cv_p = phi * dt;
        for (((x, v), &a), &ap) in self
            .x
            .iter_mut()
            .zip(self.v.iter_mut())
            .zip(&self.a)
            .zip(&self.a_prev)
        {
            *x += *v * dt + cx_a * a - cx_p * ap;
            *v += cv_a * a - cv_p * ap;
        }
        std::mem::swap(&mut self.a, &mut self.a_prev);
        self.step += 1;
        self.t_s += dt;
        let t = self.t_s;
        // the accelerations computed now enter the next step with ψ, φ (step ≥ 1)
        sys.velocity_update_coefficients((1.0 + self.phi) * dt, self.phi * dt);
        if let Err(e) = sys.accelerations(t, &self.x, &self.v, &mut self.a) {
            return Err(self.blowup(format!("{e}{}", self.dt_hint())));
        }
        self.check_finite_step()?;
        if self.step % self.energy_check_interval == 0 {
            if let (Some(e0), Some(e)) = (self.energy_ref_j, sys.energy_j(&self.x, &self.v)) {
                let limit = self.energy_growth_limit * e0.abs().max(self.energy_floor_j);
                if !(e <= limit) {
                    return Err(self.blowup(format!(
                        "energy grew to {e:.3e} J, more than {:.0e} x the initial {e0:.3e} J{}",
                        self.energy_growth_limit,
                        self.dt_hint()
                    )));
                }
            }
        }
        Ok(())
    }

    /// Every displacement, velocity and acceleration finite (after `initialise`).
    fn check_finite(&self) -> Result<(), DynamicsError> {
        let all = |s: &[f64]| s.iter().all(|x| x.is_finite());
        if all(&self.x) && all(&self.v) && all(&self.a) {
            return Ok(());
        }
        let idx = (0..self.x.len())
            .find(|&i| !(self.x[i].is_finite() && self.v[i].is_finite() && self.a[i].is_finite()))
            .unwrap_or(0);
        Err(self.blowup(format!(
            "non-finite state at degree of freedom {idx}{}",
            self.dt_hint()
        )))
    }

    /// The new accelerations finite (after a step). Enough: x and v are finite after
    /// `initialise` (checked) and stay so while every a is (the update adds finite multiples
    /// of them). Four independent partial sums (vectorisable; a NaN or an infinity in any
    /// entry makes its lane non-finite; an overflow of the sum alone only sends the search
    /// to the full check).
    fn check_finite_step(&self) -> Result<(), DynamicsError> {
        let mut lanes = [0.0f64; 4];
        let chunks = self.a.chunks_exact(4);
        let rest = chunks.remainder();
        for c in chunks {
            for j in 0..4 {
                lanes[j] += c[j];
            }
        }
        for (j, r) in rest.iter().enumerate() {
            lanes[j] += r;
        }
        if lanes.iter().all(|l| l.is_finite()) {
            return Ok(());
        }
        self.check_finite()?;
        Err(self.blowup(format!("accelerations overflow{}", self.dt_hint())))
    }

    fn dt_hint(&self) -> String {
        match self.f_max_hz {
            Some(f) => {
                let lim = 2.0 / (2.0 * std::f64::consts::PI * f);
                if self.dt_s >= lim * TIME_STEP_SAFETY {
                    format!(
                        "; likely cause: time step {:.3e} s too large for the highest frequency kept \
                         {f:.1} Hz (2/omega_max = {lim:.3e} s)",
                        self.dt_s
                    )
                } else {
                    format!(
                        "; time step {:.3e} s is below 2/omega_max = {lim:.3e} s of the declared \
                         highest frequency {f:.1} Hz: look for a stiffer element than declared \
                         (contact spring) or an input out of range",
                        self.dt_s
                    )
                }
            }
            None => format!(
                "; likely cause: time step {:.3e} s too large for the highest frequency of the \
                 system (compare with 2/omega_max)",
                self.dt_s
            ),
        }
    }

    fn blowup(&self, cause: String) -> DynamicsError {
        DynamicsError::Blowup {
            step: self.step,
            time_s: self.t_s,
            cause,
        }
    }

    /// Current displacements.
    pub fn x(&self) -> &[f64] {
        &self.x
    }
    /// Current velocities.
    pub fn v(&self) -> &[f64] {
        &self.v
    }
    /// Current accelerations.
    pub fn a(&self) -> &[f64] {
        &self.a
    }
    /// Current time, s.
    pub fn time_s(&self) -> f64 {
        self.t_s
    }
    /// Number of steps taken since [`ZhaiIntegrator::initialise`].
    pub fn step_index(&self) -> u64 {
        self.step
    }
    /// The time step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }
    /// The displacements, velocities, accelerations and the previous step's accelerations,
    /// to be changed together by a linear map of the state that the system's equations
    /// commute with (a change of coordinates between steps, e.g. a track beam moved on
    /// under the vehicle); the integration continues without a restart.
    pub fn fields_mut(&mut self) -> [&mut [f64]; 4] {
        [&mut self.x, &mut self.v, &mut self.a, &mut self.a_prev]
    }

    /// Overwrite the displacements and velocities (e.g. after static settling); the next
    /// call to [`ZhaiIntegrator::initialise`] is needed to refresh the accelerations.
    pub fn state_mut(&mut self) -> (&mut [f64], &mut [f64]) {
        self.initialised = false;
        (&mut self.x, &mut self.v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Linear oscillator ẍ + 2ζω ẋ + ω² x = 0.
    struct Osc {
        omega: f64,
        zeta: f64,
    }
    impl SecondOrderSystem for Osc {
        fn n_dof(&self) -> usize {
            1
        }
        fn accelerations(
            &mut self,
            _t: f64,
            x: &[f64],
            v: &[f64],
            a: &mut [f64],
        ) -> Result<(), StepError> {
            a[0] = -self.omega * self.omega * x[0] - 2.0 * self.zeta * self.omega * v[0];
            Ok(())
        }
        fn energy_j(&self, x: &[f64], v: &[f64]) -> Option<f64> {
            Some(0.5 * v[0] * v[0] + 0.5 * self.omega * self.omega * x[0] * x[0])
        }
    }

    /// The integrator tells the system, before each acceleration call, the coefficients with
    /// which those accelerations enter the next velocity update (exact: they are the same
    /// products of Δt and φ the step uses): (Δt, 0) for a_0, then ((1+φ)Δt, φΔt); and the
    /// velocity then obeys them (v₁ = v₀ + Δt a₀, v₂ = v₁ + 1.5Δt a₁ − 0.5Δt a₀).
    #[test]
    fn velocity_update_coefficients_are_announced() {
        struct Rec {
            seen: Vec<(f64, f64)>,
        }
        impl SecondOrderSystem for Rec {
            fn n_dof(&self) -> usize {
                1
            }
            fn accelerations(
                &mut self,
                t: f64,
                _x: &[f64],
                _v: &[f64],
                a: &mut [f64],
            ) -> Result<(), StepError> {
                a[0] = 1.0 + t;
                Ok(())
            }
            fn velocity_update_coefficients(&mut self, c_a: f64, c_p: f64) {
                self.seen.push((c_a, c_p));
            }
        }
        let dt = 0.1;
        let mut sys = Rec { seen: Vec::new() };
        let mut it = ZhaiIntegrator::new(1, dt).unwrap();
        it.initialise(&mut sys, 0.0, &[0.0], &[0.0]).unwrap();
        it.step(&mut sys).unwrap();
        let v1 = it.v()[0];
        it.step(&mut sys).unwrap();
        let v2 = it.v()[0];
        assert_eq!(
            sys.seen,
            vec![(dt, 0.0), (1.5 * dt, 0.5 * dt), (1.5 * dt, 0.5 * dt)]
        );
        // a_0 = 1, a_1 = 1.1
        assert!((v1 - sys.seen[0].0 * 1.0).abs() < 1e-15);
        assert!((v2 - (v1 + sys.seen[1].0 * 1.1 - sys.seen[1].1 * 1.0)).abs() < 1e-15);
    }

    fn run(omega_dt: f64, steps: usize) -> Result<f64, DynamicsError> {
        let omega = 10.0;
        let dt = omega_dt / omega;
        let mut sys = Osc { omega, zeta: 0.0 };
        let mut it = ZhaiIntegrator::new(1, dt)?;
        it.set_energy_check(1.0e6, 0.0, 16);
        it.initialise(&mut sys, 0.0, &[1.0], &[0.0])?;
        let mut amax: f64 = 0.0;
        for _ in 0..steps {
            it.step(&mut sys)?;
            amax = amax.max(it.x()[0].abs());
        }
        Ok(amax)
    }

    #[test]
    fn zhai_oscillator_stable_at_1_9() {
        // Below the limit ω Δt = 2 the spectral radius is 1 (parameters.md §11): the
        // amplitude stays bounded (the transient factor of the start-up step stays O(10)).
        let amax = run(1.9, 20_000).expect("must stay stable");
        assert!(amax < 20.0, "amplitude {amax}");
    }

    #[test]
    fn zhai_oscillator_unstable_at_2_1() {
        // Above the limit a root leaves the unit circle: the energy check (1e6 x initial)
        // or the non-finite check must fire, naming the step and the time step as cause.
        match run(2.1, 20_000) {
            Err(DynamicsError::Blowup { step, cause, .. }) => {
                assert!(step > 0 && step < 20_000);
                assert!(cause.contains("time step"), "{cause}");
            }
            other => panic!("expected a blow-up, got {other:?}"),
        }
    }

    #[test]
    fn zhai_energy_conserved_undamped() {
        // ω Δt = 0.1, 2000 periods. The scheme has no numerical damping: the discrete energy
        // oscillates within a band of relative width O((ωΔt)²) (measured 7.5e-3 = 0.75 (ωΔt)²
        // here; bound asserted (ωΔt)² = 1e-2) and shows no drift: the extremes over the last
        // 100 periods equal those over the first 100 to 1e-6 relative (a dissipative or
        // anti-dissipative error of even 1e-9 per step would move them by 1.2e-5).
        let omega = 2.0 * std::f64::consts::PI;
        let dt = 0.1 / omega;
        let mut sys = Osc { omega, zeta: 0.0 };
        let mut it = ZhaiIntegrator::new(1, dt).unwrap();
        it.initialise(&mut sys, 0.0, &[1.0], &[0.0]).unwrap();
        let steps_per_period = (1.0 / dt) as usize;
        let periods = 2000;
        let e0 = sys.energy_j(it.x(), it.v()).unwrap();
        let (mut first_max, mut first_min) = (f64::MIN, f64::MAX);
        let (mut last_max, mut last_min) = (f64::MIN, f64::MAX);
        for k in 0..periods * steps_per_period {
            it.step(&mut sys).unwrap();
            let e = sys.energy_j(it.x(), it.v()).unwrap() / e0;
            if k >= 10 && k < 100 * steps_per_period {
                first_max = first_max.max(e);
                first_min = first_min.min(e);
            }
            if k >= (periods - 100) * steps_per_period {
                last_max = last_max.max(e);
                last_min = last_min.min(e);
            }
        }
        let band = first_max - first_min;
        assert!(band < 1.0e-2, "energy band {band}");
        assert!(
            (last_max - first_max).abs() < 1e-6,
            "drift of max {first_max} -> {last_max}"
        );
        assert!(
            (last_min - first_min).abs() < 1e-6,
            "drift of min {first_min} -> {last_min}"
        );
    }

    #[test]
    fn zhai_second_order_accuracy() {
        // Damped oscillator, error at t = 1 s against the exact solution: halving Δt must
        // divide the error by 4 (second order), accepted 3.6 ..= 4.4.
        let omega = 2.0 * std::f64::consts::PI * 2.0;
        let zeta: f64 = 0.05;
        let exact = |t: f64| {
            let wd = omega * (1.0 - zeta * zeta).sqrt();
            (-zeta * omega * t).exp() * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin())
        };
        let err = |n: usize| {
            let dt = 1.0 / n as f64;
            let mut sys = Osc { omega, zeta };
            let mut it = ZhaiIntegrator::new(1, dt).unwrap();
            it.initialise(&mut sys, 0.0, &[1.0], &[0.0]).unwrap();
            for _ in 0..n {
                it.step(&mut sys).unwrap();
            }
            (it.x()[0] - exact(it.time_s())).abs()
        };
        let (e1, e2, e3) = (err(400), err(800), err(1600));
        let (r1, r2) = (e1 / e2, e2 / e3);
        assert!(
            (3.6..=4.4).contains(&r1) && (3.6..=4.4).contains(&r2),
            "ratios {r1} {r2}"
        );
    }

    #[test]
    fn check_time_step_rejects_large_steps() {
        // 1e-4 s against 2 kHz: ω Δt = 1.26 < 1.8 accepted; against 3 kHz: 1.88 > 1.8 rejected.
        let r = check_time_step(1e-4, 2000.0).unwrap();
        assert!((r - 2.0 * std::f64::consts::PI * 0.2).abs() < 1e-12);
        assert!(matches!(
            check_time_step(1e-4, 3000.0),
            Err(DynamicsError::TimeStep { .. })
        ));
        assert!(check_time_step(-1.0, 10.0).is_err());
    }
}
