//! Parsers of numeric option values shared by the commands. Each such option is declared with
//! `allow_negative_numbers = true`, so that `--seconds -1` reaches its parser (and gets this
//! module's error) instead of being read as an unknown flag.

/// Parses a positive finite number (seconds, a rate, a scale factor, a mass).
pub fn parse_positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("expected a positive number, got `{text}`")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_positive_finite_numbers_pass() {
        assert_eq!(parse_positive("2.5"), Ok(2.5));
        assert!(parse_positive("-1").unwrap_err().contains("got `-1`"));
        assert!(parse_positive("0").is_err());
        assert!(parse_positive("inf").is_err());
        assert!(parse_positive("nan").is_err());
        assert!(parse_positive("x").unwrap_err().contains("`x`"));
    }
}
