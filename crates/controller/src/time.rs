//! Simulated time from a tick count, without accumulated float noise.

/// The time (s) after `ticks` control periods of `dt` s.
///
/// When `dt` is the period of a whole rate (5 ms: 200 Hz) the time is `ticks / rate`, one
/// correctly rounded division: the double nearest the exact decimal time, so 8400 ticks of
/// 5 ms are `42.0` and print as `42`, never `42.000000000003034` as a running sum of `dt`
/// gives. Otherwise `ticks · dt`. Monotonic in `ticks`.
pub fn tick_time(ticks: u64, dt: f64) -> f64 {
    let rate = (1.0 / dt).round();
    if rate >= 1.0 && rate.is_finite() && (1.0 / rate - dt).abs() <= 4.0 * f64::EPSILON * dt {
        ticks as f64 / rate
    } else {
        ticks as f64 * dt
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_times_are_the_exact_decimals() {
        // An independent route: the decimal text of ticks / 200, formatted from integers.
        for ticks in (0..20_000u64).chain([1_000_000, 12_345_678]) {
            let t = tick_time(ticks, 0.005);
            let exact = format!("{}.{:03}", ticks / 200, (ticks % 200) * 5);
            let parsed: f64 = exact.parse().unwrap();
            assert_eq!(t.to_bits(), parsed.to_bits(), "{ticks} ticks: {t} vs {exact}");
            // Back to the count: within an ulp (0.035 · 200 is 7.000000000000001 in f64).
            assert_eq!((t * 200.0).round(), ticks as f64, "{ticks}");
        }
        // A running sum of 5 ms drifts off the exact decimal: this is what is avoided.
        let sum: f64 = (0..8400).map(|_| 0.005).sum();
        assert_ne!(sum, 42.0);
        assert_eq!(tick_time(8400, 0.005), 42.0);
        // A period that is no whole rate: ticks times dt.
        assert_eq!(tick_time(3, 0.3), 3.0 * 0.3);
        assert_eq!(tick_time(7, 0.001), 0.007);
    }
}
