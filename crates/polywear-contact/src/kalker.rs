//! Kalker's creepage coefficients C11, C22, C23 (and C33) of the linear theory of rolling
//! contact for an elliptic patch of semi-axes `a` (rolling direction) and `b`.
//!
//! Table E.3 of Kalker, *Three-dimensional elastic bodies in rolling contact* (Kluwer 1990),
//! as stored in CONTACT `m_hertz.f90: linrol` (parameters.md §6.1), interpolated exactly as
//! CONTACT does: `g = min(a/b, b/a)`; for `g ≥ 0.101` linearly in `g` between the two rows
//! bracketing it (row index `floor(10 g − 0.005)`), then in ν by the parabola through the three
//! values of `1/C` at ν = 0, ¼, ½; for `g < 0.101` Kalker's asymptotes. C23(g = 0.8, ν = ¼) is
//! 1.25 (the 1.15 of `usetab_table.f90` is a typo).
//!
//! C33 (spin moment) is not in CONTACT's table; the values used are Kalker's C33 column as
//! recalled in parameters.md §6.1 (tag \[C\], unverified against Kalker 1990), interpolated the
//! same way; below g = 0.1 C33 is held at the g = 0.1 row (no asymptote is implemented).
//! Linear theory: `Fx = −G c² C11 ξ`, `Fy = −G c² (C22 η + c C23 φ)`,
//! `Mz = G c³ C23 η − G c⁴ C33 φ`, `c = √(ab)`.

use std::f64::consts::PI;

/// The four linear creepage coefficients.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct KalkerCoefficients {
    /// C11 (longitudinal creepage → longitudinal force).
    pub c11: f64,
    /// C22 (lateral creepage → lateral force).
    pub c22: f64,
    /// C23 (spin → lateral force, and lateral creepage → moment).
    pub c23: f64,
    /// C33 (spin → moment). See the module notes on its provenance.
    pub c33: f64,
}

// [case][row][coef][nu]: case 0 a ≤ b (g = a/b), case 1 a > b (g = b/a); rows g = 0.1 … 1.0;
// coef C11, C22, C23; nu = 0, 0.25, 0.5.
// 3.14 is a table entry (C22), not π.
#[allow(clippy::approx_constant)]
const TABLE: [[[[f64; 3]; 3]; 10]; 2] = [
    [
        [
            [2.51, 3.31, 4.85],
            [2.51, 2.52, 2.53],
            [0.334, 0.473, 0.731],
        ],
        [
            [2.59, 3.37, 4.81],
            [2.59, 2.63, 2.66],
            [0.483, 0.603, 0.809],
        ],
        [
            [2.68, 3.44, 4.80],
            [2.68, 2.75, 2.81],
            [0.607, 0.715, 0.889],
        ],
        [
            [2.78, 3.53, 4.82],
            [2.78, 2.88, 2.98],
            [0.720, 0.823, 0.977],
        ],
        [[2.88, 3.62, 4.83], [2.88, 3.01, 3.14], [0.827, 0.929, 1.07]],
        [[2.98, 3.72, 4.91], [2.98, 3.14, 3.31], [0.930, 1.03, 1.18]],
        [[3.09, 3.81, 4.97], [3.09, 3.28, 3.48], [1.03, 1.14, 1.29]],
        [[3.19, 3.91, 5.05], [3.19, 3.41, 3.65], [1.13, 1.25, 1.40]],
        [[3.29, 4.01, 5.12], [3.29, 3.54, 3.82], [1.23, 1.36, 1.51]],
        [[3.40, 4.12, 5.20], [3.40, 3.67, 3.98], [1.33, 1.47, 1.63]],
    ],
    [
        [[10.7, 11.7, 12.9], [10.7, 12.8, 16.0], [12.2, 14.6, 18.0]],
        [[6.96, 7.78, 8.82], [6.96, 8.14, 9.79], [5.72, 6.63, 7.89]],
        [[5.57, 6.34, 7.34], [5.57, 6.40, 7.51], [3.79, 4.32, 5.01]],
        [[4.84, 5.57, 6.57], [4.84, 5.48, 6.31], [2.88, 3.24, 3.70]],
        [[4.37, 5.10, 6.11], [4.37, 4.90, 5.56], [2.35, 2.62, 2.96]],
        [[4.06, 4.78, 5.80], [4.06, 4.50, 5.04], [2.01, 2.23, 2.50]],
        [[3.82, 4.54, 5.58], [3.82, 4.21, 4.67], [1.76, 1.95, 2.18]],
        [[3.65, 4.36, 5.42], [3.65, 3.99, 4.39], [1.58, 1.75, 1.94]],
        [[3.51, 4.22, 5.30], [3.51, 3.81, 4.16], [1.44, 1.59, 1.77]],
        [[3.40, 4.12, 5.20], [3.40, 3.67, 3.98], [1.33, 1.47, 1.63]],
    ],
];

// C33 [case][row][nu] (parameters.md §6.1, recalled Kalker column, tag [C]).
const TABLE_C33: [[[f64; 3]; 10]; 2] = [
    [
        [6.42, 8.28, 11.7],
        [3.46, 4.27, 5.66],
        [2.49, 2.96, 3.72],
        [2.02, 2.32, 2.77],
        [1.74, 1.93, 2.22],
        [1.56, 1.68, 1.86],
        [1.43, 1.50, 1.60],
        [1.34, 1.37, 1.42],
        [1.27, 1.27, 1.27],
        [1.21, 1.19, 1.16],
    ],
    [
        [0.795, 0.526, 0.228],
        [0.828, 0.601, 0.341],
        [0.868, 0.674, 0.446],
        [0.912, 0.747, 0.549],
        [0.958, 0.819, 0.650],
        [1.01, 0.892, 0.751],
        [1.05, 0.965, 0.852],
        [1.10, 1.04, 0.954],
        [1.16, 1.11, 1.06],
        [1.21, 1.19, 1.16],
    ],
];

/// Parabola through 1/C at ν = 0, ¼, ½ (CONTACT `linrol`).
fn nu_interp(nu: f64, c: [f64; 3]) -> f64 {
    let inv = (nu - 0.25) * (nu - 0.5) * 8.0 / c[0] - (nu - 0.5) * nu * 16.0 / c[1]
        + nu * (nu - 0.25) * 8.0 / c[2];
    1.0 / inv
}

/// Row index and weight of the linear interpolation in g (g ≥ 0.101 assumed).
fn row_weight(g: f64) -> (usize, f64) {
    // CONTACT: irow = int(10 g − 0.005) (1-based: row irow = g of irow/10), fac = 10 g − irow.
    let irow = ((10.0 * g - 0.005).floor() as usize).clamp(1, 9);
    (irow - 1, 10.0 * g - irow as f64)
}

/// Kalker's coefficients for Poisson ratio `nu` and axis ratio `a_over_b` (a along the
/// rolling direction). For `nu` outside [0, 0.5] or a non-positive ratio the result is
/// not meaningful (callers validate).
pub fn kalker_coefficients(nu: f64, a_over_b: f64) -> KalkerCoefficients {
    let (case, g) = if a_over_b <= 1.0 {
        (0usize, a_over_b)
    } else {
        (1usize, 1.0 / a_over_b)
    };
    let c33_row = |row: usize, fac: f64| -> f64 {
        let mut c = [0.0; 3];
        for (inu, ci) in c.iter_mut().enumerate() {
            let lo = TABLE_C33[case][row][inu];
            let hi = TABLE_C33[case][(row + 1).min(9)][inu];
            *ci = fac * hi + (1.0 - fac) * lo;
        }
        nu_interp(nu, c)
    };
    if g < 0.101 {
        let c33 = c33_row(0, 0.0);
        if case == 0 {
            // a ≪ b asymptotes (Kalker; CONTACT linrol)
            KalkerCoefficients {
                c11: PI * PI / 4.0 / (1.0 - nu),
                c22: PI * PI / 4.0,
                c23: PI * g.sqrt() / 3.0 / (1.0 - nu) * (1.0 + nu * ((16.0 / g).ln() - 5.0)),
                c33,
            }
        } else {
            let al = (16.0 / (g * g)).ln();
            let l4 = 4.0_f64.ln();
            KalkerCoefficients {
                c11: 2.0 * PI / (al - 2.0 * nu) / g * (1.0 + (3.0 - l4) / (al - 2.0 * nu)),
                c22: 2.0 * PI / g * (1.0 + (1.0 - nu) * (3.0 - l4) / ((1.0 - nu) * al + 2.0 * nu))
                    / ((1.0 - nu) * al + 2.0 * nu),
                c23: 2.0 * PI / 3.0 / g.powf(1.5) / ((1.0 - nu) * al - 2.0 + 4.0 * nu),
                c33,
            }
        }
    } else {
        let (row, fac) = row_weight(g);
        let mut out = [0.0; 3];
        for (icoef, o) in out.iter_mut().enumerate() {
            let mut c = [0.0; 3];
            for (inu, ci) in c.iter_mut().enumerate() {
                *ci = fac * TABLE[case][row + 1][icoef][inu]
                    + (1.0 - fac) * TABLE[case][row][icoef][inu];
            }
            *o = nu_interp(nu, c);
        }
        KalkerCoefficients {
            c11: out[0],
            c22: out[1],
            c23: out[2],
            c33: c33_row(row, fac),
        }
    }
}

/// Linear-theory forces `(Fx, Fy, Mz)` (N, N, N·m) for semi-axes `a`, `b` (m), shear modulus
/// `G` (Pa), Poisson ratio and creepages `(ξ, η, φ [1/m])`, Kalker's sign convention.
pub fn linear_forces(
    a_m: f64,
    b_m: f64,
    shear_modulus_pa: f64,
    poisson_ratio: f64,
    creepage: [f64; 3],
) -> [f64; 3] {
    let k = kalker_coefficients(poisson_ratio, a_m / b_m);
    let c = (a_m * b_m).sqrt();
    let g = shear_modulus_pa;
    let [xi, eta, phi] = creepage;
    [
        -g * c * c * k.c11 * xi,
        -g * c * c * (k.c22 * eta + c * k.c23 * phi),
        g * c.powi(3) * k.c23 * eta - g * c.powi(4) * k.c33 * phi,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table nodes at ν = 0, ¼, ½ are returned exactly (the parabola passes through them).
    #[test]
    fn table_nodes_are_reproduced() {
        let k = kalker_coefficients(0.25, 0.8);
        assert!((k.c23 - 1.25).abs() < 1e-12, "typo cell: {}", k.c23);
        let k = kalker_coefficients(0.0, 0.5);
        assert!((k.c11 - 2.88).abs() < 1e-12);
        let k = kalker_coefficients(0.5, 5.0);
        assert!((k.c22 - 9.79).abs() < 1e-12);
    }
}
