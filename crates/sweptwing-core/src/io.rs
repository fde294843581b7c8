//! Case files: TOML in and out, with errors that name the file, line and key.

use crate::case::{Case, DETERMINED_BY_DIMENSIONAL, DETERMINED_RULE, PRESETS};
use crate::error::Error;
use std::io::Read;
use std::path::Path;
use std::string::String;

/// Largest case file read, in bytes: a complete case (every key) is under 1 KiB of TOML, so
/// 1 MiB leaves a thousandfold margin for comments while refusing endless inputs (`/dev/zero`)
/// before they exhaust memory.
pub const MAX_CASE_FILE_BYTES: u64 = 1 << 20;

/// Why a case could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// Neither a built-in name nor an existing file.
    #[error("no such case file or preset `{0}`: give a built-in case ({list}) or a TOML file", list = PRESETS.join(", "))]
    Unknown(String),
    /// The path names a directory.
    #[error("{0}: is a directory, not a case file")]
    Directory(String),
    /// The file is larger than [`MAX_CASE_FILE_BYTES`].
    #[error("{0}: larger than the 1 MiB cap for case files")]
    TooLarge(String),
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

    /// The case as complete TOML (every key; with `[wing.dimensional]`, every key but those it
    /// determines).
    pub fn to_toml(&self) -> String {
        let text = toml::to_string(self).expect("a case always serialises to TOML");
        if self.wing.dimensional.is_none() {
            return text;
        }
        let mut out = String::with_capacity(text.len());
        let mut offset = 0;
        for line in text.split_inclusive('\n') {
            let determined = key_at(&text, offset).is_some_and(|k| DETERMINED_BY_DIMENSIONAL.contains(&k.as_str()));
            offset += line.len();
            if !determined {
                out.push_str(line);
            }
        }
        // A table left with no keys (`[reference]`) is dropped with the blank line before it.
        out.replace("\n\n[reference]\n", "\n").trim_end().to_string() + "\n"
    }
}

/// A key that `[wing.dimensional]` determines, given beside it: the error at its line.
fn determined_key_given(text: &str, path: &str) -> Result<(), CaseError> {
    let Ok(table) = text.parse::<toml::Table>() else { return Ok(()) };
    let has = |t: &str, k: &str| table.get(t).and_then(|v| v.as_table()).is_some_and(|t| t.contains_key(k));
    if !table.get("wing").and_then(|w| w.as_table()).is_some_and(|w| w.contains_key("dimensional")) {
        return Ok(());
    }
    for key in DETERMINED_BY_DIMENSIONAL {
        let (t, k) = key.split_once('.').expect("table.key");
        if has(t, k) {
            let mut offset = 0;
            let mut at = (1, 1);
            for line in text.split_inclusive('\n') {
                if key_at(text, offset).as_deref() == Some(key) {
                    at = line_column(text, offset);
                    break;
                }
                offset += line.len();
            }
            return Err(CaseError::Parse {
                path: path.into(),
                line: at.0,
                column: at.1,
                message: std::format!("{key}: {DETERMINED_RULE}"),
            });
        }
    }
    Ok(())
}

fn parse(text: &str, path: &str) -> Result<Case, CaseError> {
    let mut case: Case = toml::from_str(text).map_err(|e| {
        let (line, column) = match e.span() {
            Some(span) => line_column(text, span.start),
            None => (1, 1),
        };
        let message = e.message().replace('\n', " ");
        let message = match e.span().and_then(|span| key_at(text, span.start)) {
            Some(key) if !message.contains(&key) => format!("{key}: {message}"),
            _ => message,
        };
        CaseError::Parse { path: path.into(), line, column, message }
    })?;
    determined_key_given(text, path)?;
    case.rederive();
    case.validate().map_err(|source| CaseError::Invalid { path: path.into(), source })?;
    Ok(case)
}

/// The dotted key an error's position lies on: the last table header before it, and the key
/// of its line (`springs.pitch.kind`), or the table alone on a header line (`springs.pitch`).
fn key_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line = text[start..].split('\n').next().unwrap_or("").trim();
    let header = |l: &str| {
        let l = l.trim();
        (l.starts_with('[') && !l.starts_with("[["))
            .then(|| l.trim_matches(|c| c == '[' || c == ']').trim().to_string())
    };
    if let Some(table) = header(line) {
        return Some(table);
    }
    let key = line.split('=').next().map(str::trim).filter(|k| !k.is_empty() && !k.starts_with('#'))?;
    let table = text[..start].lines().rev().find_map(header);
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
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
    if path.is_dir() {
        return Err(CaseError::Directory(name_or_path.into()));
    }
    let file =
        std::fs::File::open(path).map_err(|e| CaseError::Read { path: name_or_path.into(), reason: e.to_string() })?;
    read_case(file, name_or_path)
}

/// A case from TOML read from `reader` (a file, or stdin for `--case -`), at most
/// [`MAX_CASE_FILE_BYTES`]; `name` names the source in errors.
pub fn read_case(reader: impl Read, name: &str) -> Result<Case, CaseError> {
    let read_error = |e: std::io::Error| CaseError::Read { path: name.into(), reason: e.to_string() };
    // One byte past the cap tells a file at the cap from a larger one (or an endless device).
    let mut bytes = std::vec::Vec::new();
    reader.take(MAX_CASE_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(read_error)?;
    if bytes.len() as u64 > MAX_CASE_FILE_BYTES {
        return Err(CaseError::TooLarge(name.into()));
    }
    let text = String::from_utf8(bytes).map_err(|e| CaseError::Read {
        path: name.into(),
        reason: format!("not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()),
    })?;
    parse(&text, name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endless_and_oversized_files_are_refused_at_the_cap() {
        #[cfg(unix)]
        {
            let msg = load_case("/dev/zero").unwrap_err().to_string();
            assert!(msg.contains("larger than the 1 MiB cap for case files"), "{msg}");
        }
        assert_eq!(MAX_CASE_FILE_BYTES, 1 << 20, "the message says 1 MiB");
        let dir = std::env::temp_dir().join(format!("sweptwing-io-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // A valid case padded with comments to just over the cap, and to exactly the cap.
        let case = Case::lee_1997().to_toml();
        let pad = |to: u64| {
            let mut t = case.clone();
            while (t.len() as u64) < to {
                t.push_str("\n# padding");
            }
            t.truncate(to as usize);
            t
        };
        let big = dir.join("big.toml");
        std::fs::write(&big, pad(MAX_CASE_FILE_BYTES + 1)).unwrap();
        assert!(matches!(load_case(big.to_str().unwrap()), Err(CaseError::TooLarge(_))));
        let at_cap = dir.join("at-cap.toml");
        let mut text = pad(MAX_CASE_FILE_BYTES - 1);
        text.push('\n');
        std::fs::write(&at_cap, &text).unwrap();
        assert_eq!(load_case(at_cap.to_str().unwrap()).unwrap(), Case::lee_1997());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn directories_and_missing_files_say_what_they_are() {
        let dir = std::env::temp_dir();
        let msg = load_case(dir.to_str().unwrap()).unwrap_err().to_string();
        assert!(msg.contains("is a directory, not a case file"), "{msg}");
        let msg = load_case("no/such/case.toml").unwrap_err().to_string();
        assert!(msg.contains("no such case file or preset") && msg.contains("no/such/case.toml"), "{msg}");
    }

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

    /// Every bad spring table gets one line that names the key: an unknown kind, a negative
    /// width, a key the kind does not use, a cubic γ beside a piecewise law, a missing kind.
    #[test]
    fn bad_spring_tables_name_the_key() {
        let bad = [
            ("[springs.pitch]\nkind = \"freeplay\"\n", "springs.pitch.kind"),
            (
                "[springs]\ngamma_alpha = 0\n[springs.pitch]\nkind = \"piecewise\"\ngap_width_deg = -0.5\n",
                "springs.pitch.gap_width_deg",
            ),
            ("[springs.pitch]\nkind = \"piecewise\"\ngap_width_deg = 0.5\n", "springs.gamma_alpha"),
            ("[springs.pitch]\nkind = \"cubic\"\ngap_width_deg = 0.5\n", "springs.pitch.gap_width_deg"),
            ("[springs.pitch]\ngap_width_deg = 0.5\n", "springs.pitch: missing field `kind`"),
            ("[springs.plunge]\nkind = \"polynomial\"\ngap = 1\n", "springs.plunge.gap"),
            ("[springs.plunge]\nkind = \"piecewise\"\ngap_width_deg = 1\n", "springs.plunge.gap_width_deg"),
            ("[springs.plunge]\nkind = \"cubic\"\ngamma5 = 1\n", "springs.plunge.gamma5"),
            (
                "[springs.pitch]\nkind = \"piecewise\"\ngap_width_deg = 0.5\ninner_ratio = -1\n[springs]\n",
                "springs.pitch.inner_ratio",
            ),
        ];
        for (text, key) in bad {
            let msg = Case::from_toml_str(text).unwrap_err().to_string();
            assert!(msg.contains(key) && !msg.contains('\n'), "{text:?}: {msg}");
        }
    }

    /// A spring table states only the keys of its kind, an omitted start centres the gap, and
    /// the preset's table reads back as the preset.
    #[test]
    fn spring_tables_read_and_write() {
        let c = Case::from_toml_str(
            "[springs]\ngamma_alpha = 0\n[springs.pitch]\nkind = \"piecewise\"\ngap_width_deg = 0.5\n",
        )
        .unwrap();
        let fp = Case::lee_1997_freeplay();
        assert_eq!(c.springs.pitch, fp.springs.pitch);
        let text = Case::lee_1997_freeplay().to_toml();
        assert!(
            text.contains("[springs.pitch]\nkind = \"piecewise\"")
                && !text.contains("gamma5")
                && !text.contains("[springs.plunge]"),
            "{text}"
        );
        let poly = Case::from_toml_str("[springs.pitch]\nkind = \"polynomial\"\ngamma5 = -4\n").unwrap();
        assert_eq!((poly.springs.pitch.gamma5, poly.springs.gamma_alpha), (-4.0, 3.0));
        assert!(!poly.to_toml().contains("gap_"));
    }
}
