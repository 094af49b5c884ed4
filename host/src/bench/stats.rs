//! Medians and spreads of repeated measurements, as the bench prints them.

/// The middle sample (the upper one of an even count); 0 for none.
pub fn median(samples: &[f64]) -> f64 {
    quantile(samples, 0.5)
}

/// The sample at quantile `q` (0 the least, 1 the greatest); 0 for none.
fn quantile(samples: &[f64], q: f64) -> f64 {
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let index = ((sorted.len().saturating_sub(1)) as f64 * q).round() as usize;
    sorted.get(index).copied().unwrap_or(0.0)
}

/// Milliseconds as the bench shows them: µs below one millisecond.
pub fn show_ms(ms: f64) -> String {
    if ms < 1.0 { format!("{:.1} µs", ms * 1000.0) } else { format!("{ms:.2} ms") }
}

/// "median …(min …, p90 …, n = …)".
pub fn describe_ms(samples: &[f64]) -> String {
    format!(
        "median {} (min {}, p90 {}, n = {})",
        show_ms(median(samples)),
        show_ms(quantile(samples, 0.0)),
        show_ms(quantile(samples, 0.9)),
        samples.len()
    )
}

#[cfg(test)]
mod tests {
    use super::{describe_ms, median};

    #[test]
    fn the_median_is_the_middle_sample_whatever_the_order() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 3.0);
        assert_eq!(median(&[]), 0.0);
    }

    #[test]
    fn a_description_names_median_least_and_count() {
        assert_eq!(describe_ms(&[0.5, 2.0, 3.0]), "median 2.00 ms (min 500.0 µs, p90 3.00 ms, n = 3)");
    }
}
