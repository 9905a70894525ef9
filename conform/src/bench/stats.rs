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

/// The fixed cost of a dispatch (or a call): the intercept, in seconds, of the
/// least-squares line of `times` against `sizes`, each point weighted by 1 / time^2 (least
/// squares on relative residuals: timing noise grows with the time, and unweighted, a few
/// percent of noise at 4M fragments swamps a 0.1 ms intercept and can turn it negative).
/// NaN with fewer than two sizes.
pub fn intercept(sizes: &[usize], times: &[Duration]) -> f64 {
    let n = sizes.len().min(times.len());
    if n < 2 {
        return f64::NAN;
    }
    let points: Vec<(f64, f64, f64)> = sizes
        .iter()
        .zip(times)
        .map(|(&x, t)| {
            let y = t.as_secs_f64();
            (x as f64, y, 1.0 / (y * y).max(1e-300))
        })
        .collect();
    let w: f64 = points.iter().map(|p| p.2).sum();
    let mx = points.iter().map(|p| p.2 * p.0).sum::<f64>() / w;
    let my = points.iter().map(|p| p.2 * p.1).sum::<f64>() / w;
    let sxy: f64 = points.iter().map(|p| p.2 * (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| p.2 * (p.0 - mx) * (p.0 - mx)).sum();
    my - sxy / sxx * mx
}

/// `median (min..max)` of ratios, to two decimals.
pub fn ratio_spread(ratios: &[f64]) -> String {
    spread(ratios, 2)
}

/// `median (min..max)` of `values` (the upper median of an even count), to `decimals`
/// decimals; `n/a` for none.
pub fn spread(values: &[f64], decimals: usize) -> String {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    match (v.first(), v.get(v.len() / 2), v.last()) {
        (Some(lo), Some(mid), Some(hi)) => {
            format!("{mid:.decimals$} ({lo:.decimals$}..{hi:.decimals$})")
        }
        _ => "n/a".into(),
    }
}

/// A field of this machine's `/proc/cpuinfo` (its first core), if it has one.
pub fn cpuinfo(field: &str) -> Option<String> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    let line = info.lines().find(|l| l.starts_with(field))?;
    Some(line.split(':').nth(1)?.trim().to_string())
}

/// This machine's nominal clock in GHz as `/proc/cpuinfo` reports it, if it does (turbo
/// runs above it: [`super::peak::clock_ghz`] measures the clock).
pub fn nominal_clock_ghz() -> Option<f64> {
    Some(cpuinfo("cpu MHz")?.parse::<f64>().ok()? / 1e3)
}

/// Iterations of the machine line's clock measurement (about 25 ms a run at 3 GHz).
const MACHINE_CLOCK_ITERATIONS: u64 = 5_000_000;

/// The machine line every benchmark report starts with: the CPU model, its threads, its
/// nominal clock and the clock measured on one thread now, the SIMD extensions it has and
/// the ones phongkit's CPU lanes use.
pub fn machine() -> String {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let flags = cpuinfo("flags").unwrap_or_default();
    let has: Vec<&str> = ["sse4_2", "avx", "avx2", "fma", "avx512f"]
        .into_iter()
        .filter(|f| flags.split_whitespace().any(|x| x == *f))
        .collect();
    format!(
        "Machine: {}, {threads} threads, nominal clock {} (/proc/cpuinfo), {} measured on one thread (dependent integer adds); SIMD: {}; phongkit's CPU lanes use {} without FMA.",
        cpuinfo("model name").unwrap_or_else(|| "unknown CPU".into()),
        nominal_clock_ghz().map_or("unknown".into(), |g| format!("{g:.2} GHz")),
        super::peak::clock_ghz(1, MACHINE_CLOCK_ITERATIONS)
            .map_or("not".into(), |g| format!("{g:.2} GHz")),
        if has.is_empty() {
            "none reported".into()
        } else {
            has.join(" ")
        },
        phongkit::reference::lanes::Isa::detected().name()
    )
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

    #[test]
    fn the_fixed_cost_is_the_least_squares_intercept() {
        let us = Duration::from_micros;
        // 100 us + 1 us per 10 fragments, with 2% noise at the largest size: the fit's
        // intercept stays near 100 us (an unweighted fit gives about -14 ms).
        let sizes = [1024, 65_536, 1 << 20, 1 << 22];
        let line = |n: u64| 100 + n / 10;
        let times = [
            us(line(1024)),
            us(line(65_536)),
            us(line(1 << 20)),
            us(line(1 << 22) * 102 / 100),
        ];
        let b = intercept(&sizes, &times);
        assert!((b - 100e-6).abs() < 20e-6, "{b}");
        assert!(intercept(&sizes[..1], &times[..1]).is_nan());
        assert_eq!(ratio_spread(&[1.2, 1.0, 1.1]), "1.10 (1.00..1.20)");
    }
}
