//! The loader never panics: arbitrary bytes, and the canonical scenarios with one value made
//! wrong (negative, zero, NaN, infinite, huge, tiny, of the wrong type, removed), with an
//! array element duplicated (overlapping blocks, walls, bodies) or a box turned inside out,
//! are each either accepted (and then the scene builds and its solver starts, or either says
//! why not in one line) or rejected with one line naming the file. Bounded: a few seconds.
use crate::common::scenario_path;
use proptest::prelude::*;
use sphpms::scenario::{self, Scene};
use sphpms::solver::Solver;
use std::sync::atomic::{AtomicUsize, Ordering};
use toml::Value;

const FILE: &str = "fuzz.toml";
const NAMES: [&str; 9] = [
    "hydrostatic-column",
    "dam-break",
    "soil-column",
    "soil-collapse",
    "soil-block-collapse",
    "resting-on-floor",
    "resting-body",
    "impact-x0",
    "impact-x1.2",
];
static CASES: AtomicUsize = AtomicUsize::new(0);
static ACCEPTED: AtomicUsize = AtomicUsize::new(0);

fn one_line(m: &str) {
    assert!(
        !m.trim().is_empty() && !m.contains('\n'),
        "not one line: {m:?}"
    );
}

/// Loads, builds and starts a scenario text; every failure must be one clear line.
fn check(text: &str) {
    CASES.fetch_add(1, Ordering::Relaxed);
    // An abort (say, out of memory) cannot be shrunk by proptest: FUZZ_TRACE=FILE keeps the
    // case being checked in FILE.
    if let Ok(f) = std::env::var("FUZZ_TRACE") {
        std::fs::write(f, text).unwrap();
    }
    let sc = match scenario::load_str(text, FILE, &[]) {
        Ok((sc, _)) => sc,
        Err(e) => {
            let m = e.to_string();
            one_line(&m);
            assert!(m.starts_with(FILE), "does not name the file: {m}");
            return;
        }
    };
    let scene = match Scene::build(&sc) {
        Ok(s) => s,
        Err(m) => return one_line(&m),
    };
    match Solver::from_scene(scene, &sc.numerics) {
        Ok(_) => {
            ACCEPTED.fetch_add(1, Ordering::Relaxed);
        }
        Err(m) => one_line(&m),
    }
}

/// A step into a TOML tree.
#[derive(Clone, Debug)]
enum Seg {
    Key(String),
    Index(usize),
}

/// Paths of every value in the tree (tables, arrays and leaves).
fn paths(v: &Value, prefix: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
    out.push(prefix.clone());
    match v {
        Value::Table(t) => {
            for (k, c) in t {
                prefix.push(Seg::Key(k.clone()));
                paths(c, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                prefix.push(Seg::Index(i));
                paths(c, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[Seg]) -> Option<&'a mut Value> {
    path.iter().try_fold(v, |v, s| match (s, v) {
        (Seg::Key(k), Value::Table(t)) => t.get_mut(k),
        (Seg::Index(i), Value::Array(a)) => a.get_mut(*i),
        _ => None,
    })
}

fn wrong_values() -> Vec<Value> {
    let f = Value::Float;
    vec![
        f(-1.0),
        f(0.0),
        f(f64::NAN),
        f(f64::INFINITY),
        f(f64::NEG_INFINITY),
        f(1e300),
        f(-1e300),
        f(1e-300),
        f(1e9),
        f(1e-4),
        Value::Integer(-1),
        Value::Integer(0),
        Value::Integer(i64::MAX),
        Value::String("x".into()),
        Value::Boolean(true),
        Value::Array(vec![]),
        Value::Table(Default::default()),
    ]
}

/// One mutation of a canonical scenario: (scenario, path choice, action, value choice).
fn mutate(name: &str, pick: usize, action: u8, value: usize) -> String {
    let text = std::fs::read_to_string(scenario_path(name)).unwrap();
    let mut v: Value = toml::from_str(&text).unwrap();
    let mut all = Vec::new();
    paths(&v, &mut Vec::new(), &mut all);
    let path = all[pick % all.len()].clone();
    match action % 4 {
        0 => {
            let values = wrong_values();
            if let Some(x) = at(&mut v, &path) {
                *x = values[value % values.len()].clone();
            }
        }
        1 => {
            // Remove the value from its parent.
            if let Some((last, parent)) = path.split_last() {
                match (last, at(&mut v, parent)) {
                    (Seg::Key(k), Some(Value::Table(t))) => {
                        t.remove(k);
                    }
                    (Seg::Index(i), Some(Value::Array(a))) => {
                        a.remove(*i);
                    }
                    _ => {}
                }
            }
        }
        2 => {
            // Duplicate an array element (overlapping blocks, tanks, bodies, observers).
            if let Some(Value::Array(a)) = at(&mut v, &path) {
                if let Some(first) = a.first().cloned() {
                    a.push(first);
                }
            }
        }
        _ => {
            // Turn a box inside out, or shift it far away.
            if let Some(Value::Table(t)) = at(&mut v, &path) {
                if let (Some(lo), Some(hi)) = (t.get("min").cloned(), t.get("max").cloned()) {
                    if value.is_multiple_of(2) {
                        t.insert("min".into(), hi);
                        t.insert("max".into(), lo);
                    } else if let Value::Array(a) = lo {
                        let far: Vec<Value> = a.iter().map(|_| Value::Float(1e6)).collect();
                        t.insert("min".into(), Value::Array(far));
                    }
                }
                if let Some(Value::Array(c)) = t.get_mut("center") {
                    for x in c.iter_mut() {
                        *x = Value::Float(-1e6);
                    }
                }
            }
        }
    }
    toml::to_string(&v).unwrap_or_default()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn arbitrary_toml_like_text_never_panics(text in "([a-z_.]{1,12} = (-?[0-9.e]{1,8}|\"[a-z]*\"|\\[[0-9., ]*\\]|true)\n|\\[\\[?[a-z]{1,9}\\]\\]?\n){0,12}") {
        check(&text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 600, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn wrong_scenarios_never_panic(k in 0usize..NAMES.len(), pick in any::<usize>(), action in any::<u8>(), value in any::<usize>()) {
        check(&mutate(NAMES[k], pick, action, value));
    }
}

#[test]
fn zz_report_case_count() {
    // Printed for the record (run with --nocapture); the counts cover the tests above when
    // they run in this process before this one.
    eprintln!(
        "fuzz: {} cases, {} accepted and started",
        CASES.load(Ordering::Relaxed),
        ACCEPTED.load(Ordering::Relaxed)
    );
}
