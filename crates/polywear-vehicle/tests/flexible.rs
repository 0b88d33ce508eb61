//! The flexible wheelset inside the vehicle model, receptances and the modal file.

use nalgebra::{Complex, DMatrix, DVector};
use polywear_common::GRAVITY_M_S2;
use polywear_vehicle::wheelset_fe::WheelsetFe;
use polywear_vehicle::{
    builtin_modes, LocomotiveParams, ModalSet, VehicleError, VehicleModel, WheelSupport,
    WheelsetParams, WheelsetPoint,
};

fn models() -> (VehicleModel, VehicleModel) {
    let lp = LocomotiveParams::default();
    let wp = WheelsetParams::default();
    let set = builtin_modes(&wp).unwrap();
    (
        VehicleModel::flexible(&lp, &wp, &set).unwrap(),
        VehicleModel::rigid(&lp, &wp).unwrap(),
    )
}

fn local_peaks(f: &[f64], h: &[f64]) -> Vec<f64> {
    (1..h.len() - 1)
        .filter(|&i| h[i] > h[i - 1] && h[i] > h[i + 1])
        .map(|i| f[i])
        .collect()
}

/// Direct harmonic response of the bare FE wheelset (free-free, 0.5 % structural loss
/// factor) to a lateral force at the left contact point: its peaks are the free-free
/// modal frequencies of the modes that move that point laterally.
#[test]
fn fe_wheelset_contact_receptance_peaks_at_modal_frequencies() {
    let ws = WheelsetParams::default();
    let fe = WheelsetFe::new(&ws).unwrap();
    let set = fe.modal_set(269.0).unwrap();
    // The lateral tread motion involves only the uy, uz, rx DOFs (axial and vertical
    // families are uncoupled from the others), so the solve is done on those.
    let keep: Vec<usize> = (0..fe.assembly.k.nrows())
        .filter(|d| [1, 2, 3].contains(&(d % 6)))
        .collect();
    let n = keep.len();
    let k = DMatrix::from_fn(n, n, |i, j| fe.assembly.k[(keep[i], keep[j])]);
    let m = DMatrix::from_fn(n, n, |i, j| fe.assembly.m[(keep[i], keep[j])]);
    let rim = fe.point_nodes[WheelsetPoint::WheelLeft.index()];
    let r0 = ws.rolling_radius_m();
    // tread lateral displacement = rim uy + r0 · rim rx (rotation × (0, 0, −r0))
    let mut g = DVector::zeros(n);
    g[keep.iter().position(|d| *d == 6 * rim + 1).unwrap()] = 1.0;
    g[keep.iter().position(|d| *d == 6 * rim + 3).unwrap()] = r0;
    let freqs: Vec<f64> = (0..1000).map(|i| 70.0 + 0.2 * i as f64).collect();
    let h: Vec<f64> = freqs
        .iter()
        .map(|f| {
            let w2 = (2.0 * std::f64::consts::PI * f).powi(2);
            let a = DMatrix::from_fn(n, n, |i, j| {
                Complex::new(k[(i, j)] - w2 * m[(i, j)], 0.005 * k[(i, j)])
            });
            let rhs = g.map(|v| Complex::new(v, 0.0));
            let x = a.lu().solve(&rhs).unwrap();
            (0..n)
                .fold(Complex::new(0.0, 0.0), |s, i| s + x[i] * g[i])
                .norm()
        })
        .collect();
    let peaks = local_peaks(&freqs, &h);
    eprintln!("FE lateral contact receptance peaks: {peaks:?}");
    // modes that move the contact point laterally (|ψ_y| > 5e-3 kg^-1/2)
    let expected: Vec<f64> = set
        .modes
        .iter()
        .filter(|m| m.shape(WheelsetPoint::WheelLeft)[1].abs() > 5e-3)
        .map(|m| m.frequency_hz)
        .collect();
    assert!(expected.len() >= 4, "{expected:?}");
    for f in &expected {
        // peak of a lightly damped mode ≈ ω_k (1 + O(η²)), plus the 0.2 Hz grid
        // (0.25 % at 81 Hz): 0.3 %
        assert!(
            peaks.iter().any(|p| (p / f - 1.0).abs() < 3e-3),
            "no receptance peak at the {f:.2} Hz mode: {peaks:?}"
        );
    }
    // and no peak that is not a mode
    let all: Vec<f64> = set.modes.iter().map(|m| m.frequency_hz).collect();
    for p in &peaks {
        assert!(
            all.iter().any(|f| (p / f - 1.0).abs() < 3e-3),
            "spurious peak {p}"
        );
    }
}

/// In the vehicle (wheels on the default support, suspension and axle-hung motor
/// attached through the mode shapes) the contact-point receptance peaks sit at the
/// coupled model's natural frequencies; the rigid wheelset has no such peaks.
#[test]
fn vehicle_receptance_flexible_vs_rigid_wheelset() {
    let (flex, rigid) = models();
    let s = WheelSupport::default();
    let freqs: Vec<f64> = (0..1500).map(|i| 100.0 + 0.1 * i as f64).collect();
    let h = |m: &VehicleModel, f: f64| {
        let (a, b) = m
            .receptance(
                0,
                WheelsetPoint::WheelLeft,
                1,
                WheelsetPoint::WheelLeft,
                1,
                f,
                Some(&s),
            )
            .unwrap();
        a.hypot(b)
    };
    let hf: Vec<f64> = freqs.iter().map(|f| h(&flex, *f)).collect();
    let hr: Vec<f64> = freqs.iter().map(|f| h(&rigid, *f)).collect();
    let pf = local_peaks(&freqs, &hf);
    let pr = local_peaks(&freqs, &hr);
    eprintln!("lateral receptance peaks 100–250 Hz: flexible {pf:?}, rigid {pr:?}");
    let nat: Vec<f64> = flex
        .natural_modes(&[], Some(&s))
        .iter()
        .map(|m| m.0)
        .collect();
    assert!(pf.len() >= 3);
    for p in &pf {
        // damped peaks (2 % modal damping, suspension dampers) vs undamped eigenvalues
        // on a 0.1 Hz grid: 1 %
        assert!(
            nat.iter().any(|f| (p / f - 1.0).abs() < 0.01),
            "peak {p} is no natural frequency"
        );
        let i = freqs.iter().position(|f| f == p).unwrap();
        // the flexible peak towers over the rigid wheelset's smooth response there
        assert!(hf[i] > 3.0 * hr[i], "{p} Hz: {} vs rigid {}", hf[i], hr[i]);
    }
    // the rigid model's own peaks in this band (motor on its axle-hung bearings) are
    // not at any wheelset mode frequency of the flexible model's peaks
    for p in &pr {
        assert!(
            pf.iter().all(|q| (p / q - 1.0).abs() > 0.01),
            "rigid peak {p} coincides"
        );
    }
}

/// Virtual work: the generalized force of a force F at a point is the transpose of the
/// point's displacement Jacobian, so F · u(x) = f_gen · x for any state x.
#[test]
fn generalized_force_is_transpose_of_point_kinematics() {
    let (flex, _) = models();
    let n = flex.n_dof;
    let x: Vec<f64> = (0..n)
        .map(|i| 1e-3 * ((i * 37 % 17) as f64 - 8.0))
        .collect();
    let zero = vec![0.0; n];
    for w in 0..4 {
        for p in WheelsetPoint::ALL {
            let off = [0.003, -0.011, 0.002];
            let force = [1.0e3, -2.5e3, 1.2e5];
            let moment = [0.0; 3];
            let mut fg = vec![0.0; n];
            flex.generalized_force_at(w, p, off, force, moment, &mut fg);
            let (u, _) = flex.point_kinematics(&x, &zero, w, p, off);
            let lhs: f64 = (0..3).map(|i| force[i] * u[i]).sum();
            let rhs: f64 = (0..n).map(|i| fg[i] * x[i]).sum();
            // identical linear maps summed in a different order: 1e-12 relative
            assert!(
                (lhs - rhs).abs() < 1e-12 * lhs.abs().max(1.0),
                "{w} {p:?}: {lhs} vs {rhs}"
            );
            // velocity uses the same map
            let (_, vel) = flex.point_kinematics(&zero, &x, w, p, off);
            assert!((0..3).all(|i| (vel[i] - u[i]).abs() < 1e-15));
        }
    }
}

#[test]
fn flexible_static_equilibrium_and_symmetry() {
    let (flex, rigid) = models();
    let n = flex.n_dof;
    assert_eq!(n, 78 + 4 * flex.wheelsets[0].modes.len());
    for i in 0..n {
        for j in 0..n {
            assert_eq!(flex.stiffness[i * n + j], flex.stiffness[j * n + i]);
            assert_eq!(flex.damping[i * n + j], flex.damping[j * n + i]);
        }
    }
    let s = WheelSupport {
        vertical_n_per_m: 2e9,
        ..WheelSupport::default()
    };
    let a = flex.static_equilibrium(&s).unwrap();
    let b = rigid.static_equilibrium(&s).unwrap();
    let weight = LocomotiveParams::default().total_mass_kg() * GRAVITY_M_S2;
    let total: f64 = a.wheel_loads_n.iter().map(|w| w[0] + w[1]).sum();
    // modal DOFs carry no gravity, so global equilibrium is unchanged: 1e-9
    assert!((total / weight - 1.0).abs() < 1e-9);
    for (fa, fb) in a.wheel_loads_n.iter().zip(&b.wheel_loads_n) {
        for k in 0..2 {
            // the axle's bending under the motor and journal loads redistributes little
            // between the wheels of one axle (stiff axle vs 2e9 N/m wheel support): 2 %
            assert!((fa[k] / fb[k] - 1.0).abs() < 0.02, "{fa:?} vs {fb:?}");
        }
    }
    // the static bending is there: the first bending coordinate is loaded
    let q: f64 = flex.wheelsets[0]
        .modes
        .iter()
        .map(|m| a.displacement[m.dof].abs())
        .sum();
    assert!(q > 0.0);
    // the explicit integrator's limit: ω_max Δt < 2 at the default 1e-4 s
    let fmax = flex.highest_frequency_hz();
    eprintln!("highest natural frequency of the free flexible vehicle: {fmax:.1} Hz");
    assert!(2.0 * std::f64::consts::PI * fmax * 1e-4 < 2.0);
}

#[test]
fn modal_file_round_trip_and_errors() {
    let set = builtin_modes(&WheelsetParams::default()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("modes.json");
    set.write(&path).unwrap();
    let back = ModalSet::read(&path).unwrap();
    assert_eq!(back.modes.len(), set.modes.len());
    for (a, b) in set.modes.iter().zip(&back.modes) {
        assert_eq!(a.name, b.name);
        // serde_json writes the shortest round-tripping decimal, but its default
        // (fast) parser may land 1 ulp off: 1e-15 relative
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-15 * x.abs().max(y.abs());
        assert!(close(a.frequency_hz, b.frequency_hz));
        for p in 0..5 {
            for c in 0..6 {
                assert!(close(a.shapes[p][c], b.shapes[p][c]));
            }
        }
    }
    // a model from the file equals the model from the FE wheelset
    let lp = LocomotiveParams::default();
    let wp = WheelsetParams {
        modes_file: Some(path.display().to_string()),
        ..WheelsetParams::default()
    };
    let from_file = polywear_vehicle::wheelset_modes(&wp).unwrap();
    let m1 = VehicleModel::flexible(&lp, &wp, &from_file).unwrap();
    let m2 = VehicleModel::flexible(&lp, &WheelsetParams::default(), &set).unwrap();
    let kmax = m2.stiffness.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    // same shapes to 1 ulp → same K to round-off of the largest entries
    assert!(m1
        .stiffness
        .iter()
        .zip(&m2.stiffness)
        .all(|(a, b)| (a - b).abs() <= 1e-12 * kmax));

    let text = std::fs::read_to_string(&path).unwrap();
    let bad = |t: String| match ModalSet::from_json_str(&t) {
        Err(e @ VehicleError::ModalFile { .. }) => {
            assert!(e.is_bad_input());
            e.to_string()
        }
        other => panic!("expected a modal-file error, got {other:?}"),
    };
    let e = bad(text.replacen("\"journal_left\"", "\"journal_lft\"", 1));
    assert!(e.contains("missing point \"journal_left\""), "{e}");
    let f0 = format!("{}", set.modes[0].frequency_hz);
    let e = bad(text.replacen(
        &format!("\"frequency_hz\": {f0}"),
        "\"frequency_hz\": -67.0",
        1,
    ));
    assert!(e.contains("frequency_hz = -67"), "{e}");
    let e = bad(text.replacen("\"mass_normalised\": true", "\"mass_normalised\": false", 1));
    assert!(e.contains("mass-normalised"), "{e}");
    let e = bad(text.replacen("\"modal_mass_kg\": 1.0", "\"modal_mass_kg\": 2683.0", 1));
    assert!(e.contains("modal mass"), "{e}");
    // shapes normalised to a unit maximum instead of the mass
    let unit = r#"{"modes":[{"frequency_hz":81.0,"shapes":{"wheel_left":[0,1,0,0,0,0],
        "wheel_right":[0,-1,0,0,0,0],"journal_left":[0,0,0.1,0,0,0],"journal_right":[0,0,0.1,0,0,0],
        "gear":[0,0,-0.5,0,0,0]}}]}"#;
    let e = bad(unit.to_string());
    assert!(e.contains("do not look mass-normalised"), "{e}");
    let missing = dir.path().join("nope.json");
    let e = ModalSet::read(&missing).unwrap_err().to_string();
    assert!(e.contains("nope.json"), "{e}");
    // listing for `polywear modes`
    let l = set.listing();
    assert_eq!(l[0].index, 1);
    assert!(l.windows(2).all(|w| w[0].frequency_hz <= w[1].frequency_hz));
}

#[test]
fn wheelset_params_from_toml_reject_unknown_keys() {
    let ok: WheelsetParams =
        toml::from_str("circumference_m = 3.927\n[fe]\nmid_axle_diameter_m = 0.22\n").unwrap();
    assert_eq!(ok.fe.mid_axle_diameter_m, 0.22);
    assert!(toml::from_str::<WheelsetParams>("circumferance_m = 3.9\n").is_err());
    let lp: LocomotiveParams =
        toml::from_str("[primary]\nstiffness_n_per_m = [15e6, 5e6, 1.2e6]\n").unwrap();
    assert_eq!(lp.primary.stiffness_n_per_m[2], 1.2e6);
    let bad = WheelsetParams {
        modal_damping_ratio: 0.5,
        ..WheelsetParams::default()
    };
    assert_eq!(bad.validate().unwrap_err().key, "modal_damping_ratio");
}

/// `wheelset_cross_inverse_mass` against the two independent halves of the model: the
/// generalized force of a unit force (`generalized_force_at`), the accelerations it gives
/// through the diagonal mass (`M⁻¹ f`), and the kinematics of the other point
/// (`point_kinematics` with those accelerations as velocities). Both contacts of a
/// wheelset, x and contact-tangent directions, off-centre contact points; rigid and
/// flexible wheelsets. Agreement to round-off (1e-12 relative), and symmetry in the points.
#[test]
fn wheelset_cross_inverse_mass_is_the_kinematics_of_the_generalized_force() {
    let (flex, rigid) = models();
    let (sg, cg) = (0.3_f64.sin(), 0.3_f64.cos());
    let pa = (WheelsetPoint::WheelLeft, [0.0, 0.004, 0.0], [0.0, cg, sg]);
    let pb = (
        WheelsetPoint::WheelRight,
        [0.0, -0.007, 0.0],
        [0.0, cg, -sg],
    );
    let px = (
        WheelsetPoint::WheelRight,
        [0.0, 0.002, 0.0],
        [1.0, 0.0, 0.0],
    );
    for m in [&flex, &rigid] {
        for (a, b) in [(pa, pb), (pa, pa), (pa, px), (px, px)] {
            let w = m.wheelset_cross_inverse_mass(1, a, b);
            let mut g = vec![0.0; m.n_dof];
            m.generalized_force_at(1, a.0, a.1, a.2, [0.0; 3], &mut g);
            let acc: Vec<f64> = g.iter().zip(&m.inv_mass).map(|(f, im)| f * im).collect();
            let x = vec![0.0; m.n_dof];
            let (_, ab) = m.point_kinematics(&x, &acc, 1, b.0, b.1);
            let direct = ab[0] * b.2[0] + ab[1] * b.2[1] + ab[2] * b.2[2];
            let sym = m.wheelset_cross_inverse_mass(1, b, a);
            println!(
                "flexible {}: W {w:.6e} 1/kg, direct {direct:.6e}",
                m.is_flexible()
            );
            assert!(
                (w - direct).abs() <= 1e-12 * direct.abs().max(1e-6),
                "{w} vs {direct}"
            );
            assert!((w - sym).abs() <= 1e-12 * w.abs().max(1e-6), "{w} vs {sym}");
        }
    }
    // the flexible modes add compliance at the tread
    let (wf, wr) = (
        flex.wheelset_cross_inverse_mass(1, pa, pa),
        rigid.wheelset_cross_inverse_mass(1, pa, pa),
    );
    assert!(wf > wr && wr > 0.0, "{wf} {wr}");
}
