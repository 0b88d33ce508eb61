//! Wear that repeats every revolution against wear that scatters from one revolution to the
//! next (DESIGN.md §3, "scaling a short pass").
//!
//! Eq. 10 scales the wear of a short pass (a few revolutions) by `k = mileage / simulated
//! distance`, ≈ 5·10⁴ for 2000 km from 39 m. That is right for the part of the wear that is
//! locked to the wheel's rotation (its out-of-roundness, a flat): it recurs on every one of the
//! `M = k·R` revolutions of the mileage. It is wrong for the part driven by the track (flange
//! contacts on the alignment, sleeper passing at a circumference that is not a multiple of the
//! spacing): in service that part meets the wheel at an independent phase on every revolution,
//! so its sum over M revolutions grows like √M, not M. Scaling it by k inflates it by √k
//! (≈ 220) and makes a round wheel on a rough track grow low orders by tens of dB in a few
//! iterations.
//!
//! The split, per harmonic order n ≥ 1 of the wear depth per revolution:
//! - `c̄_n` the mean over the pass (total / revolutions), `s²_n` the sample variance of the
//!   complete revolutions' coefficients, `SE²_n = s²_n / R` the variance of the mean;
//! - coherent gain `g_n = max(0, 1 − T²·SE²_n / |c̄_n|²)` (positive-part James–Stein
//!   shrinkage with threshold T standard errors: a pure-noise order leaks on average
//!   `(1−T²)e^{−T²} + T⁴E₁(T²)` of its energy, 2.1·10⁻⁵ for T = 3);
//! - coherent part `g_n·c̄_n`, scaled by k; random part `(1 − g_n)·c̄_n`, scaled by `√k`
//!   (its sum over the mileage's revolutions); order 0 (the mean radius loss) is coherent.
//!
//! With T = 0 every order is coherent (and without the paired reference of
//! [`crate::apply_update_paired`] the update is the seed's Eq. 10 as written).
//!
//! ```
//! use polywear_evolution::RevolutionSamples;
//! let n = 64;
//! let mut st = RevolutionSamples::new(n);
//! // the same revolution three times: no scatter, every order coherent
//! let rev: Vec<f64> = (0..n).map(|i| 1e-9 * (1.0 + (i as f64 * 0.3).cos())).collect();
//! for _ in 0..3 {
//!     st.push_revolution(&rev);
//! }
//! assert_eq!(st.revolutions(), 3);
//! assert_eq!(st.block_revolutions(), 1);
//! let total: Vec<f64> = rev.iter().map(|v| 3.0 * v).collect();
//! let split = st.split(&total, 3.0, 3.0).unwrap();
//! assert!(split.coherent_m.iter().zip(&total).all(|(a, b)| (a - b).abs() < 1e-20));
//! ```

use realfft::num_complex::Complex;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

/// Most blocks kept; when reached, neighbouring blocks are merged (block size doubles).
const MAX_BLOCKS: usize = 64;

/// The wear of one wheel per complete revolution of a pass, kept in blocks of equal numbers
/// of revolutions (one revolution per block up to 64 revolutions, then pairs are merged), so
/// that memory stays bounded for long passes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RevolutionSamples {
    n_bins: usize,
    block_revolutions: u32,
    blocks: Vec<Vec<f64>>,
    pending: Vec<f64>,
    pending_revolutions: u32,
}

/// The wear of a pass split into its coherent and random parts (same grid as the input).
#[derive(Clone, Debug, PartialEq)]
pub struct CoherenceSplit {
    /// Coherent part: the mean and the orders that recur every revolution, m (scaled by k).
    pub coherent_m: Vec<f64>,
    /// Random part: the revolution-to-revolution scatter, zero mean, m (scaled by √k).
    pub random_m: Vec<f64>,
    /// Revolutions whose scatter was measured.
    pub revolutions: u32,
}

impl CoherenceSplit {
    /// rms of the zero-mean coherent part / rms of the zero-mean total (1 = all coherent;
    /// 1 for a uniform total).
    pub fn coherent_fraction(&self) -> f64 {
        let total: Vec<f64> = self
            .coherent_m
            .iter()
            .zip(&self.random_m)
            .map(|(c, r)| c + r)
            .collect();
        let rt = zero_mean_rms(&total);
        if rt > 0.0 {
            zero_mean_rms(&self.coherent_m) / rt
        } else {
            1.0
        }
    }
}

/// rms of `v` about its mean.
pub(crate) fn zero_mean_rms(v: &[f64]) -> f64 {
    let n = v.len().max(1) as f64;
    let mu = v.iter().sum::<f64>() / n;
    (v.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / n).sqrt()
}

impl RevolutionSamples {
    /// No samples yet, for revolutions of `n_bins` bins.
    pub fn new(n_bins: usize) -> Self {
        RevolutionSamples {
            n_bins,
            block_revolutions: 1,
            blocks: Vec::new(),
            pending: vec![0.0; n_bins],
            pending_revolutions: 0,
        }
    }

    /// Complete revolutions in the blocks.
    pub fn revolutions(&self) -> u32 {
        self.blocks.len() as u32 * self.block_revolutions
    }

    /// Bins per revolution.
    pub fn n_bins(&self) -> usize {
        self.n_bins
    }

    /// Revolutions per block.
    pub fn block_revolutions(&self) -> u32 {
        self.block_revolutions
    }

    /// The blocks: summed wear depth of `block_revolutions` consecutive revolutions, m.
    pub fn blocks(&self) -> &[Vec<f64>] {
        &self.blocks
    }

    /// Add the wear depth of one complete revolution (`n_bins` values, m). Allocates one
    /// block per `block_revolutions` revolutions.
    pub fn push_revolution(&mut self, depth_m: &[f64]) {
        if depth_m.len() != self.n_bins || self.n_bins == 0 {
            return;
        }
        if self.pending.len() != self.n_bins {
            self.pending = vec![0.0; self.n_bins];
        }
        self.block_revolutions = self.block_revolutions.max(1);
        self.pending
            .iter_mut()
            .zip(depth_m)
            .for_each(|(p, d)| *p += d);
        self.pending_revolutions += 1;
        if self.pending_revolutions == self.block_revolutions {
            self.blocks
                .push(std::mem::replace(&mut self.pending, vec![0.0; self.n_bins]));
            self.pending_revolutions = 0;
            if self.blocks.len() == MAX_BLOCKS {
                let old = std::mem::take(&mut self.blocks);
                for pair in old.chunks(2) {
                    let mut b = pair[0].clone();
                    b.iter_mut().zip(&pair[1]).for_each(|(x, y)| *x += y);
                    self.blocks.push(b);
                }
                self.block_revolutions *= 2;
            }
        }
    }

    /// Block-wise difference `self − other` (the polygon-locked wear of a paired pass), when
    /// both have the same structure; otherwise `None`.
    pub fn difference(&self, other: &RevolutionSamples) -> Option<RevolutionSamples> {
        if self.n_bins != other.n_bins
            || self.block_revolutions != other.block_revolutions
            || self.blocks.len() != other.blocks.len()
        {
            return None;
        }
        let blocks = self
            .blocks
            .iter()
            .zip(&other.blocks)
            .map(|(a, b)| a.iter().zip(b).map(|(x, y)| x - y).collect())
            .collect();
        Some(RevolutionSamples {
            n_bins: self.n_bins,
            block_revolutions: self.block_revolutions,
            blocks,
            pending: vec![0.0; self.n_bins],
            pending_revolutions: 0,
        })
    }

    /// Split the pass total `total_m` (the accumulated depth over `revolutions` revolutions,
    /// which may include an incomplete last one) with threshold `threshold` standard errors
    /// (module docs). `None` when fewer than two blocks were measured (no scatter can be
    /// estimated) or the grid differs.
    pub fn split(
        &self,
        total_m: &[f64],
        revolutions: f64,
        threshold: f64,
    ) -> Option<CoherenceSplit> {
        let n = self.n_bins;
        let nb = self.blocks.len();
        if nb < 2 || total_m.len() != n || n == 0 || revolutions.is_nan() || revolutions <= 0.0 {
            return None;
        }
        let br = self.block_revolutions as f64;
        let block_spectra: Vec<Vec<Complex<f64>>> =
            self.blocks.iter().map(|b| forward(b)).collect();
        let mut spec = forward(total_m);
        let mut rand = vec![Complex::new(0.0, 0.0); spec.len()];
        let t2 = threshold * threshold;
        let debug = std::env::var_os("POLYWEAR_DEBUG_COHERENCE").is_some();
        for k in 1..spec.len() {
            // mean coefficient per revolution from the total; scatter of the block means
            let mean = spec[k] / revolutions;
            let mb = block_spectra.iter().map(|s| s[k]).sum::<Complex<f64>>() / (nb as f64 * br);
            let var = block_spectra
                .iter()
                .map(|s| (s[k] / br - mb).norm_sqr())
                .sum::<f64>()
                / (nb as f64 - 1.0);
            let se2 = var / nb as f64;
            let m2 = mean.norm_sqr();
            let g = if t2 == 0.0 {
                1.0
            } else if m2 > 0.0 {
                (1.0 - t2 * se2 / m2).max(0.0)
            } else {
                0.0
            };
            if debug && k <= 40 {
                eprintln!(
                    "order {k}: |mean| {:.3e} SE {:.3e} ratio {:.2} g {g:.3}",
                    m2.sqrt(),
                    se2.sqrt(),
                    (m2 / se2).sqrt()
                );
            }
            rand[k] = spec[k] * (1.0 - g);
            spec[k] *= g;
        }
        Some(CoherenceSplit {
            coherent_m: inverse(&mut spec, n),
            random_m: inverse(&mut rand, n),
            revolutions: self.revolutions(),
        })
    }
}

fn forward(x: &[f64]) -> Vec<Complex<f64>> {
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(x.len());
    let mut input = x.to_vec();
    let mut out = fft.make_output_vec();
    // lengths match by construction
    let _ = fft.process(&mut input, &mut out);
    out
}

fn inverse(spec: &mut [Complex<f64>], n: usize) -> Vec<f64> {
    let ifft = RealFftPlanner::<f64>::new().plan_fft_inverse(n);
    // a real signal's DC (and Nyquist for even n) coefficients are real
    spec[0].im = 0.0;
    if n % 2 == 0 {
        let l = spec.len() - 1;
        spec[l].im = 0.0;
    }
    let mut out = ifft.make_output_vec();
    let _ = ifft.process(spec, &mut out);
    out.iter_mut().for_each(|v| *v /= n as f64);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn splitmix(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A coherent order-20 wear plus an order-2 component of the same amplitude at a random
    /// phase every revolution (track-driven). The order-20 part has no scatter, so it is kept
    /// exactly (gain 1: round-off only, 1e-12 relative); the order-2 part is pure noise and
    /// must be mostly moved to the random part: its mean over R = 10 revolutions is
    /// ~ amplitude/√10 and the shrinkage with T = 3 keeps of it a fraction that is zero unless
    /// |mean| > 3 SE (probability e⁻⁹ for an exactly known variance); we demand < 5 % of the
    /// mean's amplitude in the coherent part. Parts add up to the total to 1e-12.
    #[test]
    fn coherent_order_kept_random_order_moved() {
        let n = 512;
        let revs = 10;
        let a = 1e-9;
        let mut st = RevolutionSamples::new(n);
        let mut total = vec![0.0; n];
        let mut rng = 7u64;
        for _ in 0..revs {
            let ph = 2.0 * PI * splitmix(&mut rng);
            let rev: Vec<f64> = (0..n)
                .map(|i| {
                    let th = 2.0 * PI * i as f64 / n as f64;
                    5e-9 + a * (20.0 * th).cos() + a * (2.0 * th + ph).cos()
                })
                .collect();
            st.push_revolution(&rev);
            total.iter_mut().zip(&rev).for_each(|(t, v)| *t += v);
        }
        let sp = st.split(&total, revs as f64, 3.0).unwrap();
        let amp = |x: &[f64], order: usize| {
            let s = forward(x);
            2.0 * s[order].norm() / n as f64
        };
        let a20 = amp(&sp.coherent_m, 20);
        assert!((a20 / (revs as f64 * a) - 1.0).abs() < 1e-12, "{a20}");
        let a2_total = amp(&total, 2);
        let a2_coh = amp(&sp.coherent_m, 2);
        assert!(a2_coh < 0.05 * a2_total, "{a2_coh} of {a2_total}");
        for ((c, r), t) in sp.coherent_m.iter().zip(&sp.random_m).zip(&total) {
            assert!((c + r - t).abs() < 1e-12 * 5e-8);
        }
        // the mean stays coherent: 5e-9 per revolution
        let mean = sp.coherent_m.iter().sum::<f64>() / n as f64;
        assert!((mean / (revs as f64 * 5e-9) - 1.0).abs() < 1e-12);
    }

    /// Threshold 0 keeps everything coherent (the seed's Eq. 10 as written), bit for bit up to
    /// the FFT round trip (1e-12 relative).
    #[test]
    fn threshold_zero_is_eq10() {
        let n = 256;
        let mut st = RevolutionSamples::new(n);
        let mut total = vec![0.0; n];
        let mut rng = 3u64;
        for _ in 0..4 {
            let rev: Vec<f64> = (0..n).map(|_| 1e-9 * splitmix(&mut rng)).collect();
            st.push_revolution(&rev);
            total.iter_mut().zip(&rev).for_each(|(t, v)| *t += v);
        }
        let sp = st.split(&total, 4.0, 0.0).unwrap();
        for ((c, r), t) in sp.coherent_m.iter().zip(&sp.random_m).zip(&total) {
            assert!((c - t).abs() < 1e-12 * 4e-9);
            assert!(r.abs() < 1e-12 * 4e-9);
        }
        assert!((sp.coherent_fraction() - 1.0).abs() < 1e-9);
    }

    /// Pure noise (independent uniform depth per bin and revolution, R = 20): the coherent
    /// part keeps a small share of the zero-mean energy. For an exactly known variance the
    /// expected leaked energy is 2.1e-5 (module docs); with the variance estimated from 20
    /// revolutions the ratio |mean|²/SE² is F-distributed with heavier tails, so we demand a
    /// coherent rms fraction below 5 % (energy 2.5e-3), which a pass-through (fraction 1) or
    /// a sign error fails by far.
    #[test]
    fn pure_noise_is_mostly_random() {
        let n = 1024;
        let revs = 20;
        let mut st = RevolutionSamples::new(n);
        let mut total = vec![0.0; n];
        let mut rng = 11u64;
        for _ in 0..revs {
            let rev: Vec<f64> = (0..n).map(|_| 1e-9 * splitmix(&mut rng)).collect();
            st.push_revolution(&rev);
            total.iter_mut().zip(&rev).for_each(|(t, v)| *t += v);
        }
        let sp = st.split(&total, revs as f64, 3.0).unwrap();
        assert!(sp.coherent_fraction() < 0.05, "{}", sp.coherent_fraction());
        assert_eq!(sp.revolutions, 20);
    }

    /// 130 revolutions: blocks merge at 64 (→ 32 blocks of 2), again at 64 blocks of 2 (→ 32
    /// of 4); 128 revolutions are in blocks and the sum of the blocks is the sum of those
    /// revolutions (exact: integers).
    #[test]
    fn blocks_merge_and_keep_the_sum() {
        let mut st = RevolutionSamples::new(4);
        for r in 0..130 {
            st.push_revolution(&[r as f64; 4]);
        }
        assert_eq!(st.block_revolutions(), 4);
        assert_eq!(st.blocks().len(), 32);
        assert_eq!(st.revolutions(), 128);
        let sum: f64 = st.blocks().iter().map(|b| b[0]).sum();
        assert_eq!(sum, (0..128).sum::<i32>() as f64);
        let d = st.difference(&st).unwrap();
        assert!(d.blocks().iter().all(|b| b.iter().all(|v| *v == 0.0)));
    }

    /// One revolution gives no scatter estimate.
    #[test]
    fn one_revolution_is_not_enough() {
        let mut st = RevolutionSamples::new(16);
        st.push_revolution(&[1.0; 16]);
        assert!(st.split(&[1.0; 16], 1.0, 3.0).is_none());
    }
}
