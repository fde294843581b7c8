//! Every command's `--help` ends with an "Examples:" block of real command lines, and each one
//! runs: exit 0, and a file it names with `-o`/`--output`/`--plot`/`--out` or `> FILE` is
//! written. The examples run in a temporary folder, so their output paths land there (a `>`
//! redirection to elsewhere is written into that folder under the file's own name).
//!
//! The one example of `reproduce` (26 s even with `--quick`) is run by `tests/reproduce.rs`,
//! which takes its command line from `reproduce --help`.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn sweptwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sweptwing"))
}

fn help(path: &[&str]) -> String {
    let o = sweptwing().args(path).arg("--help").output().expect("the binary runs");
    assert!(o.status.success(), "{path:?} --help: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// The names listed under "Commands:" in a help text (without clap's own `help`).
fn subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| l.trim() != "Commands:")
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_string)
        .collect()
}

/// The command lines of a help text's "Examples:" block.
fn examples(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| l.trim() != "Examples:")
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .map(|l| l.trim().to_string())
        .collect()
}

/// Every command path (`["flutter"]`, `["case", "show"]`, ...) with its examples.
fn every_command() -> Vec<(Vec<String>, Vec<String>)> {
    let mut out = Vec::new();
    let mut todo: Vec<Vec<String>> = subcommands(&help(&[])).into_iter().map(|c| vec![c]).collect();
    while let Some(path) = todo.pop() {
        let args: Vec<&str> = path.iter().map(String::as_str).collect();
        let text = help(&args);
        for sub in subcommands(&text) {
            let mut p = path.clone();
            p.push(sub);
            todo.push(p);
        }
        out.push((path, examples(&text)));
    }
    out
}

/// Runs one example line in `dir`; returns the files it should have written.
fn run_example(line: &str, dir: &Path) -> Vec<PathBuf> {
    assert!(!line.contains(['"', '\'', '|', '$', '`']), "keep examples free of shell syntax: {line}");
    let (command, redirect) = match line.split_once('>') {
        Some((c, f)) => (c.trim(), Some(f.trim())),
        None => (line, None),
    };
    let words: Vec<&str> = command.split_whitespace().collect();
    assert_eq!(words.first(), Some(&"sweptwing"), "an example starts with the program's name: {line}");
    let args = &words[1..];
    let mut expected = Vec::new();
    for pair in args.windows(2) {
        if ["-o", "--output", "--plot", "--out"].contains(&pair[0]) {
            expected.push(dir.join(pair[1]));
        }
    }
    let o =
        sweptwing().args(args).current_dir(dir).stdin(Stdio::null()).output().unwrap_or_else(|e| panic!("{line}: {e}"));
    assert_eq!(o.status.code(), Some(0), "{line}: {}", String::from_utf8_lossy(&o.stderr));
    match redirect {
        Some(file) => {
            let name = Path::new(file).file_name().expect("a redirection names a file");
            let path = dir.join(name);
            std::fs::write(&path, &o.stdout).unwrap();
            assert!(!o.stdout.is_empty(), "{line}: nothing on stdout");
            expected.push(path);
        }
        None if expected.is_empty() => assert!(!o.stdout.is_empty(), "{line}: nothing on stdout"),
        None => {}
    }
    expected
}

#[test]
fn every_command_has_examples_and_each_runs() {
    let commands = every_command();
    assert!(commands.len() >= 18, "{} commands found", commands.len());
    let root = std::env::temp_dir().join(format!("sweptwing-help-examples-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let mut ran = 0;
    for (i, (path, lines)) in commands.iter().enumerate() {
        assert!(!lines.is_empty(), "`sweptwing {} --help` has no Examples block", path.join(" "));
        for line in lines {
            let prefix = format!("sweptwing {}", path.join(" "));
            assert!(
                line == &prefix || line.starts_with(&format!("{prefix} ")),
                "an example of `{prefix}` runs another command: {line}"
            );
            if path[0] == "reproduce" {
                continue; // run by tests/reproduce.rs
            }
            let dir = root.join(format!("{i}-{ran}"));
            std::fs::create_dir_all(&dir).unwrap();
            for file in run_example(line, &dir) {
                let written = std::fs::metadata(&file).map(|m| m.len() > 0 || m.is_dir()).unwrap_or(false);
                assert!(written, "{line}: {} not written", file.display());
            }
            ran += 1;
        }
    }
    assert!(ran >= 25, "only {ran} examples ran");
    let _ = std::fs::remove_dir_all(&root);
}
