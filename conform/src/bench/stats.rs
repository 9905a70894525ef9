//! Timing statistics shared by the benchmarks.

use std::time::Duration;

/// The median of `v` (the upper one of an even count; zero when empty).
pub fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v.get(v.len() / 2).copied().unwrap_or_default()
}

/// A Markdown table: the header row, the separator row, then one line per row (each row
/// as many cells as the header).
pub fn markdown_table(header: &[String], rows: &[Vec<String>]) -> String {
    let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
    let mut t = line(header);
    t.push_str(&format!("|{}\n", "---|".repeat(header.len())));
    for r in rows {
        t.push_str(&line(r));
    }
    t
}

/// The cost of one more fragment-light: the slope between the two largest sizes, in ns.
pub fn per_fragment_light_ns(sizes: &[usize], times: &[Duration], lights: usize) -> f64 {
    let [.., a, b] = sizes else { return f64::NAN };
    let [.., ta, tb] = times else { return f64::NAN };
    (tb.as_secs_f64() - ta.as_secs_f64()) * 1e9 / ((b - a) as f64 * lights.max(1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_and_table() {
        let ms = Duration::from_millis;
        assert_eq!(median(vec![ms(3), ms(1), ms(2)]), ms(2));
        assert_eq!(median(Vec::new()), Duration::ZERO);
        let t = markdown_table(&["a".into(), "b".into()], &[vec!["1".into(), "2".into()]]);
        assert_eq!(t, "| a | b |\n|---|---|\n| 1 | 2 |\n");
    }
}
