//! `polywear contact CASE.toml [--json]`: one wheel/rail contact patch — normal contact,
//! tangential contact and wear (CONTRACT.md).
//!
//! A case gives the patch either by its semi-axes (`semi_axes_m`), by the radii at the contact
//! point (`wheel_rolling_radius_m`, `wheel_transverse_radius_m`, `rail_transverse_radius_m`),
//! or by a wheel and a rail profile (`wheel_profile`, `rail_profile`, ...), in which case the
//! contact points are searched and every patch is solved.

use crate::error::{CliError, CliResult};
use polywear_common::Side;
use polywear_contact::fastrip::Fastrip;
use polywear_contact::fastsim::Fastsim;
use polywear_contact::hertz::{curvatures_from_radii, CombinedMaterial, HertzPatch};
use polywear_contact::kalker::{kalker_coefficients, KalkerCoefficients};
use polywear_contact::params::{NormalModel, TangentialModel};
use polywear_contact::patch::{
    StripPatch, TangentialInput, TangentialOptions, TangentialResult, TractionBound,
    DEFAULT_WEAR_SUBSTEPS, MAX_WEAR_SUBSTEPS,
};
use polywear_contact::wear::{patch_wear, PatchWear, WearLaw, STEEL_DENSITY_KG_M3};
use polywear_contact::wheel_rail::{solve_normal, WheelOnRailCase};
use serde::Deserialize;
use std::path::PathBuf;

/// Arguments of `polywear contact`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
CASE keys (TOML; units in the names; defaults in brackets):
  normal_model        \"hertz\" | \"kik-piotrowski\" | \"mkp-yaw\"   [hertz]
  tangential_model    \"fastsim\" | \"fastrip\"                    [fastsim]
  young_modulus_pa    [2.06e11]     poisson_ratio  (0, 0.5) [0.28]
  friction            > 0 [0.3]     normal_force_n  > 0 (Hertz cases, required)
  semi_axes_m = [a, b]              (a along the rolling direction) or the radii:
  wheel_rolling_radius_m, wheel_transverse_radius_m, rail_transverse_radius_m
                      (convex positive, concave negative, inf for a straight generator)
  creepage = [xi, eta, phi_per_m]   [0, 0, 0]
  grid = [nx, ny]     elements along x and y (strips) [60, 60]
  wear_substeps       0 ..= 256: sub-steps per slipping element for the wear [4]
  traction_bound      \"parabolic\" | \"pressure\" (FASTSIM) [parabolic for hertz, else pressure]
  density_kg_m3       wheel steel density for the wear depth [7850]
Profile case (instead of semi_axes_m / radii): wheel_profile, rail_profile, side,
  rail_inclination_rad, track_gauge_m, flange_back_distance_m, nominal_radius_m,
  lateral_shift_m, yaw_rad, vertical_force_n.
Exit codes: 0 ok, 1 computation failed, 2 bad input.")]
pub struct Args {
    /// The contact case (TOML).
    pub case: PathBuf,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

const KEYS: &[&str] = &[
    "normal_model",
    "tangential_model",
    "young_modulus_pa",
    "poisson_ratio",
    "friction",
    "normal_force_n",
    "semi_axes_m",
    "wheel_rolling_radius_m",
    "wheel_transverse_radius_m",
    "rail_transverse_radius_m",
    "creepage",
    "grid",
    "wear_substeps",
    "traction_bound",
    "density_kg_m3",
    "wheel_profile",
    "rail_profile",
    "side",
    "rail_inclination_rad",
    "track_gauge_m",
    "flange_back_distance_m",
    "nominal_radius_m",
    "lateral_shift_m",
    "yaw_rad",
    "vertical_force_n",
];

const PROFILE_KEYS: &[&str] = &[
    "wheel_profile",
    "rail_profile",
    "side",
    "rail_inclination_rad",
    "track_gauge_m",
    "flange_back_distance_m",
    "nominal_radius_m",
    "lateral_shift_m",
    "yaw_rad",
    "vertical_force_n",
];

/// The contact case as read from TOML.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct Case {
    normal_model: Option<NormalModel>,
    tangential_model: Option<TangentialModel>,
    young_modulus_pa: Option<f64>,
    poisson_ratio: Option<f64>,
    friction: Option<f64>,
    normal_force_n: Option<f64>,
    semi_axes_m: Option<[f64; 2]>,
    wheel_rolling_radius_m: Option<f64>,
    wheel_transverse_radius_m: Option<f64>,
    rail_transverse_radius_m: Option<f64>,
    creepage: Option<[f64; 3]>,
    grid: Option<[i64; 2]>,
    wear_substeps: Option<i64>,
    traction_bound: Option<String>,
    density_kg_m3: Option<f64>,
    wheel_profile: Option<String>,
    rail_profile: Option<String>,
    side: Option<Side>,
    rail_inclination_rad: Option<f64>,
    track_gauge_m: Option<f64>,
    flange_back_distance_m: Option<f64>,
    nominal_radius_m: Option<f64>,
    lateral_shift_m: Option<f64>,
    yaw_rad: Option<f64>,
    vertical_force_n: Option<f64>,
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let cost = usize::from(ca != *cb);
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

fn closest_key(key: &str) -> &'static str {
    KEYS.iter()
        .min_by_key(|k| levenshtein(key, k))
        .copied()
        .unwrap_or("normal_model")
}

fn line_of(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let t = l.trim_start();
            t.starts_with(key) && t[key.len()..].trim_start().starts_with('=')
        })
        .map(|i| i + 1)
}

fn bad(file: &str, text: &str, key: &str, msg: impl std::fmt::Display) -> CliError {
    match line_of(text, key) {
        Some(l) => CliError::input(format!("{file}:{l}: {key}: {msg}")),
        None => CliError::input(format!("{file}: {key}: {msg}")),
    }
}

/// Everything resolved and validated.
struct Resolved {
    normal_model: NormalModel,
    tangential_model: TangentialModel,
    material: CombinedMaterial,
    young_pa: f64,
    poisson: f64,
    friction: f64,
    creepage: [f64; 3],
    grid: [usize; 2],
    wear_substeps: usize,
    bound: TractionBound,
    density: f64,
}

/// One solved patch.
struct PatchOut {
    patch: StripPatch,
    tangential: TangentialResult,
    wear: PatchWear,
    max_pressure_pa: f64,
    area_m2: f64,
    semi_axes: [f64; 2],
    approach_m: Option<f64>,
    hertz_constant: Option<f64>,
    location: Option<(f64, f64, f64)>, // contact angle, rail lateral, wheel lateral
}

fn finite(file: &str, text: &str, key: &str, v: f64) -> CliResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad(file, text, key, format!("{v} is not a finite number")))
    }
}

fn positive(file: &str, text: &str, key: &str, v: f64) -> CliResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bad(
            file,
            text,
            key,
            format!("{v}: allowed a finite value > 0"),
        ))
    }
}

/// Run `polywear contact`.
pub fn run(args: &Args) -> CliResult {
    let file = args.case.display().to_string();
    let text = std::fs::read_to_string(&args.case)
        .map_err(|e| CliError::input(format!("{file}: cannot read: {e}")))?;
    let table: toml::Table = text
        .parse()
        .map_err(|e| CliError::input(format!("{file}: {e}")))?;
    for key in table.keys() {
        if !KEYS.contains(&key.as_str()) {
            return Err(bad(
                &file,
                &text,
                key,
                format!("unknown key; did you mean `{}`?", closest_key(key)),
            ));
        }
    }
    let case: Case = toml::from_str(&text).map_err(|e| CliError::input(format!("{file}: {e}")))?;
    let r = resolve(&file, &text, &case)?;
    let profile_case = PROFILE_KEYS.iter().any(|k| table.contains_key(*k));
    let patches = if profile_case {
        if case.semi_axes_m.is_some() || case.wheel_rolling_radius_m.is_some() {
            return Err(bad(
                &file,
                &text,
                "semi_axes_m",
                "give either the profile keys or semi_axes_m/radii, not both",
            ));
        }
        profile_patches(&file, &text, &case, &r)?
    } else {
        vec![hertz_patch(&file, &text, &case, &r)?]
    };
    let out = render(&r, &patches, profile_case, args.json)?;
    println!("{out}");
    Ok(())
}

fn resolve(file: &str, text: &str, c: &Case) -> CliResult<Resolved> {
    let young = positive(
        file,
        text,
        "young_modulus_pa",
        c.young_modulus_pa.unwrap_or(2.06e11),
    )?;
    let nu = c.poisson_ratio.unwrap_or(0.28);
    if !(nu.is_finite() && nu > 0.0 && nu < 0.5) {
        return Err(bad(
            file,
            text,
            "poisson_ratio",
            format!("{nu}: allowed 0 < ν < 0.5"),
        ));
    }
    let friction = positive(file, text, "friction", c.friction.unwrap_or(0.3))?;
    let creepage = c.creepage.unwrap_or([0.0; 3]);
    for v in creepage {
        finite(file, text, "creepage", v)?;
    }
    let grid = match c.grid {
        None => [60, 60],
        Some([nx, ny]) => {
            if !(2..=2000).contains(&nx) || !(1..=2000).contains(&ny) {
                return Err(bad(
                    file,
                    text,
                    "grid",
                    format!("[{nx}, {ny}]: allowed [2..=2000, 1..=2000]"),
                ));
            }
            [nx as usize, ny as usize]
        }
    };
    let wear_substeps = match c.wear_substeps {
        None => DEFAULT_WEAR_SUBSTEPS,
        Some(m) if (0..=MAX_WEAR_SUBSTEPS as i64).contains(&m) => m as usize,
        Some(m) => {
            return Err(bad(
                file,
                text,
                "wear_substeps",
                format!("{m}: allowed 0 ..= {MAX_WEAR_SUBSTEPS}"),
            ))
        }
    };
    let normal_model = c.normal_model.unwrap_or(NormalModel::Hertz);
    let bound = match c.traction_bound.as_deref() {
        None => {
            if normal_model == NormalModel::Hertz {
                TractionBound::Parabolic
            } else {
                TractionBound::Pressure
            }
        }
        Some("parabolic") => TractionBound::Parabolic,
        Some("pressure") => TractionBound::Pressure,
        Some(o) => {
            return Err(bad(
                file,
                text,
                "traction_bound",
                format!("`{o}`: allowed \"parabolic\" or \"pressure\""),
            ))
        }
    };
    let density = positive(
        file,
        text,
        "density_kg_m3",
        c.density_kg_m3.unwrap_or(STEEL_DENSITY_KG_M3),
    )?;
    let material = CombinedMaterial::identical(young, nu)
        .map_err(|e| bad(file, text, &e.key, e.to_string()))?;
    Ok(Resolved {
        normal_model,
        tangential_model: c.tangential_model.unwrap_or(TangentialModel::Fastsim),
        material,
        young_pa: young,
        poisson: nu,
        friction,
        creepage,
        grid,
        wear_substeps,
        bound,
        density,
    })
}

fn tangential(r: &Resolved, patch: &StripPatch) -> CliResult<(TangentialResult, PatchWear)> {
    let input = TangentialInput {
        creepage: r.creepage,
        friction: r.friction,
        shear_modulus_pa: r.material.shear_modulus_pa,
        poisson_ratio: r.material.poisson_ratio,
    };
    let opts = TangentialOptions {
        elements_along_x: r.grid[0],
        bound: r.bound,
        wear_substeps: r.wear_substeps,
        ..TangentialOptions::default()
    };
    let law = WearLaw::default();
    let compute = |e: polywear_contact::params::ContactError| CliError::compute(e.to_string());
    Ok(match r.tangential_model {
        TangentialModel::Fastsim => {
            let mut s = Fastsim::new(opts);
            let t = s.solve(patch, &input).map_err(compute)?;
            (t, patch_wear(s.fields(), r.creepage, &law, r.density, None))
        }
        TangentialModel::Fastrip => {
            let mut s = Fastrip::new(opts);
            let t = s.solve(patch, &input).map_err(compute)?;
            (t, patch_wear(s.fields(), r.creepage, &law, r.density, None))
        }
    })
}

fn hertz_patch(file: &str, text: &str, c: &Case, r: &Resolved) -> CliResult<PatchOut> {
    if r.normal_model != NormalModel::Hertz {
        return Err(bad(
            file,
            text,
            "normal_model",
            "a case given by semi_axes_m or radii is solved by \"hertz\"; \"kik-piotrowski\" and \"mkp-yaw\" need wheel_profile and rail_profile",
        ));
    }
    let n = match c.normal_force_n {
        Some(v) => positive(file, text, "normal_force_n", v)?,
        None => return Err(CliError::input(format!("{file}: normal_force_n: missing (required with semi_axes_m or radii; a finite value > 0)"))),
    };
    let (a, b, approach, kh) = if let Some([a, b]) = c.semi_axes_m {
        if c.wheel_rolling_radius_m.is_some()
            || c.wheel_transverse_radius_m.is_some()
            || c.rail_transverse_radius_m.is_some()
        {
            return Err(bad(
                file,
                text,
                "semi_axes_m",
                "give semi_axes_m or the radii, not both",
            ));
        }
        let a = positive(file, text, "semi_axes_m", a)?;
        let b = positive(file, text, "semi_axes_m", b)?;
        (a, b, None, None)
    } else {
        let get = |k: &str, v: Option<f64>| -> CliResult<f64> {
            match v {
                None => Err(CliError::input(format!(
                    "{file}: {k}: missing (give semi_axes_m, or all of wheel_rolling_radius_m, wheel_transverse_radius_m, rail_transverse_radius_m)"
                ))),
                Some(x) if x.is_nan() || x == 0.0 => {
                    Err(bad(file, text, k, format!("{x}: allowed a non-zero radius (inf for straight)")))
                }
                Some(x) => Ok(x),
            }
        };
        let rr = get("wheel_rolling_radius_m", c.wheel_rolling_radius_m)?;
        let rr = positive(file, text, "wheel_rolling_radius_m", rr)?;
        let rw = get("wheel_transverse_radius_m", c.wheel_transverse_radius_m)?;
        let rt = get("rail_transverse_radius_m", c.rail_transverse_radius_m)?;
        let (ac, bc) = curvatures_from_radii(rr, rw, rt);
        if !(bc.is_finite() && bc > 0.0) {
            return Err(bad(
                file,
                text,
                "wheel_transverse_radius_m",
                format!("the lateral relative curvature ½(1/R_wheel + 1/R_rail) = {bc} 1/m must be > 0 (conformal or separating)"),
            ));
        }
        let h = HertzPatch::from_curvatures(ac, bc, n, r.material.contact_modulus_pa)
            .map_err(|e| CliError::compute(e.to_string()))?;
        (h.a_m, h.b_m, Some(h.approach_m), Some(h.hertz_constant))
    };
    let patch = StripPatch::hertz(a, b, n, r.grid[1]);
    let (t, w) = tangential(r, &patch)?;
    Ok(PatchOut {
        area_m2: std::f64::consts::PI * a * b,
        max_pressure_pa: 3.0 * n / (2.0 * std::f64::consts::PI * a * b),
        patch,
        tangential: t,
        wear: w,
        semi_axes: [a, b],
        approach_m: approach,
        hertz_constant: kh,
        location: None,
    })
}

fn profile_patches(file: &str, text: &str, c: &Case, r: &Resolved) -> CliResult<Vec<PatchOut>> {
    let d = WheelOnRailCase::default();
    let case = WheelOnRailCase {
        wheel_profile: c.wheel_profile.clone().unwrap_or(d.wheel_profile),
        rail_profile: c.rail_profile.clone().unwrap_or(d.rail_profile),
        side: c.side.unwrap_or(d.side),
        rail_inclination_rad: finite(
            file,
            text,
            "rail_inclination_rad",
            c.rail_inclination_rad.unwrap_or(d.rail_inclination_rad),
        )?,
        track_gauge_m: positive(
            file,
            text,
            "track_gauge_m",
            c.track_gauge_m.unwrap_or(d.track_gauge_m),
        )?,
        flange_back_distance_m: positive(
            file,
            text,
            "flange_back_distance_m",
            c.flange_back_distance_m.unwrap_or(d.flange_back_distance_m),
        )?,
        nominal_radius_m: positive(
            file,
            text,
            "nominal_radius_m",
            c.nominal_radius_m.unwrap_or(d.nominal_radius_m),
        )?,
        lateral_shift_m: finite(
            file,
            text,
            "lateral_shift_m",
            c.lateral_shift_m.unwrap_or(d.lateral_shift_m),
        )?,
        yaw_rad: finite(file, text, "yaw_rad", c.yaw_rad.unwrap_or(d.yaw_rad))?,
        vertical_force_n: positive(
            file,
            text,
            "vertical_force_n",
            c.vertical_force_n.unwrap_or(d.vertical_force_n),
        )?,
    };
    if c.normal_force_n.is_some() {
        return Err(bad(
            file,
            text,
            "normal_force_n",
            "a profile case is loaded by vertical_force_n",
        ));
    }
    let normal = solve_normal(&case, r.normal_model, r.young_pa, r.poisson).map_err(|e| {
        use polywear_contact::params::ContactError as E;
        match e {
            E::Param(p) => bad(file, text, &p.key, p.to_string()),
            E::Profile { .. } => CliError::input(e.to_string()),
            other => CliError::compute(other.to_string()),
        }
    })?;
    let mut out = Vec::with_capacity(normal.len());
    for np in normal {
        let (t, w) = tangential(r, &np.patch)?;
        let np_area = np.patch.area_m2();
        out.push(PatchOut {
            patch: np.patch,
            tangential: t,
            wear: w,
            max_pressure_pa: np.max_pressure_pa,
            area_m2: np_area,
            semi_axes: [np.semi_axis_a_m, np.semi_axis_b_m],
            approach_m: None,
            hertz_constant: None,
            location: Some((np.contact_angle_rad, np.rail_lateral_m, np.wheel_lateral_m)),
        });
    }
    Ok(out)
}

fn clean(v: f64) -> serde_json::Value {
    if v.is_finite() {
        serde_json::json!(v)
    } else {
        serde_json::Value::Null
    }
}

fn render(r: &Resolved, patches: &[PatchOut], profile_case: bool, json: bool) -> CliResult<String> {
    for p in patches {
        let t = &p.tangential;
        for v in [
            t.fx_n,
            t.fy_n,
            t.mz_nm,
            p.wear.mass_loss_ug_per_m,
            p.wear.wear_number_n,
            p.max_pressure_pa,
        ] {
            if !v.is_finite() {
                return Err(CliError::compute(
                    "a non-finite result (check the inputs' magnitudes)",
                ));
            }
        }
    }
    let sum = |f: &dyn Fn(&PatchOut) -> f64| patches.iter().map(f).sum::<f64>();
    let nforce = sum(&|p| p.patch.normal_force_n);
    let area = sum(&|p| p.area_m2);
    let pmax = patches
        .iter()
        .map(|p| p.max_pressure_pa)
        .fold(0.0, f64::max);
    let fx = sum(&|p| p.tangential.fx_n);
    let fy = sum(&|p| p.tangential.fy_n);
    let mz = sum(&|p| p.tangential.mz_nm);
    let adh = if area > 0.0 {
        sum(&|p| p.tangential.adhesion_fraction * p.area_m2) / area
    } else {
        0.0
    };
    let wn = sum(&|p| p.wear.wear_number_n);
    let usfd = sum(&|p| p.wear.mass_loss_ug_per_m);
    let depth = patches
        .iter()
        .map(|p| p.wear.depth_per_pass_m)
        .fold(0.0, f64::max);
    // the main (largest-load) patch gives the reported semi-axes and coefficients
    let main = patches
        .iter()
        .max_by(|a, b| a.patch.normal_force_n.total_cmp(&b.patch.normal_force_n));
    let (sa, sb, k) = match main {
        Some(p) => (p.semi_axes[0], p.semi_axes[1], p.tangential.kalker),
        None => (0.0, 0.0, KalkerCoefficients::default()),
    };
    let k = if main.is_some() {
        k
    } else {
        kalker_coefficients(r.poisson, 1.0)
    };
    let nm = match r.normal_model {
        NormalModel::Hertz => "hertz",
        NormalModel::KikPiotrowski => "kik-piotrowski",
        NormalModel::MkpYaw => "mkp-yaw",
    };
    let tm = match r.tangential_model {
        TangentialModel::Fastsim => "fastsim",
        TangentialModel::Fastrip => "fastrip",
    };
    if json {
        let mut o = serde_json::json!({
            "normal_model": nm,
            "tangential_model": tm,
            "normal_force_n": clean(nforce),
            "semi_axis_a_m": clean(sa),
            "semi_axis_b_m": clean(sb),
            "max_pressure_pa": clean(pmax),
            "area_m2": clean(area),
            "fx_n": clean(fx),
            "fy_n": clean(fy),
            "mz_nm": clean(mz),
            "adhesion_fraction": clean(adh),
            "wear_number_n": clean(wn),
            "usfd_mass_loss_ug_per_m": clean(usfd),
            "usfd_depth_per_pass_m": clean(depth),
            "kalker_c11": clean(k.c11),
            "kalker_c22": clean(k.c22),
            "kalker_c23": clean(k.c23),
            "kalker_c33": clean(k.c33),
            "friction": clean(r.friction),
            "creepage": [clean(r.creepage[0]), clean(r.creepage[1]), clean(r.creepage[2])],
            "grid": [r.grid[0], r.grid[1]],
            "shear_modulus_pa": clean(r.material.shear_modulus_pa),
            "contact_modulus_pa": clean(r.material.contact_modulus_pa),
        });
        if let Some(p) = patches.first() {
            if let (Some(d), Some(kh)) = (p.approach_m, p.hertz_constant) {
                o["approach_m"] = clean(d);
                o["hertz_constant_n_per_m1_5"] = clean(kh);
            }
        }
        if profile_case {
            let list: Vec<serde_json::Value> = patches
                .iter()
                .map(|p| {
                    let (ang, rl, wl) = p.location.unwrap_or((0.0, 0.0, 0.0));
                    serde_json::json!({
                        "rail_lateral_m": clean(rl),
                        "wheel_lateral_m": clean(wl),
                        "contact_angle_rad": clean(ang),
                        "semi_axis_a_m": clean(p.semi_axes[0]),
                        "semi_axis_b_m": clean(p.semi_axes[1]),
                        "normal_force_n": clean(p.patch.normal_force_n),
                        "max_pressure_pa": clean(p.max_pressure_pa),
                        "area_m2": clean(p.area_m2),
                        "fx_n": clean(p.tangential.fx_n),
                        "fy_n": clean(p.tangential.fy_n),
                        "mz_nm": clean(p.tangential.mz_nm),
                        "adhesion_fraction": clean(p.tangential.adhesion_fraction),
                        "wear_number_n": clean(p.wear.wear_number_n),
                        "usfd_mass_loss_ug_per_m": clean(p.wear.mass_loss_ug_per_m),
                    })
                })
                .collect();
            o["patches"] = serde_json::Value::Array(list);
        }
        return serde_json::to_string_pretty(&o).map_err(|e| CliError::compute(e.to_string()));
    }
    let mut s = String::new();
    use std::fmt::Write;
    let _ = writeln!(s, "polywear contact: {nm} + {tm}, grid {}x{}, μ = {}, creepage ξ = {:e}, η = {:e}, φ = {:e} 1/m",
        r.grid[0], r.grid[1], r.friction, r.creepage[0], r.creepage[1], r.creepage[2]);
    let _ = writeln!(
        s,
        "  G = {:.4e} Pa, ν = {}, E* = {:.4e} Pa",
        r.material.shear_modulus_pa, r.poisson, r.material.contact_modulus_pa
    );
    let row = |s: &mut String, name: &str, v: String, unit: &str| {
        let _ = writeln!(s, "{}", format!("  {name:<30} {v:>14} {unit}").trim_end());
    };
    row(&mut s, "normal force", format!("{nforce:.1}"), "N");
    row(
        &mut s,
        "semi-axis a (rolling)",
        format!("{:.4}", sa * 1e3),
        "mm",
    );
    row(
        &mut s,
        "semi-axis b (lateral)",
        format!("{:.4}", sb * 1e3),
        "mm",
    );
    if let Some(p) = patches.first() {
        if let (Some(d), Some(kh)) = (p.approach_m, p.hertz_constant) {
            row(&mut s, "approach", format!("{:.3}", d * 1e6), "µm");
            row(&mut s, "Hertz constant K_H", format!("{kh:.4e}"), "N/m^1.5");
        }
    }
    row(&mut s, "max pressure", format!("{:.1}", pmax * 1e-6), "MPa");
    row(&mut s, "area", format!("{:.2}", area * 1e6), "mm²");
    row(&mut s, "Fx (rail on wheel)", format!("{fx:.2}"), "N");
    row(&mut s, "Fy (rail on wheel)", format!("{fy:.2}"), "N");
    row(&mut s, "Mz", format!("{mz:.4}"), "N·m");
    row(
        &mut s,
        "|F|/(μN)",
        format!("{:.4}", (fx * fx + fy * fy).sqrt() / (r.friction * nforce)),
        "",
    );
    row(&mut s, "adhesion fraction", format!("{adh:.4}"), "");
    row(&mut s, "wear number (Eq. 12)", format!("{wn:.4}"), "N");
    row(&mut s, "USFD mass loss", format!("{usfd:.4}"), "µg/m");
    row(
        &mut s,
        "USFD depth per pass (Eq. 11)",
        format!("{:.4}", depth * 1e9),
        "nm",
    );
    row(
        &mut s,
        "Kalker C11 C22 C23 C33",
        format!("{:.4} {:.4} {:.4} {:.4}", k.c11, k.c22, k.c23, k.c33),
        "",
    );
    if profile_case {
        for (i, p) in patches.iter().enumerate() {
            let (ang, rl, wl) = p.location.unwrap_or((0.0, 0.0, 0.0));
            let _ = writeln!(s, "  patch {i}: rail y {:.2} mm, wheel y {:.2} mm, angle {:.4} rad, N {:.1} N, a {:.3} b {:.3} mm, pmax {:.1} MPa, Fx {:.2} N, Fy {:.2} N",
                rl * 1e3, wl * 1e3, ang, p.patch.normal_force_n, p.semi_axes[0] * 1e3, p.semi_axes[1] * 1e3,
                p.max_pressure_pa * 1e-6, p.tangential.fx_n, p.tangential.fy_n);
        }
    }
    Ok(s.trim_end().to_string())
}
