//! Moving the modal beam on under the vehicle (a moving window).
//!
//! The modal rail is a beam of length L, pinned at both ends, with the sine modes
//! `sin(kπx/L)`, k = 1..n. A pass on a beam that covers the whole distance costs per step in
//! proportion to the distance (the number of modes and sleepers grows with L), so a pass of
//! 160 revolutions runs on a 700 m beam. Instead the beam can be moved on: when the vehicle
//! has run some distance, the beam's origin moves forward by a whole number `m` of sleeper
//! spacings, Δ = m·s, and the rail field is carried over:
//!
//! - the modal field `w(x) = Σ_j q_j sin(jπx/L)` becomes `w'(x') = w(x' + Δ)` on
//!   `0 ≤ x' ≤ L − Δ` and zero beyond (the new stretch ahead is at rest), projected on the
//!   same modes: `q'_k = Σ_j P_kj q_j` with
//!   `P_kj = (2/L) ∫₀^{L−Δ} sin(jπ(x' + Δ)/L) sin(kπx'/L) dx'` (closed form below);
//! - sleeper and ballast block `i` takes the state of block `i + m`; the last `m` are at rest.
//!
//! The carried-over field is exact where it lies in the span of the modes, and it does when
//! the field vanishes at the dropped stretch `[0, Δ]` (the beam behind the rear wheelset,
//! more than the end margin away from any load): the projection then loses only what the
//! kink of a non-zero `w(Δ)` would add above the modal cut-off, and the modal truncation's
//! own ringing (a point load's field truncated at the cut-off rings along the whole beam at
//! the top modes' wavelength; the move re-expands it). Displacements, velocities and
//! accelerations (the integrator's current and previous) are carried by the same linear
//! map, so Zhai's integrator continues without a restart; for the accelerations, whose
//! ringing is larger relative to the field, the carry-over is approximate.
//!
//! ```
//! use polywear_track::window::shift_matrix;
//! // no shift: the identity
//! let p = shift_matrix(5, 60.0, 0.0);
//! for k in 0..5 {
//!     for j in 0..5 {
//!         let want = if j == k { 1.0 } else { 0.0 };
//!         assert!((p[k * 5 + j] - want).abs() < 1e-12);
//!     }
//! }
//! ```

use std::f64::consts::PI;

/// `P_kj` (row k = new mode, column j = old mode, 0-based for modes k + 1, j + 1),
/// row-major `n × n`, for a beam of `length_m` whose origin moves forward by `shift_m`.
pub fn shift_matrix(n: usize, length_m: f64, shift_m: f64) -> Vec<f64> {
    let l = length_m;
    let d = shift_m;
    let x_end = l - d;
    let alpha = PI / l;
    // ∫₀^X cos(m α x + c) dx
    let int_cos = |m: f64, c: f64| {
        if m == 0.0 {
            x_end * c.cos()
        } else {
            ((m * alpha * x_end + c).sin() - c.sin()) / (m * alpha)
        }
    };
    let mut p = vec![0.0; n * n];
    for k in 1..=n {
        for j in 1..=n {
            // sin A sin B = ½[cos(A − B) − cos(A + B)], A = jα(x + Δ), B = kαx
            let c = j as f64 * alpha * d;
            let i = 0.5 * (int_cos(j as f64 - k as f64, c) - int_cos((j + k) as f64, c));
            p[(k - 1) * n + (j - 1)] = 2.0 / l * i;
        }
    }
    p
}

/// `out = P[..n, ..n] q` for the leading `n = q.len()` modes of a matrix of `n_max` columns.
pub(crate) fn apply(p: &[f64], n_max: usize, q: &[f64], out: &mut [f64]) {
    let n = q.len();
    for (k, o) in out.iter_mut().enumerate().take(n) {
        let row = &p[k * n_max..k * n_max + n];
        *o = row.iter().zip(q).map(|(a, b)| a * b).sum();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A field that vanishes on the dropped stretch is carried over as the field moved by
    /// Δ: a Gaussian bump resolved by the modes, checked at points along the new beam
    /// (beyond the old beam's end the carried field is zero).
    #[test]
    fn shifted_field_matches_the_field_moved_by_delta() {
        let (l, d, n) = (60.0, 6.0, 120);
        // a localised Gaussian field at 35 m of width σ = 2.5 m, projected on the modes by
        // quadrature: its sine spectrum falls as exp(−(kπσ/L)²/4), 1e-27 at the 120th mode
        let w = |x: f64| (-((x - 35.0) / 2.5).powi(2)).exp();
        let nq = 24_000;
        let h = l / nq as f64;
        let q: Vec<f64> = (1..=n)
            .map(|k| {
                (0..nq)
                    .map(|i| {
                        let x = (i as f64 + 0.5) * h;
                        w(x) * (k as f64 * PI * x / l).sin()
                    })
                    .sum::<f64>()
                    * h
                    * 2.0
                    / l
            })
            .collect();
        let p = shift_matrix(n, l, d);
        let mut q2 = vec![0.0; n];
        apply(&p, n, &q, &mut q2);
        let field = |q: &[f64], x: f64| -> f64 {
            q.iter()
                .enumerate()
                .map(|(j, c)| c * ((j + 1) as f64 * PI * x / l).sin())
                .sum()
        };
        // the moved field is the old one Δ further on: the field is resolved and vanishes
        // (e^{−(29/2.5)²}) on the dropped stretch, so the only error is round-off (a few
        // 1e-16 per term over 120 terms)
        let mut worst = 0.0_f64;
        for i in 0..=600 {
            let x = i as f64 * 0.1;
            let want = if x + d <= l { field(&q, x + d) } else { 0.0 };
            worst = worst.max((field(&q2, x) - want).abs());
        }
        assert!(worst < 1e-12, "worst {worst:e}");
    }

    /// Shifting twice by Δ equals shifting once by 2Δ on a field that vanishes on the
    /// dropped stretches (the map is a restriction of the translation).
    #[test]
    fn two_shifts_compose() {
        let (l, d, n) = (48.0, 3.0, 60);
        let q: Vec<f64> = (0..n)
            .map(|j| {
                let k = (j + 1) as f64;
                // the sine coefficients of a Gaussian at 24 m of width σ = 3 m, closed form
                // (2/L) σ√π exp(−(kπσ/L)²/4) sin(kπ·24/L): it is 6σ from the dropped
                // stretch [0, 2Δ] and resolved by the modes (8e-16 at the 60th)
                let sigma = 3.0;
                let c = 2.0 / l * sigma * PI.sqrt() * (-(k * PI * sigma / l).powi(2) / 4.0).exp();
                c * (k * PI * 24.0 / l).sin()
            })
            .collect();
        let (p1, p2) = (shift_matrix(n, l, d), shift_matrix(n, l, 2.0 * d));
        let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        apply(&p1, n, &q, &mut a);
        apply(&p1, n, &a, &mut b);
        apply(&p2, n, &q, &mut c);
        let scale = q.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let worst = b
            .iter()
            .zip(&c)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-12 * scale, "worst {worst:e} of {scale:e}");
    }
}
