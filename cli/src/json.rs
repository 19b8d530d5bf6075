//! Numbers in the JSON the CLI prints (`validate --json`, `bench --json`).

/// A number in JSON: shortest round-trip form (Rust's `{:?}`: `0.5`, `1.0`, `1e-7`,
/// `1e16`), `null` when not finite.
pub fn number(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        "null".into()
    }
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn shortest_round_trip_or_null() {
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(2.0), "2.0");
        assert_eq!(number(1e-7), "1e-7");
        assert_eq!(number(0.1 + 0.2).parse::<f64>(), Ok(0.1 + 0.2));
        assert_eq!(number(f64::NAN), "null");
        assert_eq!(number(f64::NEG_INFINITY), "null");
    }
}
