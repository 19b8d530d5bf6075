//! What a test does when a tool it runs (a compiler, NumPy, a Vulkan adapter) is
//! missing: under CI (`CI` set and not `false`/`0`, as CI services and `.ci/run`
//! set it) it fails, since `.ci/run` installs every such tool; elsewhere it
//! prints `SKIPPED: …` and the test passes without checking anything.

/// Whether the test runs under CI.
pub fn under_ci() -> bool {
    std::env::var_os("CI").is_some_and(|v| !v.is_empty() && v != "false" && v != "0")
}

/// Returns whether `present`; when not: panics under CI with `what is missing`,
/// else prints `SKIPPED: {what} is missing; {consequence}` and returns false.
pub fn require(present: bool, what: &str, consequence: &str) -> bool {
    if !present {
        assert!(
            !under_ci(),
            "{what} is missing under CI (.ci/run installs it): {consequence}"
        );
        println!("SKIPPED: {what} is missing; {consequence}");
    }
    present
}
