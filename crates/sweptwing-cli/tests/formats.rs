//! JSON and CSV carry the same columns in the same order, and CSV reads back through a CSV
//! reader (quoted fields included).

use std::process::Command;

/// Commands with JSON output, each cheap; `--format` is appended.
const COMMANDS: &[&[&str]] = &[
    &["cases"],
    &["case", "show", "goland", "--derived"],
    &["flutter", "--sweep-deg", "30"],
    &["flutter-sweep", "--sweep-deg", "0:60:30"],
    &["flutter-sweep", "--table2"],
    &["flutter-modes", "--max-modes", "2"],
    &["vg", "--speeds", "1:5:5"],
    &["simulate", "--speed-ratio", "1.2", "--tau-end", "5"],
    &["lco", "--sweep-deg", "30", "--speed-ratio", "1.2"],
    &["lco", "--speed-ratio", "1.1", "--lyapunov"],
    &["equilibria", "--speed-ratio", "1.5"],
    &["hb", "--speed-ratio", "1.2", "--harmonics", "5"],
    &["branch", "--to", "1.5", "--no-stability"],
    &["jumps", "--sweep-deg", "60", "--to", "2", "--step", "0.05"],
    &["bifurcation", "--sweep-deg", "60", "--from", "1", "--to", "1.5", "--points", "3"],
    &["atlas", "--param", "sweep_deg=0:60:60", "--speed-ratio", "1.2"],
    &["atlas", "--param", "sweep_deg=0:60:60", "--speed-ratio", "1.2", "--stability"],
    &["curves", "--param", "sweep_deg=50:60", "--seeds", "2", "--max-points", "10", "--harmonics", "5"],
];

fn run(args: &[&str], format: &str) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_sweptwing")).args(args).args(["--format", format]).output().unwrap();
    assert!(o.status.success(), "{args:?} --format {format}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// The keys of a JSON object, or of the first object of an array, in the order written.
fn json_keys(text: &str) -> Vec<String> {
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    let object = match &v {
        serde_json::Value::Array(a) => {
            a.first().expect("at least one row (make the command give one)").as_object().unwrap()
        }
        serde_json::Value::Object(o) => o,
        other => panic!("not an object: {other}"),
    };
    object.keys().cloned().collect()
}

fn csv_header(text: &str) -> Vec<String> {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    r.headers().unwrap().iter().map(str::to_string).collect()
}

#[test]
fn json_keys_follow_the_csv_column_order() {
    for args in COMMANDS {
        let keys = json_keys(&run(args, "json"));
        let header = csv_header(&run(args, "csv"));
        assert!(!keys.is_empty(), "{args:?}");
        assert_eq!(keys, header, "{args:?}: JSON keys against the CSV header");
    }
}

#[test]
fn csv_rows_read_back_as_the_json_values() {
    // The presets' descriptions hold commas ("Patil, Hodges & Cesnik (2001) ..."): quoted in CSV.
    let json: serde_json::Value = serde_json::from_str(&run(&["cases"], "json")).unwrap();
    let csv_text = run(&["cases"], "csv");
    let mut r = csv::Reader::from_reader(csv_text.as_bytes());
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    let objects = json.as_array().unwrap();
    assert_eq!(rows.len(), objects.len());
    let mut commas = 0;
    for (row, object) in rows.iter().zip(objects) {
        for (name, cell) in header.iter().zip(row.iter()) {
            let expected = match &object[name] {
                serde_json::Value::String(s) => s.clone(),
                serde_json::Value::Null => String::new(),
                other => other.to_string(),
            };
            assert_eq!(cell, expected, "{name}");
            commas += usize::from(cell.contains(','));
        }
    }
    assert!(commas > 0, "no field with a comma was exercised");
}
