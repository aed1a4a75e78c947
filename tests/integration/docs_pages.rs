//! The documentation stays in step with the code: `docs/scenarios.md` names exactly the keys of
//! the scenario schema, every scenario under `scenarios/` loads, and every command written in
//! README.md and `docs/` parses with the real command-line parser.
use clap::Parser;
use sphpms::cli::Cli;
use sphpms::scenario;
use std::collections::BTreeSet;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Dotted key paths of a serialised scenario (`blocks[].min`); arrays of numbers are leaves.
fn keys(v: &serde_json::Value, prefix: &str, out: &mut BTreeSet<String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                if x.is_object()
                    || x.as_array()
                        .is_some_and(|a| a.iter().any(|e| e.is_object()))
                {
                    keys(x, &p, out);
                } else {
                    out.insert(p);
                }
            }
        }
        serde_json::Value::Array(a) => {
            for x in a {
                keys(x, &format!("{prefix}[]"), out);
            }
        }
        _ => {
            out.insert(prefix.to_string());
        }
    }
}

/// The keys of the schema, from every canonical scenario serialised with all its fields
/// (together they hold both material models and every observer kind).
fn schema_keys() -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for e in std::fs::read_dir(root().join("scenarios")).unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_some_and(|x| x == "toml") {
            let loaded =
                scenario::load(&path, &[]).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            keys(
                &serde_json::to_value(&loaded.scenario).unwrap(),
                "",
                &mut out,
            );
        }
    }
    // An empty array of tables (`bodies = []`) reads as a leaf: its tables' keys name it.
    let tables: Vec<String> = out.iter().filter(|k| k.contains("[].")).cloned().collect();
    out.retain(|k| !tables.iter().any(|t| t.starts_with(&format!("{k}[]."))));
    out
}

#[test]
fn the_scenario_page_names_every_key_of_the_schema() {
    let page = std::fs::read_to_string(root().join("docs/scenarios.md")).unwrap();
    // Table rows whose first cell is a key in backticks.
    let documented: BTreeSet<String> = page
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split_once('`').map(|(k, _)| k.to_string()))
        .collect();
    let schema = schema_keys();
    let missing: Vec<_> = schema.difference(&documented).collect();
    let unknown: Vec<_> = documented.difference(&schema).collect();
    assert!(
        missing.is_empty(),
        "keys of the schema missing from docs/scenarios.md: {missing:?}"
    );
    assert!(
        unknown.is_empty(),
        "keys on docs/scenarios.md that the schema lacks: {unknown:?}"
    );
}

const SUBCOMMANDS: [&str; 6] = [
    "scenario",
    "report",
    "bench",
    "compare-variants",
    "stability",
    "list",
];

/// The command lines of a Markdown text: code spans and lines of code blocks that start with
/// `sphpms ` or `cargo run --release -- `, with the program name dropped, or with a
/// subcommand and an option.
fn commands(text: &str) -> Vec<String> {
    // Code-block lines, and the prose joined into one line (a code span may wrap).
    let (mut block_lines, mut prose) = (Vec::new(), String::new());
    let mut in_block = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
        } else if in_block {
            block_lines.push(line.trim().to_string());
        } else {
            prose.push_str(line.trim());
            prose.push(' ');
        }
    }
    let strip = |c: &str| {
        // A shell redirection ends the command.
        let c = [" > ", " < "]
            .iter()
            .fold(c, |c, r| c.split(r).next().unwrap_or(c));
        c.strip_prefix("cargo run --release -- ")
            .or_else(|| c.strip_prefix("sphpms "))
            .map(str::to_string)
    };
    let mut found: Vec<String> = block_lines.iter().filter_map(|l| strip(l)).collect();
    for span in prose.split('`').skip(1).step_by(2) {
        let span = span.trim();
        let with_option = SUBCOMMANDS
            .iter()
            .any(|s| span.starts_with(&format!("{s} ")) && span.contains(" --"));
        match strip(span) {
            Some(rest) => found.push(rest),
            None if with_option => found.push(span.to_string()),
            None => {}
        }
    }
    found
}

#[test]
fn every_command_in_the_docs_parses() {
    let mut files = vec![root().join("README.md")];
    for e in std::fs::read_dir(root().join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            files.push(p);
        }
    }
    let mut checked = 0;
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        for cmd in commands(&text) {
            // Usage patterns (`NAME|PATH.toml [--out DIR]`) are not commands.
            let pattern = ["[-", "...", "|", "NAME", " N ", " DIR", " SCENE "];
            if pattern.iter().any(|p| cmd.contains(p)) || cmd.ends_with(" N") {
                continue;
            }
            let args = std::iter::once("sphpms".to_string()).chain(shell_words(&cmd));
            if let Err(e) = Cli::try_parse_from(args) {
                // `--help` parses: clap answers it with the help text.
                if e.kind() != clap::error::ErrorKind::DisplayHelp {
                    panic!("{}: `{cmd}` does not parse: {e}", f.display());
                }
            }
            checked += 1;
        }
    }
    assert!(checked >= 10, "only {checked} commands found");
}

/// Splits a command line as a shell would for the simple quoting the docs use.
fn shell_words(s: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut cur = String::new();
    let mut quote = None;
    for c in s.chars() {
        match (quote, c) {
            (None, '\'' | '"') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, ' ') => {
                if !cur.is_empty() {
                    words.push(std::mem::take(&mut cur));
                }
            }
            _ => cur.push(c),
        }
    }
    if !cur.is_empty() {
        words.push(cur);
    }
    words
}

/// README.md and every page under `docs/` (with CHANGELOG.md).
fn pages() -> Vec<PathBuf> {
    let mut files = vec![root().join("README.md"), root().join("CHANGELOG.md")];
    for e in std::fs::read_dir(root().join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            files.push(p);
        }
    }
    files
}

#[test]
fn the_readme_starts_with_the_two_commands_and_stays_short() {
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        &lines[2..6],
        &[
            "```sh",
            "cargo run --release -- scenario resting-body",
            "cargo test --release",
            "```"
        ],
        "README.md must open with the run and test commands"
    );
    assert!(lines.len() <= 160, "README.md has {} lines", lines.len());
    // CI runs the README's test command.
    let ci = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    assert!(ci.lines().any(|l| l.trim() == "cargo test --release"));
}

#[test]
fn the_readme_scenario_block_is_the_file_it_names() {
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let (before, after) = text
        .split_once("```toml\n")
        .expect("README.md shows a scenario file");
    let block = &after[..after.find("```\n").expect("the block ends")];
    let named = before
        .lines()
        .rev()
        .find_map(|l| {
            l.split('`')
                .find(|w| w.starts_with("scenarios/") && w.ends_with(".toml"))
        })
        .expect("the README names the file before its block");
    let file = std::fs::read_to_string(root().join(named)).unwrap();
    assert_eq!(block, file, "README.md's block differs from {named}");
}

#[test]
fn the_readme_results_are_the_published_reports() {
    use sphpms::report::results::block;
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let page = std::fs::read_to_string(root().join("docs/validation.md")).unwrap();
    let ours = block(&readme).expect("README.md has the results markers");
    let theirs = block(&page).expect("docs/validation.md has the results markers");
    assert!(
        ours.lines().count() >= 5,
        "the README's results table is empty"
    );
    assert_eq!(
        ours, theirs,
        "README.md's results differ from docs/validation.md's: run `cargo run --release -- report --studies --publish docs`"
    );
}

/// The GitHub anchor of a heading: lower case, punctuation but `-` and `_` dropped, spaces as `-`.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == '-' || *c == '_' || *c == ' ')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

fn anchors(text: &str) -> BTreeSet<String> {
    let mut in_block = false;
    let mut out = BTreeSet::new();
    for l in text.lines() {
        if l.trim_start().starts_with("```") {
            in_block = !in_block;
        } else if !in_block && l.starts_with('#') {
            out.insert(anchor(l.trim_start_matches('#')));
        }
    }
    out
}

/// The targets of the Markdown links and images of a text, outside code.
fn links(text: &str) -> Vec<String> {
    let mut in_block = false;
    let mut out = Vec::new();
    for l in text.lines() {
        if l.trim_start().starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if in_block {
            continue;
        }
        // Drop code spans, then take every `](target)`.
        let prose: String = l.split('`').step_by(2).collect::<Vec<_>>().join("");
        let mut rest = prose.as_str();
        while let Some(k) = rest.find("](") {
            rest = &rest[k + 2..];
            if let Some(end) = rest.find(')') {
                out.push(rest[..end].to_string());
                rest = &rest[end..];
            }
        }
    }
    out
}

#[test]
fn every_relative_link_of_the_docs_resolves_inside_the_repository() {
    let repo = root().canonicalize().unwrap();
    let mut checked = 0;
    for page in pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        let dir = page.parent().unwrap();
        for target in links(&text) {
            if target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            let (file, frag) = target.split_once('#').unwrap_or((&target, ""));
            let path = if file.is_empty() {
                page.clone()
            } else {
                dir.join(file)
            };
            let resolved = path.canonicalize().unwrap_or_else(|_| {
                panic!("{}: link `{target}` points to nothing", page.display())
            });
            assert!(
                resolved.starts_with(&repo),
                "{}: link `{target}` leaves the repository",
                page.display()
            );
            if !frag.is_empty() && resolved.extension().is_some_and(|x| x == "md") {
                let heads = anchors(&std::fs::read_to_string(&resolved).unwrap());
                assert!(
                    heads.contains(frag),
                    "{}: link `{target}`: no heading with that anchor",
                    page.display()
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 20, "only {checked} links found");
}
