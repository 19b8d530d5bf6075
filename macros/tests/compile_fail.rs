//! Bad options give readable compile errors (trybuild).
//!
//! trybuild compiles the macro crate and its dependencies a second time, in the
//! dev profile in its own target directory (about a minute on 2 cores with `.ci/run`'s
//! unoptimized `build-override`), so this test is `#[ignore]`d in the README's quick
//! test command and run by `.ci/run`
//! (`cargo test --release --workspace --test compile_fail -- --ignored`). The
//! messages themselves are also checked without a compiler by the crate's unit
//! test `errors_name_the_problem`.
#[test]
#[ignore = "builds a second dependency graph; run by .ci/run with --ignored"]
fn compile_fail() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/compile_fail/*.rs");
}
