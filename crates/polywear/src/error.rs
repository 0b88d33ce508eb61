//! Errors of the scenario layer: every bad input names the file, the line where there is
//! one, the key and what is allowed.

use std::fmt;

/// A scenario that cannot be used (the CLI maps it to exit code 2).
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// The file (or `preset NAME`, or `--set`) the problem is in.
    pub source: String,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// The dotted key, where known.
    pub key: Option<String>,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl ScenarioError {
    /// A new error in `source`.
    pub fn new(source: impl Into<String>, message: impl Into<String>) -> Self {
        ScenarioError {
            source: source.into(),
            line: None,
            key: None,
            message: message.into(),
        }
    }
    /// With the key.
    pub fn with_key(mut self, key: impl Into<String>) -> Self {
        self.key = Some(key.into());
        self
    }
    /// With the line.
    pub fn with_line(mut self, line: Option<usize>) -> Self {
        self.line = line;
        self
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        if let Some(k) = &self.key {
            write!(f, ": key `{k}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for ScenarioError {}

/// Levenshtein edit distance (for "did you mean" suggestions).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The candidate closest to `word`, if it is close enough to be a plausible typo (the first
/// of [`closest_all`]).
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    closest_all(word, candidates).into_iter().next()
}

/// Every candidate at the smallest edit distance from `word` (ties all listed, in the
/// candidates' order), within the same limit as [`closest`].
pub fn closest_all<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let scored: Vec<(usize, &str)> = candidates
        .into_iter()
        .map(|c| (edit_distance(word, c), c))
        .filter(|(d, c)| *d <= (c.len().max(word.len()) / 2).max(2))
        .collect();
    let best = scored.iter().map(|(d, _)| *d).min();
    scored
        .into_iter()
        .filter(|(d, _)| Some(*d) == best)
        .map(|(_, c)| c)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn suggestions_list_every_tie() {
        assert_eq!(
            closest_all(
                "paper-flat-modeliii",
                [
                    "paper-flat-model-i",
                    "paper-flat-model-ii",
                    "paper-flat-model-iii"
                ]
            ),
            vec!["paper-flat-model-ii", "paper-flat-model-iii"]
        );
        assert!(closest_all("zzzzzzzz", ["speed_kmh", "friction"]).is_empty());
    }
    #[test]
    fn suggestions() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(
            closest("speedkmh", ["speed_kmh", "friction"]),
            Some("speed_kmh")
        );
        assert_eq!(closest("zzzzzzzz", ["speed_kmh", "friction"]), None);
    }
}
