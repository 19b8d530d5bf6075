//! Every public function of the typed API is exercised by some integration test
//! (the libm-test habit: a new public function without a test fails here).

use std::path::Path;

#[test]
fn every_public_function_has_a_test() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tests: String = std::fs::read_dir(root.join("tests"))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| {
            e.path().extension().is_some_and(|x| x == "rs") && e.file_name() != "public_api.rs"
        })
        .map(|e| std::fs::read_to_string(e.path()).unwrap())
        .collect();
    for module in [
        "sh2",
        "wigner",
        "representation",
        "stokes",
        "mueller",
        "frame",
        "frame_field",
    ] {
        let src = std::fs::read_to_string(root.join("src").join(format!("{module}.rs"))).unwrap();
        for line in src.lines() {
            let Some(rest) = line.trim_start().strip_prefix("pub fn ") else {
                continue;
            };
            let name = rest.split(['<', '(']).next().unwrap();
            let used = calls(&tests, name);
            assert!(used, "{module}::{name} has no integration test");
        }
    }
}

/// Whether `name(` or `name::<` occurs as a call (not as the tail of a longer
/// identifier, nor a definition).
fn calls(text: &str, name: &str) -> bool {
    [format!("{name}("), format!("{name}::<")]
        .iter()
        .any(|pat| {
            text.match_indices(pat.as_str()).any(|(i, _)| {
                !text[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_')
                    && !text[..i].ends_with("fn ")
            })
        })
}
