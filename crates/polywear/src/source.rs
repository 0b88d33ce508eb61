//! Finding a scenario by path or preset name and reading it with overrides.

use crate::error::ScenarioError;
use crate::load::{find_key_line, load_with_overrides, Origin};
use crate::presets;
use crate::scenario::Scenario;
use std::path::Path;

/// A scenario read, overridden and validated, with its origin.
#[derive(Clone, Debug)]
pub struct LoadedScenario {
    /// The scenario with every default filled in.
    pub scenario: Scenario,
    /// Where it came from.
    pub origin: Origin,
    /// Folder that relative paths in the scenario (profile and polygon files) refer to.
    pub base_dir: std::path::PathBuf,
}

/// Read `spec` (a path to a TOML file, or a preset name), apply the `--set` overrides and
/// validate. Every error names the file, the line where there is one, and the key.
pub fn load_scenario(spec: &str, overrides: &[String]) -> Result<LoadedScenario, ScenarioError> {
    let path = Path::new(spec);
    let (origin, text, base_dir) = if path.is_file() {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ScenarioError::new(spec, format!("cannot read: {e}")))?;
        let base = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| ".".into());
        (Origin::File(spec.to_string()), text, base)
    } else if let Some(p) = presets::find(spec) {
        (Origin::Preset(p.name.to_string()), p.text(), ".".into())
    } else {
        let names = presets::PRESETS.iter().map(|p| p.name);
        let mut msg = if path.is_dir() {
            "a folder, not a scenario file (give the TOML file itself, or a preset name)"
                .to_string()
        } else if path.extension().is_some() || spec.contains('/') {
            "no such file".to_string()
        } else {
            "no scenario file or preset of this name".to_string()
        };
        let near = crate::error::closest_all(spec, names);
        if !near.is_empty() {
            let list: Vec<String> = near.iter().map(|n| format!("`{n}`")).collect();
            let what = if near.len() == 1 {
                "the preset"
            } else {
                "one of the presets"
            };
            msg.push_str(&format!(" (did you mean {what} {}?)", list.join(", ")));
        }
        msg.push_str("; `polywear preset list` prints the presets");
        return Err(ScenarioError::new(spec, msg));
    };
    let (scenario, merged): (Scenario, String) = load_with_overrides(&origin, &text, overrides)?;
    scenario.validate().map_err(|e| {
        let from_override = overrides
            .iter()
            .any(|o| o.split('=').next().map(str::trim) == Some(e.key.as_str()));
        let (source, line) = if from_override {
            ("--set".to_string(), None)
        } else {
            (origin.label(), find_key_line(&text, &e.key))
        };
        let _ = merged;
        ScenarioError::new(
            source,
            format!("value {} is out of range: allowed {}", e.value, e.allowed),
        )
        .with_key(e.key.clone())
        .with_line(line)
    })?;
    Ok(LoadedScenario {
        scenario,
        origin,
        base_dir,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_loads_and_validates() {
        for p in presets::PRESETS {
            let l = load_scenario(p.name, &[]).unwrap_or_else(|e| panic!("{}: {e}", p.name));
            assert_eq!(l.scenario.name, p.name);
        }
    }

    #[test]
    fn resolved_toml_round_trips() {
        let l = load_scenario("paper-flat-model-iii", &[]).unwrap();
        let text = l.scenario.to_toml();
        let back: Scenario = crate::load::from_text("resolved", &text).unwrap();
        assert_eq!(back, l.scenario);
    }

    #[test]
    fn out_of_range_value_names_key_and_line() {
        let d = std::env::temp_dir().join(format!("pw-src-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let f = d.join("s.toml");
        std::fs::write(&f, "name = \"x\"\n\n[operation]\nspeed_kmh = -5.0\n").unwrap();
        let e = load_scenario(f.to_str().unwrap(), &[]).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("operation.speed_kmh"), "{e}");
        assert_eq!(e.line, Some(4), "{e}");
        let e =
            load_scenario("paper-flat-model-iii", &["operation.friction=2.0".into()]).unwrap_err();
        assert_eq!(e.source, "--set", "{e}");
    }

    #[test]
    fn unknown_preset_suggests() {
        let e = load_scenario("paper-flat-model-3", &[]).unwrap_err();
        assert!(e.message.contains("did you mean"), "{e}");
    }
}
