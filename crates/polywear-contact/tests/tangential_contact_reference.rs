//! FASTSIM and FaStrip against CONTACT's own FASTSIM and modified FaStrip at the same
//! settings (Hertz patch prescribed by a, b; 60 x 60 elements inside the ellipse;
//! G = 82 GPa, ν = 0.28), and the deviation from CONTACT's exact theory
//! (`tests/tangential_data/`, see its README).

use polywear_contact::fastrip::Fastrip;
use polywear_contact::fastsim::Fastsim;
use polywear_contact::patch::{StripPatch, TangentialInput, TangentialOptions, TractionBound};

const G: f64 = 8.2e10;
const NU: f64 = 0.28;

struct Row {
    id: String,
    a: f64,
    b: f64,
    n: f64,
    mu: f64,
    cr: [f64; 3],
    method: String,
    f: [f64; 3],
    adh: f64,
}

fn read(name: &str) -> Vec<Row> {
    let path = format!(
        "{}/tests/tangential_data/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("reference file");
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let p = |i: usize| c[i].trim().parse::<f64>().unwrap();
            Row {
                id: c[0].to_string(),
                a: p(1),
                b: p(2),
                n: p(3),
                mu: p(4),
                cr: [p(5), p(6), p(7)],
                method: c[8].to_string(),
                f: [p(9), p(10), p(11)],
                adh: p(12),
            }
        })
        .collect()
}

/// Our result for one row with the method's CONTACT settings; returns (F, adhesion).
fn ours(r: &Row, method: &str, compat: bool) -> ([f64; 3], f64) {
    let m = 60;
    let patch = StripPatch::hertz(r.a, r.b, r.n, m);
    let input = TangentialInput {
        creepage: r.cr,
        friction: r.mu,
        shear_modulus_pa: G,
        poisson_ratio: NU,
    };
    let blend = !method.ends_with("noblend");
    let res = if method.starts_with("fastsim") {
        let mut o = if compat {
            TangentialOptions::contact_compatible(m, TractionBound::Parabolic)
        } else {
            TangentialOptions {
                elements_along_x: m,
                ..TangentialOptions::default()
            }
        };
        o.blending = blend;
        Fastsim::new(o).solve(&patch, &input).unwrap()
    } else {
        let mut o = if compat {
            TangentialOptions::contact_compatible(m, TractionBound::Pressure)
        } else {
            TangentialOptions {
                elements_along_x: m,
                ..TangentialOptions::default()
            }
        };
        o.blending = blend;
        Fastrip::new(o).solve(&patch, &input).unwrap()
    };
    ([res.fx_n, res.fy_n, res.mz_nm], res.adhesion_fraction)
}

/// Largest deviation over a file, in units of μN (forces) and μN·a (moment): from CONTACT's
/// `method` column (force, moment) and from CONTACT's exact theory (force). Panics when the
/// file has no row of `method` (a renamed column must not pass as "no deviation").
fn compare(file: &str, method: &str, compat: bool, print: bool) -> (f64, f64, f64) {
    let rows = read(file);
    let (mut df, mut dm, mut dex) = (0.0_f64, 0.0_f64, 0.0_f64);
    let n_rows = rows.iter().filter(|r| r.method == method).count();
    assert!(n_rows > 0, "{file}: no row of method {method}");
    for r in rows.iter().filter(|r| r.method == method) {
        let (f, adh) = ours(r, method, compat);
        let s = r.mu * r.n;
        let d = ((f[0] - r.f[0]).powi(2) + (f[1] - r.f[1]).powi(2)).sqrt() / s;
        let dmz = (f[2] - r.f[2]).abs() / (s * r.a);
        let ex = rows
            .iter()
            .find(|e| e.id == r.id && e.method == "contact_exact")
            .unwrap();
        let dx = ((f[0] - ex.f[0]).powi(2) + (f[1] - ex.f[1]).powi(2)).sqrt() / s;
        if print {
            println!(
                "{file} {method} {} compat={compat}: ours F=({:.5},{:.5})μN Mz={:.4e} adh={:.4} | \
                 CONTACT ({:.5},{:.5}) Mz={:.4e} adh={:.4} | exact ({:.5},{:.5}) | dF={d:.2e} dMz={dmz:.2e} dExact={dx:.3e}",
                r.id, f[0] / s, f[1] / s, f[2], adh, r.f[0] / s, r.f[1] / s, r.f[2], r.adh, ex.f[0] / s, ex.f[1] / s
            );
        }
        df = df.max(d);
        dm = dm.max(dmz);
        dex = dex.max(dx);
    }
    (df, dm, dex)
}

const FILES: [&str; 2] = [
    "creep_longitudinal_circular.csv",
    "creep_lateral_spin_ellipse_a_over_b_0_5.csv",
];

/// CONTACT-compatible discretisation against CONTACT's `fastsim`, `fastsim_noblend`,
/// `fastrip`, `fastrip_noblend` columns. The brief's tolerance is 2 % of μN; since the
/// discretisation is CONTACT's own, the expected agreement is round-off of the printed
/// 8 digits, so we require 1e-4 μN for the forces and 1e-4 μN·a for the spin moment (a real
/// discrepancy in any step would show as > 1e-3; measured ≤ 2.6e-8 and ≤ 3.7e-8).
#[test]
fn contact_creep_curves_same_settings() {
    for file in FILES {
        for method in ["fastsim", "fastsim_noblend", "fastrip", "fastrip_noblend"] {
            let (df, dm, dex) = compare(file, method, true, true);
            println!("SUMMARY {file} {method}: max dF/μN = {df:.3e}, max dMz/(μN a) = {dm:.3e}, max dev from exact = {dex:.3e}");
            assert!(df < 1e-4, "{file} {method}: {df}");
            assert!(dm < 1e-4, "{file} {method}: moment {dm}");
        }
    }
}

/// Our default (refined) discretisation against CONTACT's same methods: it is a different
/// discretisation of the same theory, so the brief's 2 % of μN applies, to the forces and to
/// the spin moment in μN·a (measured ≤ 1.03 % and ≤ 0.68 %). Against CONTACT's exact theory
/// the simplified theories deviate by themselves: CONTACT's own FASTSIM and FaStrip columns
/// by up to 4.5 % of μN on these cases, ours by up to 4.7 %; held to 6 % (the theory's own
/// error plus our discretisation's 1 %, rounded up): a guard against gross errors only.
#[test]
fn refined_creep_curves_within_two_percent_of_contact() {
    for file in FILES {
        for method in ["fastsim", "fastrip"] {
            let (df, dm, dex) = compare(file, method, false, true);
            println!("SUMMARY-REFINED {file} {method}: max dF/μN = {df:.3e}, max dMz/(μN a) = {dm:.3e}, max dev from exact = {dex:.3e}");
            assert!(df < 0.02, "{file} {method}: {df}");
            assert!(dm < 0.02, "{file} {method}: moment {dm}");
            assert!(dex < 0.06, "{file} {method}: from the exact theory {dex}");
        }
    }
}
