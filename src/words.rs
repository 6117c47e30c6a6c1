//! Counts in words for the reports: "1 step", "0 steps", "2 recoveries".

/// The plural of an English noun as the reports use them: `recovery` → `recoveries`,
/// `step` → `steps`.
pub fn plural(noun: &str) -> String {
    let consonant_y =
        noun.ends_with('y') && !noun[..noun.len() - 1].ends_with(['a', 'e', 'i', 'o', 'u']);
    if consonant_y { format!("{}ies", &noun[..noun.len() - 1]) } else { format!("{noun}s") }
}

/// The noun for `n` of it: singular for exactly one, plural otherwise (also for zero).
pub fn noun(n: u64, singular: &str) -> String {
    if n == 1 { singular.to_string() } else { plural(singular) }
}

/// `n` and its noun: `count(1, "step")` is "1 step", `count(0, "step")` is "0 steps".
pub fn count(n: u64, singular: &str) -> String {
    format!("{n} {}", noun(n, singular))
}

/// As [`count`], the number right-aligned in `width` columns (tables of sessions).
pub fn count_w(n: u64, width: usize, singular: &str) -> String {
    format!("{n:>width$} {}", noun(n, singular))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_is_singular_everything_else_plural() {
        assert_eq!(count(1, "step"), "1 step");
        assert_eq!(count(0, "step"), "0 steps");
        assert_eq!(count(2, "step"), "2 steps");
        assert_eq!(count(1, "recovery"), "1 recovery");
        assert_eq!(count(3, "recovery"), "3 recoveries");
        assert_eq!(count(2, "watchdog trip"), "2 watchdog trips");
        assert_eq!(count(2, "day"), "2 days");
        assert_eq!(count_w(1u64, 3, "shove"), "  1 shove");
        assert_eq!(count_w(10u64, 3, "shove"), " 10 shoves");
    }
}
