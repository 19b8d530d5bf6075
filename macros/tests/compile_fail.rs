//! Bad options give readable compile errors (trybuild).
//!
//! trybuild compiles the macro crate and its dependencies a second time, in the
//! dev profile in its own target directory (about 2.5 minutes on 2 cores), so this
//! test is `#[ignore]`d in the README's quick test command and run by `.ci/run`
//! (`cargo test --release -p s2l2-macros --test compile_fail -- --ignored`). The
//! messages themselves are also checked without a compiler by the crate's unit
//! test `errors_name_the_problem`.
#[test]
#[ignore = "builds a second dependency graph; run by .ci/run with --ignored"]
fn compile_fail() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/compile_fail/*.rs");
}
