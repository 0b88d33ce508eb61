//! Wear accumulation on the wheel circumference (seed Eq. 11 mapping, DESIGN.md §3).

use serde::{Deserialize, Serialize};

use crate::coherence::RevolutionSamples;

/// Wear depth accumulated on the circumferential bins of one wheel during a pass.
///
/// Bin `i` is centred on the polygon's grid point `s_i = i·Δs` and covers
/// `[(i − ½)Δs, (i + ½)Δs)`. During a time step the contact moves from `s` to `s + ds` on the
/// wheel (ds = the distance rolled, V·Δt with the spin perturbation; negative when rolling
/// backwards); the patch's per-pass depth `W` (Eq. 11: the along-track integral of the local
/// wear, maximised over the lateral strips, m) is added to every bin the segment overlaps,
/// weighted by the exact overlap over the bin width. Over whole revolutions at constant W,
/// every bin therefore receives W per revolution. A pass is timed to R revolutions at the
/// nominal speed, and the spin perturbation makes the rolled arc differ by a few mm (9.9973
/// revolutions measured on a class-5 pass, 10.0022 on a smooth one): the arc at the pass's
/// end then has one passage fewer or more than the rest. The paired round-wheel pass, which
/// starts at the same place, cancels most of it in the wheel-locked part.
///
/// Each complete revolution (a circumference rolled, counted from the start of the pass) is
/// also kept as a sample for [`revolution_samples`](Self::revolution_samples): the
/// scatter of the wear from one revolution to the next, which separates the wear locked to the
/// wheel from the track-driven rest ([`crate::coherence`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WearAccumulator {
    circumference_m: f64,
    depth_m: Vec<f64>,
    rolled_m: f64,
    rejected_steps: u64,
    #[serde(default)]
    revolutions: RevolutionSamples,
    #[serde(default)]
    current_revolution_m: Vec<f64>,
    #[serde(default)]
    current_revolution_index: u64,
    #[serde(default)]
    current_revolution_rolled_m: f64,
}

impl WearAccumulator {
    /// Empty accumulator for `n_bins` bins (the polygon's grid size) on a wheel of
    /// circumference `circumference_m`.
    pub fn new(n_bins: usize, circumference_m: f64) -> Self {
        let n = n_bins.max(1);
        WearAccumulator {
            circumference_m,
            depth_m: vec![0.0; n],
            rolled_m: 0.0,
            rejected_steps: 0,
            revolutions: RevolutionSamples::new(n),
            current_revolution_m: vec![0.0; n],
            current_revolution_index: 0,
            current_revolution_rolled_m: 0.0,
        }
    }

    /// Accumulator matching a polygon's grid.
    pub fn for_polygon(p: &crate::WheelPolygon) -> Self {
        Self::new(p.n_points(), p.circumference_m())
    }

    /// Zero everything (keeps the allocation).
    pub fn clear(&mut self) {
        self.depth_m.iter_mut().for_each(|d| *d = 0.0);
        self.rolled_m = 0.0;
        self.rejected_steps = 0;
        self.revolutions = RevolutionSamples::new(self.depth_m.len());
        self.current_revolution_m.iter_mut().for_each(|d| *d = 0.0);
        self.current_revolution_index = 0;
        self.current_revolution_rolled_m = 0.0;
    }

    /// A revolution counts as complete when at least this share of a circumference was rolled.
    const COMPLETE_SHARE: f64 = 0.99;

    fn close_revolution(&mut self) {
        if self.current_revolution_rolled_m >= Self::COMPLETE_SHARE * self.circumference_m {
            self.revolutions.push_revolution(&self.current_revolution_m);
        }
        self.current_revolution_m.iter_mut().for_each(|d| *d = 0.0);
        self.current_revolution_rolled_m = 0.0;
    }

    /// The per-revolution samples of the pass so far (the last revolution included when
    /// complete).
    pub fn revolution_samples(&self) -> RevolutionSamples {
        let mut st = self.revolutions.clone();
        if self.current_revolution_rolled_m >= Self::COMPLETE_SHARE * self.circumference_m {
            st.push_revolution(&self.current_revolution_m);
        }
        st
    }

    /// Add one time step: the contact moves from arc coordinate `s_m` over `ds_m` on the wheel
    /// while removing `depth_per_pass_m` per passage (≥ 0). No allocation.
    ///
    /// Non-finite inputs or a negative depth are not added but counted
    /// ([`rejected_steps`](Self::rejected_steps)); the evolution loop refuses such a pass.
    #[inline]
    pub fn add(&mut self, s_m: f64, ds_m: f64, depth_per_pass_m: f64) {
        if !(s_m.is_finite() && ds_m.is_finite() && depth_per_pass_m.is_finite())
            || depth_per_pass_m < 0.0
        {
            self.rejected_steps += 1;
            return;
        }
        if self.current_revolution_m.len() != self.depth_m.len() {
            // deserialised from an older file without the revolution samples
            self.current_revolution_m = vec![0.0; self.depth_m.len()];
            self.revolutions = RevolutionSamples::new(self.depth_m.len());
        }
        let c = self.circumference_m;
        let len = ds_m.abs();
        let start = if ds_m > 0.0 { s_m } else { s_m + ds_m };
        // revolution samples: the share of the step before the end of the current revolution
        // goes to it, the rest to the next (a step is far shorter than a circumference)
        let end_of_rev = (self.current_revolution_index + 1) as f64 * c;
        let before = self.rolled_m;
        self.rolled_m += len;
        if self.rolled_m >= end_of_rev {
            let first = (end_of_rev - before).clamp(0.0, len);
            // the part rolled first: the low end of the segment rolling forwards, the high
            // end rolling backwards
            let (first_start, rest_start) = if ds_m > 0.0 {
                (start, start + first)
            } else {
                (start + len - first, start)
            };
            spread(
                &mut self.current_revolution_m,
                c,
                first_start,
                first,
                depth_per_pass_m,
            );
            self.current_revolution_rolled_m += first;
            self.close_revolution();
            self.current_revolution_index += 1;
            spread(
                &mut self.current_revolution_m,
                c,
                rest_start,
                len - first,
                depth_per_pass_m,
            );
            self.current_revolution_rolled_m += len - first;
        } else {
            spread(
                &mut self.current_revolution_m,
                c,
                start,
                len,
                depth_per_pass_m,
            );
            self.current_revolution_rolled_m += len;
        }
        spread(&mut self.depth_m, c, start, len, depth_per_pass_m);
    }

    /// Accumulated depth per bin, m (the sum over the pass of W × overlap/Δs).
    pub fn depth_m(&self) -> &[f64] {
        &self.depth_m
    }

    /// Number of bins.
    pub fn n_bins(&self) -> usize {
        self.depth_m.len()
    }

    /// Circumference, m.
    pub fn circumference_m(&self) -> f64 {
        self.circumference_m
    }

    /// Total distance rolled on the wheel (Σ|ds|), m.
    pub fn rolled_distance_m(&self) -> f64 {
        self.rolled_m
    }

    /// Wheel revolutions covered (rolled distance / C).
    pub fn revolutions(&self) -> f64 {
        self.rolled_m / self.circumference_m
    }

    /// Steps refused because of a non-finite input or a negative depth.
    pub fn rejected_steps(&self) -> u64 {
        self.rejected_steps
    }
}

/// Add `depth` × (overlap / bin width) to every bin of `bins` (bin i centred on i·Δs) that
/// the segment `[start_m, start_m + len_m)` of a wheel of circumference `c` overlaps. No
/// allocation.
#[inline]
fn spread(bins: &mut [f64], c: f64, start_m: f64, len_m: f64, depth: f64) {
    if len_m == 0.0 || depth == 0.0 {
        return;
    }
    let n = bins.len();
    let nf = n as f64;
    let inv = nf / c;
    // position in bin units, bin i covering [i, i+1)
    let mut u = start_m * inv + 0.5;
    if !(0.0..nf).contains(&u) {
        u = u.rem_euclid(nf);
    }
    let mut i = u as usize; // u ≥ 0: truncation = floor
    if i >= n {
        i = 0;
        u = 0.0;
    }
    let mut frac = u - i as f64; // position inside bin i
    let mut remaining = len_m * inv;
    while remaining > 0.0 {
        let take = (1.0 - frac).min(remaining);
        bins[i] += depth * take;
        remaining -= take;
        frac = 0.0;
        i += 1;
        if i == n {
            i = 0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Constant depth over whole revolutions with a step that is not commensurate with the
    /// bins (2.0539 mm vs Δs = 0.9587 mm) and an arbitrary start: every bin receives
    /// depth × revolutions. The sum of overlaps is exact; the only error is the resolution of
    /// the segment ends, whose coordinate (magnitude ≤ C, i.e. ≤ N bins) is known to ε·N bins:
    /// at most two ends fall in a bin per revolution, so the relative error per bin is bounded
    /// by 2·ε·N = 1.8e-12 for N = 4096, which we demand (forward and backward).
    #[test]
    fn uniform_depth_over_whole_revolutions() {
        let c = 3.927;
        let n = 4096;
        let revs = 10usize;
        let steps_per_rev = 1912usize; // ds = C/1912 = 2.0539 mm
        let ds = c / steps_per_rev as f64;
        let depth = 3.7e-8;
        let mut acc = WearAccumulator::new(n, c);
        let s0 = 1.234_567;
        for k in 0..revs * steps_per_rev {
            acc.add(s0 + (k % steps_per_rev) as f64 * ds, ds, depth);
        }
        let expect = depth * revs as f64;
        let worst = acc
            .depth_m()
            .iter()
            .map(|d| ((d - expect) / expect).abs())
            .fold(0.0, f64::max);
        let tol = 2.0 * f64::EPSILON * n as f64;
        eprintln!("uniform wear forward: worst {worst:e} (bound {tol:e})");
        assert!(worst < tol, "worst relative deviation {worst}");
        assert!((acc.revolutions() - revs as f64).abs() < 1e-9);
        // the same backwards
        let mut back = WearAccumulator::new(n, c);
        for k in 0..revs * steps_per_rev {
            back.add(s0 - (k % steps_per_rev) as f64 * ds, -ds, depth);
        }
        let worst = back
            .depth_m()
            .iter()
            .map(|d| ((d - expect) / expect).abs())
            .fold(0.0, f64::max);
        eprintln!("uniform wear backward: worst {worst:e}");
        assert!(worst < tol, "backwards: {worst}");
    }

    /// A step straddling two bins splits in the exact overlap ratio; a step longer than a
    /// bin fills the inner bins with the full depth.
    #[test]
    fn straddling_steps_split_exactly() {
        let mut acc = WearAccumulator::new(100, 1.0); // Δs = 0.01, bin 3 covers [0.025, 0.035)
        acc.add(0.0325, 0.005, 1.0);
        assert!((acc.depth_m()[3] - 0.25).abs() < 1e-12);
        assert!((acc.depth_m()[4] - 0.25).abs() < 1e-12);
        acc.clear();
        acc.add(1.0, 0.03, 2.0); // s = C wraps to 0: half of bin 0, bins 1-2, half of bin 3
        assert!((acc.depth_m()[0] - 1.0).abs() < 1e-12);
        assert!((acc.depth_m()[1] - 2.0).abs() < 1e-12);
        assert!((acc.depth_m()[2] - 2.0).abs() < 1e-12);
        assert!((acc.depth_m()[3] - 1.0).abs() < 1e-12);
        assert_eq!(acc.depth_m()[99], 0.0);
        acc.add(f64::NAN, 0.01, 1.0);
        acc.add(0.1, 0.01, -1.0);
        assert_eq!(acc.rejected_steps(), 2);
    }

    /// Rolling backwards across revolution boundaries: constant depth 1 over 2.5 revolutions
    /// in steps of −13 mm on a 1 m wheel of 64 bins (not commensurate with the bins or the
    /// circumference). Each complete revolution sample must receive exactly 1 in every bin
    /// (the step straddling a boundary is split with the part rolled first, the high end, in
    /// the old revolution); to 1e-9 (round-off of the overlaps). Putting the wrong end of the
    /// split step in a revolution moves up to 0.8 bin of depth between two bins.
    #[test]
    fn backward_rolling_splits_revolutions_at_the_right_end() {
        let (c, n) = (1.0, 64);
        let mut acc = WearAccumulator::new(n, c);
        let ds: f64 = -0.013;
        let steps = (2.5 * c / ds.abs()) as usize;
        let mut s = 0.7;
        for _ in 0..steps {
            acc.add(s, ds, 1.0);
            s = (s + ds).rem_euclid(c);
        }
        let samples = acc.revolution_samples();
        assert_eq!(samples.revolutions(), 2);
        for b in samples.blocks() {
            for v in b {
                assert!((v - 1.0).abs() < 1e-9, "{v}");
            }
        }
    }
}
