//! Patch evaluations per second, single thread: Hertz + FASTSIM at the dynamics grid, FaStrip
//! on a 30-strip patch, and the wear evaluation. Run with
//! `cargo bench -p polywear-contact --bench contact`.

use criterion::{criterion_group, Criterion};
use polywear_contact::fastrip::Fastrip;
use polywear_contact::fastsim::Fastsim;
use polywear_contact::hertz::{curvatures_from_radii, CombinedMaterial, HertzPatch};
use polywear_contact::patch::{StripPatch, TangentialInput, TangentialOptions, TractionBound};
use polywear_contact::wear::{patch_wear, WearLaw, STEEL_DENSITY_KG_M3};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mat = CombinedMaterial::identical(2.06e11, 0.28).unwrap();
    // heavy-haul tread contact: R = 0.625 m wheel, conical tread, 300 mm rail crown, 125 kN
    let (ac, bc) = curvatures_from_radii(0.625, f64::INFINITY, 0.3);
    let input = TangentialInput {
        creepage: [1.5e-3, 1.0e-3, 0.1],
        friction: 0.4,
        shear_modulus_pa: mat.shear_modulus_pa,
        poisson_ratio: mat.poisson_ratio,
    };
    for n in [20usize, 30] {
        let mut patch = StripPatch::default();
        let mut fs = Fastsim::new(TangentialOptions {
            elements_along_x: n,
            bound: TractionBound::Parabolic,
            ..TangentialOptions::default()
        });
        c.bench_function(&format!("hertz+fastsim {n}x{n}"), |b| {
            b.iter(|| {
                let hz =
                    HertzPatch::from_curvatures(ac, bc, black_box(1.25e5), mat.contact_modulus_pa)
                        .unwrap();
                patch.set_hertz(hz.a_m, hz.b_m, hz.normal_force_n, n);
                black_box(fs.solve(&patch, black_box(&input)).unwrap())
            })
        });
        c.bench_function(&format!("hertz+fastsim+usfd {n}x{n}"), |b| {
            b.iter(|| {
                let hz =
                    HertzPatch::from_curvatures(ac, bc, black_box(1.25e5), mat.contact_modulus_pa)
                        .unwrap();
                patch.set_hertz(hz.a_m, hz.b_m, hz.normal_force_n, n);
                let r = fs.solve(&patch, black_box(&input)).unwrap();
                let w = patch_wear(
                    fs.fields(),
                    input.creepage,
                    &WearLaw::default(),
                    STEEL_DENSITY_KG_M3,
                    None,
                );
                black_box((r, w))
            })
        });
    }
    let hz = HertzPatch::from_curvatures(ac, bc, 1.25e5, mat.contact_modulus_pa).unwrap();
    let patch30 = StripPatch::hertz(hz.a_m, hz.b_m, hz.normal_force_n, 30);
    let mut fr = Fastrip::new(TangentialOptions {
        elements_along_x: 30,
        ..TangentialOptions::default()
    });
    c.bench_function("fastrip 30 strips x 30", |b| {
        b.iter(|| black_box(fr.solve(black_box(&patch30), black_box(&input)).unwrap()))
    });
    let mut fs = Fastsim::new(TangentialOptions {
        elements_along_x: 30,
        ..TangentialOptions::default()
    });
    c.bench_function("fastsim only 30 strips x 30", |b| {
        b.iter(|| black_box(fs.solve(black_box(&patch30), black_box(&input)).unwrap()))
    });
    c.bench_function("hertz patch only (ratio solve)", |b| {
        b.iter(|| {
            black_box(
                HertzPatch::from_curvatures(ac, black_box(bc), 1.25e5, mat.contact_modulus_pa)
                    .unwrap(),
            )
        })
    });
}

/// Thread CPU time in seconds from `/proc/thread-self/stat` (utime + stime, 100 Hz ticks):
/// insensitive to the other processes sharing the cores (criterion's wall clock is not).
fn thread_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    let rest = &s[s.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ut: f64 = f.get(11)?.parse().ok()?;
    let st: f64 = f.get(12)?.parse().ok()?;
    Some((ut + st) / 100.0)
}

/// CPU microseconds per call of `f`, over at least 2 s of CPU time.
fn cpu_us_per_call(mut f: impl FnMut()) -> Option<f64> {
    let t0 = thread_cpu_s()?;
    let mut n = 0u64;
    loop {
        for _ in 0..1000 {
            f();
        }
        n += 1000;
        let t = thread_cpu_s()? - t0;
        if t >= 2.0 {
            return Some(t / n as f64 * 1e6);
        }
    }
}

fn cpu_report() {
    let mat = CombinedMaterial::identical(2.06e11, 0.28).unwrap();
    let (ac, bc) = curvatures_from_radii(0.625, f64::INFINITY, 0.3);
    let input = TangentialInput {
        creepage: [1.5e-3, 1.0e-3, 0.1],
        friction: 0.4,
        shear_modulus_pa: mat.shear_modulus_pa,
        poisson_ratio: mat.poisson_ratio,
    };
    for n in [20usize, 30] {
        let mut patch = StripPatch::default();
        let mut fs = Fastsim::new(TangentialOptions {
            elements_along_x: n,
            ..TangentialOptions::default()
        });
        let us = cpu_us_per_call(|| {
            let hz = HertzPatch::from_curvatures(ac, bc, black_box(1.25e5), mat.contact_modulus_pa)
                .unwrap();
            patch.set_hertz(hz.a_m, hz.b_m, hz.normal_force_n, n);
            let r = fs.solve(&patch, black_box(&input)).unwrap();
            let w = patch_wear(
                fs.fields(),
                input.creepage,
                &WearLaw::default(),
                STEEL_DENSITY_KG_M3,
                None,
            );
            black_box((r, w));
        });
        if let Some(us) = us {
            println!(
                "CPU time: hertz+fastsim+usfd {n}x{n}: {us:.2} µs/eval ({:.0} evals/s)",
                1e6 / us
            );
        }
    }
    // the dynamics' grid (20 along x, 15 strips) at a tangent-track creepage, with the wear's
    // slip-zone sub-grid off and on
    let tread = TangentialInput {
        creepage: [2e-4, 5e-4, -0.1],
        friction: 0.55,
        ..input
    };
    let hz = HertzPatch::from_curvatures(ac, bc, 1.22e5, mat.contact_modulus_pa).unwrap();
    let patch15 = StripPatch::hertz(hz.a_m, hz.b_m, hz.normal_force_n, 15);
    for m in [0usize, 4, 8] {
        let mut fs = Fastsim::new(TangentialOptions {
            elements_along_x: 20,
            wear_substeps: m,
            ..TangentialOptions::default()
        });
        if let Some(us) = cpu_us_per_call(|| {
            let r = fs.solve(black_box(&patch15), black_box(&tread)).unwrap();
            let w = patch_wear(
                fs.fields(),
                tread.creepage,
                &WearLaw::default(),
                STEEL_DENSITY_KG_M3,
                None,
            );
            black_box((r, w));
        }) {
            println!(
                "CPU time: fastsim+usfd 20 x 15 strips, tread creepage, wear sub-steps {m}: {us:.2} µs/eval"
            );
        }
    }
    // FaStrip (pressure bound, strip theory) on the same grid and creepage
    let mut fr15 = Fastrip::new(TangentialOptions {
        elements_along_x: 20,
        ..TangentialOptions::default()
    });
    if let Some(us) = cpu_us_per_call(|| {
        let r = fr15.solve(black_box(&patch15), black_box(&tread)).unwrap();
        let w = patch_wear(
            fr15.fields(),
            tread.creepage,
            &WearLaw::default(),
            STEEL_DENSITY_KG_M3,
            None,
        );
        black_box((r, w));
    }) {
        println!("CPU time: fastrip+usfd 20 x 15 strips, tread creepage: {us:.2} µs/eval");
    }
    let patch30 = StripPatch::hertz(hz.a_m, hz.b_m, hz.normal_force_n, 30);
    let mut fr = Fastrip::new(TangentialOptions {
        elements_along_x: 30,
        ..TangentialOptions::default()
    });
    if let Some(us) = cpu_us_per_call(|| {
        black_box(fr.solve(black_box(&patch30), black_box(&input)).unwrap());
    }) {
        println!(
            "CPU time: fastrip 30 strips x 30: {us:.2} µs/eval ({:.0} evals/s)",
            1e6 / us
        );
    }
    if let Some(us) = cpu_us_per_call(|| {
        black_box(
            HertzPatch::from_curvatures(ac, black_box(bc), 1.25e5, mat.contact_modulus_pa).unwrap(),
        );
    }) {
        println!("CPU time: hertz ratio solve: {us:.2} µs/eval");
    }
}

criterion_group!(benches, bench);

fn main() {
    cpu_report();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
