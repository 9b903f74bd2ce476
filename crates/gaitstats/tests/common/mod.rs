//! Helpers shared by the reference tests: reading the committed JSON of
//! `tests/reference/` and checking values under the tolerance policy of
//! `gaitstats::stats::prec`, recording the largest error per quantity.
#![allow(dead_code)] // each test binary uses its own subset

use std::collections::BTreeMap;
use std::path::PathBuf;

use gaitstats::stats::prec::{p_matches, relative_matches, P_SMALL};
use serde_json::Value;

/// The JSON file `name` of `tests/reference/`.
pub fn load(name: &str) -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/reference")
        .join(name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A JSON number, `null` (scipy NaN) as `None`, `"inf"` / `"-inf"` as infinities.
pub fn num(v: &Value) -> Option<f64> {
    match v {
        Value::Null => None,
        Value::String(s) if s == "inf" => Some(f64::INFINITY),
        Value::String(s) if s == "-inf" => Some(f64::NEG_INFINITY),
        v => Some(v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))),
    }
}

/// A JSON array of numbers.
pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The case called `name` in a list of cases.
pub fn by_name<'a>(list: &'a Value, name: &str) -> &'a Value {
    list.as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap_or_else(|| panic!("no expected case {name}"))
}

/// Largest relative (and, for tiny p, absolute) error per quantity.
#[derive(Default)]
pub struct Errors(BTreeMap<String, f64>);

impl Errors {
    pub fn note(&mut self, key: &str, err: f64) {
        let e = self.0.entry(key.to_string()).or_insert(0.0);
        *e = e.max(err);
    }

    /// `actual` ≈ `expected` to 1e-10 relative.
    pub fn rel(&mut self, case: &str, what: &str, actual: f64, expected: f64) {
        let err = if actual == expected {
            0.0
        } else {
            (actual - expected).abs() / expected.abs()
        };
        self.note(&format!("{what} (relative)"), err);
        assert!(
            relative_matches(actual, expected),
            "{case}: {what} = {actual:e}, scipy {expected:e} (relative error {err:e})"
        );
    }

    /// A p-value under the policy: relative 1e-10, or absolute 1e-12 below 1e-10.
    pub fn p(&mut self, case: &str, what: &str, actual: f64, expected: f64) {
        if expected < P_SMALL {
            let abs = (actual - expected).abs();
            self.note(&format!("{what} < 1e-10 (absolute)"), abs);
            if expected > 0.0 {
                self.note(&format!("{what} < 1e-10 (relative, info)"), abs / expected);
            }
        } else {
            let err = if actual == expected {
                0.0
            } else {
                (actual - expected).abs() / expected.abs()
            };
            self.note(&format!("{what} (relative)"), err);
        }
        assert!(
            p_matches(actual, expected),
            "{case}: {what} = {actual:e}, scipy {expected:e}"
        );
    }

    pub fn print(&self, test: &str) {
        for (k, v) in &self.0 {
            println!("{test}: max error {k}: {v:.3e}");
        }
    }
}
