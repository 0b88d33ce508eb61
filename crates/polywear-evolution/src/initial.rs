//! The initial out-of-roundness of every wheel (scenario section `[wheel]`).
//!
//! ```toml
//! [wheel]
//! grid_points = 4096            # points per revolution
//! [wheel.initial]               # common to all 8 wheels
//! kind = "flat"                 # "flat" | "harmonics" | "file" | "round"
//! length_m = 0.15
//! depth_mm = 0.1
//! position_m = 0.0              # arc coordinate of the flat's centre (deepest point)
//! [[wheel.per_wheel]]           # optional overrides, one table per wheel (or wheelset)
//! wheelset = 2                  # 1..=4 from the front
//! side = "left"                 # "left" | "right"; omitted = both wheels of the wheelset
//! [wheel.per_wheel.initial]
//! kind = "harmonics"
//! harmonics = [{order = 18, amplitude_um = 20.0, phase_deg = 0.0}]
//! ```

use std::f64::consts::PI;

use polywear_common::{check_range, ParamError, Side};
use serde::{Deserialize, Serialize};

use crate::error::WheelBuildError;
use crate::file::parse_polygon_csv;
use crate::polygon::{WheelPolygon, DEFAULT_GRID_POINTS, MAX_GRID_POINTS, MIN_GRID_POINTS};

/// The kind of initial out-of-roundness.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InitialKind {
    /// A rounded wheel flat (`length_m`, `depth_mm`, `position_m`).
    #[default]
    Flat,
    /// A sum of harmonics (`harmonics`).
    Harmonics,
    /// A measured polygon file (`path`, format of `polywear spectrum`).
    File,
    /// A perfectly round wheel.
    Round,
}

/// One harmonic of the initial out-of-roundness: `A cos(2π n s/C + φ)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    /// Order n (wavelengths per revolution), 1 ..= grid_points/2 − 1.
    pub order: usize,
    /// Amplitude A, µm, 0 ..= 10000.
    pub amplitude_um: f64,
    /// Phase φ, degrees (default 0).
    #[serde(default)]
    pub phase_deg: f64,
}

/// The initial out-of-roundness of a wheel (`[wheel.initial]`).
///
/// Default: the seed's rounded flat, 0.15 m long and 0.1 mm deep (seed §3.2), centred at
/// s = 0. Only the fields of the chosen `kind` are used. The shape is taken as given (a flat
/// is a pure radius reduction and so has a mean of −dL/(2C); a file keeps its mean too): the
/// mean does not enter the harmonic analysis, the rms is taken about it, and the evolution
/// never changes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialWheel {
    /// `"flat"` | `"harmonics"` | `"file"` | `"round"` (default `"flat"`).
    pub kind: InitialKind,
    /// Flat length L, m (default 0.15, seed §3.2), 0.001 ..= 1.0 and below the circumference.
    pub length_m: f64,
    /// Flat depth d, mm (default 0.1, seed §3.2), 0 ..= 10. The flat is a radius
    /// reduction, `z = −(d/2)(1 − cos(2π s'/L))` for `0 ≤ s' ≤ L` (Zhai's rounded flat,
    /// parameters.md §9), deepest (−d) at its centre.
    pub depth_mm: f64,
    /// Arc coordinate of the flat's centre, m (default 0; any finite value, taken modulo C).
    pub position_m: f64,
    /// Harmonics for `kind = "harmonics"`.
    pub harmonics: Vec<Harmonic>,
    /// Polygon file for `kind = "file"` (resolved by the caller, usually relative to the
    /// scenario file).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
}

impl Default for InitialWheel {
    fn default() -> Self {
        InitialWheel {
            kind: InitialKind::Flat,
            length_m: 0.15,
            depth_mm: 0.1,
            position_m: 0.0,
            harmonics: Vec::new(),
            path: None,
        }
    }
}

/// The rounded flat (m, ≤ 0) at arc coordinate `s_m`: `−(d/2)(1 + cos(2π u/L))` for
/// `|u| ≤ L/2`, `u` the periodic distance from the centre `centre_m`, else 0
/// (parameters.md §9, Zhai's form written about the centre).
pub fn rounded_flat_m(
    s_m: f64,
    circumference_m: f64,
    length_m: f64,
    depth_m: f64,
    centre_m: f64,
) -> f64 {
    let c = circumference_m;
    let u = (s_m - centre_m + 0.5 * c).rem_euclid(c) - 0.5 * c;
    if u.abs() <= 0.5 * length_m {
        -0.5 * depth_m * (1.0 + (2.0 * PI * u / length_m).cos())
    } else {
        0.0
    }
}

/// Assumed levels (dB re 1 µm, rms) of orders 17..=24 of [`InitialWheel::paper_figure5`].
pub const PAPER_FIGURE5_LEVELS_DB: [(usize, f64); 8] = [
    (17, 22.0),
    (18, 26.0),
    (19, 28.0),
    (20, 25.0),
    (21, 21.0),
    (22, 20.0),
    (23, 24.0),
    (24, 23.0),
];

impl InitialWheel {
    /// A perfectly round wheel.
    pub fn round() -> Self {
        InitialWheel {
            kind: InitialKind::Round,
            ..Default::default()
        }
    }

    /// A rounded flat of `length_m` and `depth_mm` centred at `position_m`.
    pub fn flat(length_m: f64, depth_mm: f64, position_m: f64) -> Self {
        InitialWheel {
            kind: InitialKind::Flat,
            length_m,
            depth_mm,
            position_m,
            ..Default::default()
        }
    }

    /// A sum of harmonics.
    pub fn harmonics(harmonics: Vec<Harmonic>) -> Self {
        InitialWheel {
            kind: InitialKind::Harmonics,
            harmonics,
            ..Default::default()
        }
    }

    /// A stand-in for the severe 17th–24th order polygon of seed Figure 5 (an ASSUMED input,
    /// not a result, and not digitised from the figure, which the seed text does not tabulate).
    ///
    /// The seed says only "severe wheel polygonal wear with obvious 17th–24th harmonic orders";
    /// its Figure 19 quotes 25 dB re 1 µm for a regrown 16th–20th order polygon and Figure 1
    /// (field) shows 17th–19th and 23rd–25th humps. Assumed here: orders 17..=24 only, with the
    /// two-hump levels [`PAPER_FIGURE5_LEVELS_DB`] (20–28 dB re 1 µm rms, peak at order 19,
    /// second hump at 23), amplitude `A = √2·10^(L/20)` µm (14–36 µm), and phases on the golden
    /// angle, `φ_n = n · 137.507764° (mod 360)`, so that the harmonics do not add up coherently
    /// (peak-to-peak 0.35 mm, rms 46.7 µm: the order of the "severe" polygons the seed cites).
    pub fn paper_figure5() -> Self {
        let harmonics = PAPER_FIGURE5_LEVELS_DB
            .iter()
            .map(|&(order, level)| Harmonic {
                order,
                amplitude_um: std::f64::consts::SQRT_2 * 10f64.powf(level / 20.0),
                phase_deg: (order as f64 * 137.507764).rem_euclid(360.0),
            })
            .collect();
        Self::harmonics(harmonics)
    }

    /// Check the fields used by `kind` (keys relative to `[wheel.initial]`).
    pub fn validate(&self) -> Result<(), ParamError> {
        match self.kind {
            InitialKind::Round => Ok(()),
            InitialKind::Flat => {
                check_range("length_m", self.length_m, 0.001, 1.0)?;
                check_range("depth_mm", self.depth_mm, 0.0, 10.0)?;
                if !self.position_m.is_finite() {
                    return Err(ParamError::new(
                        "position_m",
                        self.position_m,
                        "a finite value",
                    ));
                }
                Ok(())
            }
            InitialKind::Harmonics => {
                if self.harmonics.is_empty() {
                    return Err(ParamError::new(
                        "harmonics",
                        "[]",
                        "at least one {order, amplitude_um, phase_deg} with kind = \"harmonics\"",
                    ));
                }
                for (i, h) in self.harmonics.iter().enumerate() {
                    if h.order < 1 {
                        return Err(ParamError::new(
                            format!("harmonics[{i}].order"),
                            h.order,
                            ">= 1",
                        ));
                    }
                    check_range(
                        &format!("harmonics[{i}].amplitude_um"),
                        h.amplitude_um,
                        0.0,
                        1e4,
                    )?;
                    if !h.phase_deg.is_finite() {
                        return Err(ParamError::new(
                            format!("harmonics[{i}].phase_deg"),
                            h.phase_deg,
                            "a finite value",
                        ));
                    }
                }
                Ok(())
            }
            InitialKind::File => match &self.path {
                Some(p) if !p.trim().is_empty() => Ok(()),
                _ => Err(ParamError::new(
                    "path",
                    "(none)",
                    "a polygon file path with kind = \"file\"",
                )),
            },
        }
    }

    /// Build the polygon on `n_points` grid points of a wheel of circumference `circumference_m`.
    ///
    /// For `kind = "file"`, `read(path)` returns the file's text (the caller resolves the path);
    /// the file is parsed with [`parse_polygon_csv`] and resampled onto the grid by periodic cubic
    /// spline. Errors: parameters (keys relative to `[wheel.initial]`), unreadable or bad file
    /// (file, line, column), harmonic order not below half the grid.
    pub fn build(
        &self,
        circumference_m: f64,
        n_points: usize,
        read: &mut dyn FnMut(&str) -> Result<String, String>,
    ) -> Result<WheelPolygon, WheelBuildError> {
        self.validate()?;
        let c = circumference_m;
        match self.kind {
            InitialKind::Round => Ok(WheelPolygon::round(c, n_points)?),
            InitialKind::Flat => {
                if self.length_m >= c {
                    return Err(ParamError::new(
                        "length_m",
                        self.length_m,
                        format!("< the circumference {c} m"),
                    )
                    .into());
                }
                let d = self.depth_mm * 1e-3;
                Ok(WheelPolygon::from_fn(c, n_points, |s| {
                    rounded_flat_m(s, c, self.length_m, d, self.position_m)
                })?)
            }
            InitialKind::Harmonics => {
                for (i, h) in self.harmonics.iter().enumerate() {
                    if 2 * h.order >= n_points {
                        return Err(ParamError::new(
                            format!("harmonics[{i}].order"),
                            h.order,
                            format!(
                                "1 ..= {} (below half of grid_points = {n_points})",
                                (n_points - 1) / 2
                            ),
                        )
                        .into());
                    }
                }
                Ok(WheelPolygon::from_fn(c, n_points, |s| {
                    self.harmonics
                        .iter()
                        .map(|h| {
                            h.amplitude_um
                                * 1e-6
                                * (2.0 * PI * h.order as f64 * s / c + h.phase_deg.to_radians())
                                    .cos()
                        })
                        .sum()
                })?)
            }
            InitialKind::File => {
                let path = self.path.as_deref().unwrap_or_default();
                let text = read(path).map_err(|message| WheelBuildError::Read {
                    path: path.to_string(),
                    message,
                })?;
                let m = parse_polygon_csv(&text, path, c)?;
                Ok(m.to_polygon(n_points)?)
            }
        }
    }
}

/// One per-wheel override (`[[wheel.per_wheel]]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerWheelInitial {
    /// Wheelset, 1 ..= number of wheelsets, numbered from the front.
    pub wheelset: usize,
    /// Side; omitted = both wheels of the wheelset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side: Option<Side>,
    /// The out-of-roundness of that wheel (or wheels).
    #[serde(default)]
    pub initial: InitialWheel,
}

/// Scenario section `[wheel]`: grid and initial out-of-roundness of every wheel.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WheelParams {
    /// Grid points per revolution (default 4096, see [`DEFAULT_GRID_POINTS`]), 64 ..= 2^20.
    pub grid_points: usize,
    /// Common initial out-of-roundness (default: the seed's 0.15 m × 0.1 mm flat).
    pub initial: InitialWheel,
    /// Per-wheel overrides; a later entry overrides an earlier one (default none).
    pub per_wheel: Vec<PerWheelInitial>,
}

impl Default for WheelParams {
    fn default() -> Self {
        WheelParams {
            grid_points: DEFAULT_GRID_POINTS,
            initial: InitialWheel::default(),
            per_wheel: Vec::new(),
        }
    }
}

/// Index of a wheel in the per-wheel vectors of this crate: `2·(wheelset − 1) + side`
/// (left 0, right 1), so the order is 1l, 1r, 2l, 2r, … (`wheelset` is 1-based).
pub fn wheel_index(wheelset: usize, side: Side) -> usize {
    2 * (wheelset.saturating_sub(1)) + side.index()
}

/// Name of wheel `index` as in CONTRACT.md channel names: `1l`, `1r`, `2l`, …
pub fn wheel_name(index: usize) -> String {
    let side = if index % 2 == 0 { 'l' } else { 'r' };
    format!("{}{side}", index / 2 + 1)
}

impl WheelParams {
    /// Check ranges (keys relative to `[wheel]`).
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(MIN_GRID_POINTS..=MAX_GRID_POINTS).contains(&self.grid_points) {
            return Err(ParamError::new(
                "grid_points",
                self.grid_points,
                format!("{MIN_GRID_POINTS} ..= {MAX_GRID_POINTS}"),
            ));
        }
        self.initial.validate().map_err(|e| e.prefixed("initial"))?;
        for (i, p) in self.per_wheel.iter().enumerate() {
            if p.wheelset < 1 {
                return Err(ParamError::new(
                    format!("per_wheel[{i}].wheelset"),
                    p.wheelset,
                    ">= 1",
                ));
            }
            p.initial
                .validate()
                .map_err(|e| e.prefixed(&format!("per_wheel[{i}].initial")))?;
        }
        Ok(())
    }

    /// The initial out-of-roundness of wheel `(wheelset, side)` (1-based wheelset): the last
    /// matching per-wheel entry, else the common one.
    pub fn initial_for(&self, wheelset: usize, side: Side) -> &InitialWheel {
        self.per_wheel
            .iter()
            .rev()
            .find(|p| p.wheelset == wheelset && p.side.is_none_or(|s| s == side))
            .map(|p| &p.initial)
            .unwrap_or(&self.initial)
    }

    /// Build the polygons of all `2·n_wheelsets` wheels, in [`wheel_index`] order.
    ///
    /// `read(path)` returns a polygon file's text (called once per wheel using a file).
    /// Errors: as [`InitialWheel::build`], keys prefixed (`initial.` or `per_wheel[i].initial.`);
    /// a per-wheel entry naming a wheelset beyond `n_wheelsets`.
    pub fn build(
        &self,
        n_wheelsets: usize,
        circumference_m: f64,
        read: &mut dyn FnMut(&str) -> Result<String, String>,
    ) -> Result<Vec<WheelPolygon>, WheelBuildError> {
        self.validate()?;
        for (i, p) in self.per_wheel.iter().enumerate() {
            if p.wheelset > n_wheelsets {
                return Err(ParamError::new(
                    format!("per_wheel[{i}].wheelset"),
                    p.wheelset,
                    format!("1 ..= {n_wheelsets}"),
                )
                .into());
            }
        }
        let mut out = Vec::with_capacity(2 * n_wheelsets);
        for ws in 1..=n_wheelsets {
            for side in Side::BOTH {
                let init = self.initial_for(ws, side);
                let prefix = match self
                    .per_wheel
                    .iter()
                    .rposition(|p| p.wheelset == ws && p.side.is_none_or(|s| s == side))
                {
                    Some(i) => format!("per_wheel[{i}].initial"),
                    None => "initial".to_string(),
                };
                let p = init
                    .build(circumference_m, self.grid_points, read)
                    .map_err(|e| match e {
                        WheelBuildError::Param(p) => WheelBuildError::Param(p.prefixed(&prefix)),
                        other => other,
                    })?;
                out.push(p);
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_files(_: &str) -> Result<String, String> {
        Err("no files here".into())
    }

    #[test]
    fn flat_shape_and_sign() {
        let c = 3.927;
        let w = InitialWheel::default()
            .build(c, 4096, &mut no_files)
            .unwrap();
        // deepest point −d at the centre s = 0, zero outside the flat, C¹ at the ends
        assert!((w.samples_m()[0] + 1e-4).abs() < 1e-18);
        assert!(w.radius_deviation_m(0.2).abs() < 1e-15 * 1e-4); // spline ringing only
        assert!((w.radius_deviation_m(0.0375) + 0.5e-4).abs() < 1e-9);
        assert!((w.peak_to_peak_m() - 1e-4).abs() < 1e-18);
        let shifted = InitialWheel::flat(0.15, 0.1, 1.0)
            .build(c, 4096, &mut no_files)
            .unwrap();
        assert!((shifted.radius_deviation_m(1.0) + 1e-4).abs() < 1e-8);
    }

    #[test]
    fn toml_shape_per_wheel_overrides() {
        let t = r#"
            grid_points = 1024
            [initial]
            kind = "round"
            [[per_wheel]]
            wheelset = 2
            side = "left"
            [per_wheel.initial]
            kind = "harmonics"
            harmonics = [{order = 18, amplitude_um = 20.0}]
            [[per_wheel]]
            wheelset = 3
            [per_wheel.initial]
            kind = "file"
            path = "p.csv"
        "#;
        let p: WheelParams = toml::from_str(t).unwrap();
        let mut read = |path: &str| -> Result<String, String> {
            assert_eq!(path, "p.csv");
            let mut s = String::from("angle_deg,radius_deviation_um\n");
            for i in 0..72 {
                s.push_str(&format!(
                    "{},{}\n",
                    i * 5,
                    10.0 * (3.0 * (i * 5) as f64).to_radians().cos()
                ));
            }
            Ok(s)
        };
        let w = p.build(4, 3.927, &mut read).unwrap();
        assert_eq!(w.len(), 8);
        assert_eq!(w[wheel_index(1, Side::Left)].peak_to_peak_m(), 0.0);
        assert!((w[wheel_index(2, Side::Left)].samples_m()[0] - 20e-6).abs() < 1e-18);
        assert_eq!(w[wheel_index(2, Side::Right)].peak_to_peak_m(), 0.0);
        assert!((w[wheel_index(3, Side::Right)].samples_m()[0] - 10e-6).abs() < 1e-15);
        assert_eq!(wheel_name(5), "3r");
        // unknown keys are errors
        assert!(
            toml::from_str::<WheelParams>("[initial]\nkind = \"flat\"\nlenght_m = 0.1\n").is_err()
        );
        // range errors carry the key path
        let bad: WheelParams =
            toml::from_str("[initial]\nkind = \"flat\"\ndepth_mm = -1.0\n").unwrap();
        assert_eq!(bad.validate().unwrap_err().key, "initial.depth_mm");
        let bad: WheelParams = toml::from_str("[[per_wheel]]\nwheelset = 9\n").unwrap();
        let e = bad.build(4, 3.927, &mut no_files).unwrap_err().to_string();
        assert!(e.contains("per_wheel[0].wheelset"), "{e}");
        let fe = InitialWheel {
            kind: InitialKind::File,
            path: Some("x.csv".into()),
            ..Default::default()
        };
        assert!(fe
            .build(3.927, 1024, &mut no_files)
            .unwrap_err()
            .to_string()
            .contains("x.csv"));
        // the default round-trips through TOML
        let d = WheelParams::default();
        let back: WheelParams = toml::from_str(&toml::to_string(&d).unwrap()).unwrap();
        assert_eq!(back, d);
    }

    #[test]
    fn paper_figure5_is_orders_17_to_24() {
        let w = InitialWheel::paper_figure5()
            .build(3.927, 4096, &mut no_files)
            .unwrap();
        let sp = crate::spectrum::spectrum(&w, 40).unwrap();
        let lv = sp.level_db();
        for &(n, l) in &PAPER_FIGURE5_LEVELS_DB {
            assert!((lv[n - 1] - l).abs() < 1e-9);
        }
        assert!(lv[15] < -90.0 && lv[24] < -90.0);
        // peak to peak between the analytic bounds of a sum of harmonics of amplitudes
        // A_n = √2·10^(L_n/20) µm: at most 2 Σ A_n (all in phase), at least the rms
        // √(Σ A_n²/2) (max − min ≥ max |x| ≥ rms for a zero-mean signal)
        let amp: Vec<f64> = PAPER_FIGURE5_LEVELS_DB
            .iter()
            .map(|&(_, l)| std::f64::consts::SQRT_2 * 10f64.powf(l / 20.0))
            .collect();
        let upper = 2.0 * amp.iter().sum::<f64>();
        let rms = (amp.iter().map(|a| a * a).sum::<f64>() / 2.0).sqrt();
        let pp = w.peak_to_peak_m() * 1e6;
        assert!(
            pp <= upper * (1.0 + 1e-9) && pp >= rms,
            "{pp} not in [{rms}, {upper}]"
        );
        assert!(
            (w.rms_m() * 1e6 / rms - 1.0).abs() < 1e-9,
            "rms {}",
            w.rms_m() * 1e6
        );
    }
}
