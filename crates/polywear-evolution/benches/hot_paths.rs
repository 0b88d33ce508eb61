//! Per-time-step costs of the evolution crate (the dynamics calls these 8× per step) and the
//! per-iteration costs (update, spectrum).

use criterion::{criterion_group, criterion_main, Criterion};
use polywear_evolution::*;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let circ = DEFAULT_CIRCUMFERENCE_M;
    let wheel = InitialWheel::paper_figure5()
        .build(circ, DEFAULT_GRID_POINTS, &mut |_| Err("none".into()))
        .unwrap();
    let ds = 19.44 * 1e-4; // 70 km/h, Δt = 1e-4 s
    c.bench_function("radius_deviation_m x8 (one time step)", |b| {
        let mut s = 0.123;
        b.iter(|| {
            let mut acc = 0.0;
            for k in 0..8 {
                acc += wheel.radius_deviation_m(black_box(s + k as f64 * 0.4));
            }
            s = (s + ds) % circ;
            acc
        })
    });
    c.bench_function("WearAccumulator::add x8 (one time step)", |b| {
        let mut accs: Vec<WearAccumulator> = (0..8)
            .map(|_| WearAccumulator::for_polygon(&wheel))
            .collect();
        let mut s = 0.123;
        b.iter(|| {
            for a in accs.iter_mut() {
                a.add(black_box(s), black_box(ds), black_box(3e-11));
            }
            s = (s + ds) % circ;
        })
    });
    c.bench_function("apply_update (one wheel, 4096 bins)", |b| {
        let mut acc = WearAccumulator::for_polygon(&wheel);
        for k in 0..20_000 {
            acc.add((k as f64 * ds) % circ, ds, 1e-11 * (1.0 + (k as f64).sin()));
        }
        let params = EvolutionParams::default();
        let mut scratch = Vec::new();
        b.iter(|| {
            let mut p = wheel.clone();
            apply_update(&mut p, &acc, 1e4, &params, &mut scratch).unwrap()
        })
    });
    // a 10-revolution pass (the default) at 70 km/h, Δt = 5e-5 s, and its round-wheel twin
    let pass = |phase: f64| {
        let mut acc = WearAccumulator::for_polygon(&wheel);
        let ds = 19.44 * 5e-5;
        let steps = (10.0 * circ / ds) as usize;
        for k in 0..steps {
            let s = (k as f64 * ds) % circ;
            acc.add(s, ds, 1e-11 * (1.0 + 0.3 * (k as f64 * 0.01 + phase).sin()));
        }
        acc
    };
    let (w, w0) = (pass(0.0), pass(1.0));
    c.bench_function(
        "apply_update_paired (one wheel, 10 revolutions, split)",
        |b| {
            let params = EvolutionParams::default();
            let mut scratch = Vec::new();
            b.iter(|| {
                let mut p = wheel.clone();
                apply_update_paired(&mut p, &w, Some(&w0), 5e4, &params, &mut scratch).unwrap()
            })
        },
    );
    c.bench_function("spectrum (4096 points, 40 orders, planned)", |b| {
        let mut an = HarmonicAnalyser::new(DEFAULT_GRID_POINTS);
        b.iter(|| an.analyse(black_box(&wheel), 40).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
