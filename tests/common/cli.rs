//! Running the `fivebar` binary the tests were built with.

use serde_json::Value;

/// `fivebar ARGS`: whether it succeeded, its stdout and its stderr.
pub fn fivebar(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_fivebar"))
        .args(args)
        .output()
        .expect("run fivebar");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `fivebar ARGS` that must succeed and print one JSON document.
pub fn fivebar_json(args: &[&str]) -> Value {
    let (ok, stdout, stderr) = fivebar(args);
    assert!(ok, "fivebar {args:?} failed: {stderr}");
    serde_json::from_str(&stdout)
        .unwrap_or_else(|e| panic!("fivebar {args:?}: not one JSON document: {e}"))
}
