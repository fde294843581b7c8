//! Case files: TOML in and out, with errors that name the file, line and key.

use crate::case::{Case, PRESETS};
use crate::error::Error;
use std::path::Path;
use std::string::String;

/// Why a case could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// Neither a built-in name nor a readable file.
    #[error("unknown case `{0}`: give a built-in case ({list}) or a TOML file", list = PRESETS.join(", "))]
    Unknown(String),
    /// The file could not be read.
    #[error("{path}: cannot read: {reason}")]
    Read {
        /// The file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The file is not valid TOML for a case (syntax, wrong type, unknown key).
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        /// The file (or `<string>`).
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong, on one line.
        message: String,
    },
    /// The values parse but are outside their physical ranges.
    #[error("{path}: {source}")]
    Invalid {
        /// The file (or the preset's name).
        path: String,
        /// The field and its allowed range.
        source: Error,
    },
}

impl Case {
    /// Parses a case from TOML text; omitted keys take the `eken-kaya-2015` values, unknown
    /// keys are errors. The result is validated.
    pub fn from_toml_str(text: &str) -> Result<Case, CaseError> {
        parse(text, "<string>")
    }

    /// The case as complete TOML (every key).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a case always serialises to TOML")
    }
}

fn parse(text: &str, path: &str) -> Result<Case, CaseError> {
    let case: Case = toml::from_str(text).map_err(|e| {
        let (line, column) = match e.span() {
            Some(span) => line_column(text, span.start),
            None => (1, 1),
        };
        CaseError::Parse { path: path.into(), line, column, message: e.message().replace('\n', " ") }
    })?;
    case.validate().map_err(|source| CaseError::Invalid { path: path.into(), source })?;
    Ok(case)
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// A case by built-in name or TOML file path.
pub fn load_case(name_or_path: &str) -> Result<Case, CaseError> {
    if let Some(case) = Case::preset(name_or_path) {
        return Ok(case);
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        return Err(CaseError::Unknown(name_or_path.into()));
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| CaseError::Read { path: name_or_path.into(), reason: e.to_string() })?;
    parse(&text, name_or_path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_round_trip_through_toml() {
        for name in PRESETS {
            let case = Case::preset(name).unwrap();
            let text = case.to_toml();
            assert_eq!(Case::from_toml_str(&text).unwrap(), case, "{name}:\n{text}");
        }
    }

    #[test]
    fn omitted_keys_take_eken_kaya_values() {
        let case = Case::from_toml_str("[wing]\nsweep_deg = 30\n").unwrap();
        let mut want = Case::eken_kaya_2015();
        want.wing.sweep_deg = 30.0;
        assert_eq!(case, want);
    }

    #[test]
    fn unknown_key_names_line_and_key() {
        let err = Case::from_toml_str("[section]\nmu = 20\nmass = 3\n").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains(":3:") && msg.contains("mass"), "{msg}");
        assert!(!msg.contains('\n'));
    }

    #[test]
    fn bad_value_names_field() {
        let msg = Case::from_toml_str("[section]\nmu = -1\n").unwrap_err().to_string();
        assert!(msg.contains("section.mu"), "{msg}");
        let msg = Case::from_toml_str("[aero]\nlift_slope = \"4d\"\n").unwrap_err().to_string();
        assert!(msg.contains("4d"), "{msg}");
        let msg = Case::from_toml_str("[reference]\nb_omega_alpha = \"none\"\n").unwrap();
        assert_eq!(msg.reference.b_omega_alpha, None);
    }
}
