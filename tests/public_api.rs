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
    for module in ["sh2", "wigner"] {
        let src = std::fs::read_to_string(root.join("src").join(format!("{module}.rs"))).unwrap();
        for line in src.lines() {
            let Some(rest) = line.trim_start().strip_prefix("pub fn ") else {
                continue;
            };
            let name = rest.split(['<', '(']).next().unwrap();
            assert!(
                tests.contains(&format!("{module}::{name}(")),
                "{module}::{name} has no integration test"
            );
        }
    }
}
