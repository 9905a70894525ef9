//! `bench variants --plot`: run time against error as an SVG, both axes log scale, the
//! Pareto front joined by a line. A handful of points, two axes and a line: written out
//! as SVG elements here rather than through a plotting crate.

use std::fmt::Write as _;

use crate::bench::variants::{Row, dominated};

/// The picture's size in pixels.
const WIDTH: f64 = 800.0;
const HEIGHT: f64 = 500.0;
/// The plot area's edges in pixels: left, right, top, bottom.
const AREA: (f64, f64, f64, f64) = (90.0, 780.0, 50.0, 440.0);
/// Errors below this (an exact variant) are drawn at it, times (ms) below theirs too: a
/// log axis has no zero.
const ERROR_FLOOR: f64 = 1e-9;
const TIME_FLOOR: f64 = 1e-9;
const RED: &str = "#d62728";
const BLUE: &str = "#1f77b4";

/// A variant's point: its error and GPU time (at their floors), label, and whether it is
/// on the Pareto front.
struct Point {
    error: f64,
    ms: f64,
    label: String,
    on_front: bool,
}

/// A log-scale axis: values from `lo` to `hi` onto pixels from `from` to `to`.
#[derive(Clone, Copy, Debug)]
struct LogAxis {
    lo: f64,
    hi: f64,
    from: f64,
    to: f64,
}

impl LogAxis {
    /// The axis over `values` (positive), widened by `pad` times at both ends so that no
    /// point sits on the frame.
    fn over(values: impl Iterator<Item = f64>, pad: f64, from: f64, to: f64) -> LogAxis {
        let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
        LogAxis {
            lo: lo / pad,
            hi: hi * pad,
            from,
            to,
        }
    }

    /// The pixel of `v`.
    fn at(&self, v: f64) -> f64 {
        let t = (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10());
        self.from + t * (self.to - self.from)
    }

    /// The ticks within the axis: 1, 2 and 5 times each power of ten, or only the powers
    /// of ten where the axis spans more than three decades (the labels would crowd).
    fn ticks(&self) -> Vec<f64> {
        // f64's range of decades bounds the loop whatever the axis holds.
        let first = (self.lo.log10().floor() as i32).max(-330);
        let last = (self.hi.log10().ceil() as i32).min(310);
        let steps: &[f64] = if last - first > 3 {
            &[1.0]
        } else {
            &[1.0, 2.0, 5.0]
        };
        (first..=last)
            .flat_map(|k| steps.iter().map(move |m| m * 10f64.powi(k)))
            .filter(|v| (self.lo..=self.hi).contains(v))
            .collect()
    }
}

/// Where a point's label goes: its box, for keeping the next labels off it.
#[derive(Clone, Copy, Debug)]
struct Label {
    left: f64,
    right: f64,
    /// The text's baseline; the box reaches [`LABEL_HEIGHT`] above it.
    baseline: f64,
    left_of_point: bool,
}

/// A label's height and (roughly: 13-pixel sans-serif) width per character, and how far its
/// letters reach above and below the baseline.
const LABEL_HEIGHT: f64 = 14.0;
const LABEL_CHAR_WIDTH: f64 = 7.0;
const LABEL_ASCENT: f64 = 11.0;
const LABEL_DESCENT: f64 = 3.0;
/// A point's dot, and the margin a label keeps from another point's dot.
const DOT_RADIUS: f64 = 5.0;
const DOT_MARGIN: f64 = 4.0;
/// How far a label at rest sits from its point: to the side, and its baseline above.
const LABEL_OFFSET: f64 = 7.0;

impl Label {
    /// A label for the point at (`px`, `py`): above and to its right, or to its left near
    /// the plot's right edge, moved down until it overlaps none of `placed` and covers
    /// none of the other `dots` (so that every label sits nearest its own point or, moved,
    /// is joined to it by a line: [`Label::moved_from`]).
    fn beside(
        px: f64,
        py: f64,
        text: &str,
        right_edge: f64,
        placed: &[Label],
        dots: &[(f64, f64)],
    ) -> Label {
        let width = LABEL_CHAR_WIDTH * text.chars().count() as f64;
        let left_of_point = px + LABEL_OFFSET + width > right_edge;
        let left = if left_of_point {
            px - LABEL_OFFSET - width
        } else {
            px + LABEL_OFFSET
        };
        let mut l = Label {
            left,
            right: left + width,
            baseline: py - LABEL_OFFSET,
            left_of_point,
        };
        // Every move is downwards, below what it cleared: this ends.
        loop {
            if let Some(other) = placed.iter().find(|o| l.overlaps(o)) {
                l.baseline = other.baseline + LABEL_HEIGHT;
            } else if let Some(&(_, cy)) =
                dots.iter().find(|&&dot| dot != (px, py) && l.covers(dot))
            {
                l.baseline = cy + DOT_RADIUS + DOT_MARGIN + LABEL_ASCENT;
            } else {
                return l;
            }
        }
    }

    /// Whether the label has left its resting place beside the point at `py`, and needs a
    /// line to it.
    fn moved_from(&self, py: f64) -> bool {
        self.baseline != py - LABEL_OFFSET
    }

    /// Whether the text's box comes within [`DOT_MARGIN`] of the dot centred at `dot`.
    fn covers(&self, (cx, cy): (f64, f64)) -> bool {
        let reach = DOT_RADIUS + DOT_MARGIN;
        self.left < cx + reach
            && cx - reach < self.right
            && self.baseline - LABEL_ASCENT < cy + reach
            && cy - reach < self.baseline + LABEL_DESCENT
    }

    fn overlaps(&self, o: &Label) -> bool {
        self.left < o.right
            && o.left < self.right
            && (self.baseline - o.baseline).abs() < LABEL_HEIGHT
    }

    /// The x of the text's anchor: its start, or its end when left of the point.
    fn anchor_x(&self) -> f64 {
        if self.left_of_point {
            self.right
        } else {
            self.left
        }
    }
}

/// Labels for the `dots` (x, y, text), in their order ([`Label::beside`]: each clear of
/// those before it and of every other dot).
fn place_labels(dots: &[(f64, f64, &str)], right_edge: f64) -> Vec<Label> {
    let centres: Vec<(f64, f64)> = dots.iter().map(|&(x, y, _)| (x, y)).collect();
    let mut placed = Vec::with_capacity(dots.len());
    for &(x, y, text) in dots {
        let l = Label::beside(x, y, text, right_edge, &placed, &centres);
        placed.push(l);
    }
    placed
}

/// `text` with XML's five special characters escaped.
fn escape(text: &str) -> String {
    text.chars().fold(String::new(), |mut s, c| {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&apos;"),
            c => s.push(c),
        }
        s
    })
}

/// A tick's label: `1e-6`, `2e-6`, ... on the error axis; plain numbers on the time axis.
fn tick_label(v: f64, exponent: bool) -> String {
    if exponent {
        format!("{v:.0e}")
    } else {
        // Ticks are 1, 2 or 5 times a power of ten: enough digits to show it, no more.
        let digits = (-v.log10().floor()).max(0.0) as usize;
        format!("{v:.digits$}")
    }
}

/// A plot of GPU time against the 99.9th-percentile error (both log scale), the Pareto
/// front joined by a line: the file's text, which the caller writes atomically.
pub(crate) fn plot(rows: &[Row]) -> String {
    let points: Vec<Point> = rows
        .iter()
        .map(|r| Point {
            error: r.p999_error.max(ERROR_FLOOR),
            ms: (r.gpu_per_million.as_secs_f64() * 1e3).max(TIME_FLOOR),
            label: r.config.label(),
            on_front: !dominated(rows, r),
        })
        .collect();
    let (left, right, top, bottom) = AREA;
    let x = LogAxis::over(points.iter().map(|p| p.error), 3.0, left, right);
    let y = LogAxis::over(points.iter().map(|p| p.ms), 1.5, bottom, top);

    let mut svg = String::new();
    let s = &mut svg;
    // Writing to a String cannot fail.
    let _ = writeln!(
        s,
        r#"<svg width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" xmlns="http://www.w3.org/2000/svg" font-family="sans-serif">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>"#
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="30" font-size="18" text-anchor="middle">phongkit variants: GPU time against error (lavapipe)</text>"#,
        WIDTH / 2.0
    );
    for t in x.ticks() {
        let px = x.at(t);
        let _ = writeln!(
            s,
            r##"<line x1="{px:.1}" y1="{top}" x2="{px:.1}" y2="{bottom}" stroke="#000" stroke-opacity="0.1"/><text x="{px:.1}" y="{}" font-size="12" text-anchor="middle">{}</text>"##,
            bottom + 16.0,
            tick_label(t, true)
        );
    }
    for t in y.ticks() {
        let py = y.at(t);
        let _ = writeln!(
            s,
            r##"<line x1="{left}" y1="{py:.1}" x2="{right}" y2="{py:.1}" stroke="#000" stroke-opacity="0.1"/><text x="{}" y="{:.1}" font-size="12" text-anchor="end">{}</text>"##,
            left - 6.0,
            py + 4.0,
            tick_label(t, false)
        );
    }
    let _ = writeln!(
        s,
        r#"<rect x="{left}" y="{top}" width="{}" height="{}" fill="none" stroke="black"/>"#,
        right - left,
        bottom - top
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" font-size="14" text-anchor="middle">99.9th percentile |GPU - f64 oracle|</text>"#,
        (left + right) / 2.0,
        bottom + 40.0
    );
    let _ = writeln!(
        s,
        r#"<text transform="translate(30 {}) rotate(-90)" font-size="14" text-anchor="middle">GPU ms per million fragment-light evaluations</text>"#,
        (top + bottom) / 2.0
    );

    let mut front: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.on_front)
        .map(|p| (p.error, p.ms))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    let line: Vec<String> = front
        .iter()
        .map(|&(e, ms)| format!("{:.1},{:.1}", x.at(e), y.at(ms)))
        .collect();
    let _ = writeln!(
        s,
        r#"<polyline points="{}" fill="none" stroke="{RED}" stroke-width="1.5"/>"#,
        line.join(" ")
    );
    // Labels placed top to bottom, each moved down off those above it: they keep their
    // points' order.
    let mut by_height: Vec<(f64, f64, &Point)> = points
        .iter()
        .map(|p| (x.at(p.error), y.at(p.ms), p))
        .collect();
    by_height.sort_by(|a, b| a.1.total_cmp(&b.1));
    let dots: Vec<(f64, f64, &str)> = by_height
        .iter()
        .map(|&(px, py, p)| (px, py, p.label.as_str()))
        .collect();
    for (&(px, py, p), l) in by_height.iter().zip(place_labels(&dots, right)) {
        let color = if p.on_front { RED } else { BLUE };
        let anchor = if l.left_of_point { "end" } else { "start" };
        if l.moved_from(py) {
            // From the dot's centre (the dot, drawn next, hides the start) to the text.
            let _ = writeln!(
                s,
                r##"<line x1="{px:.1}" y1="{py:.1}" x2="{:.1}" y2="{:.1}" stroke="#666" stroke-width="0.75"/>"##,
                l.anchor_x(),
                l.baseline - LABEL_ASCENT / 2.0
            );
        }
        let _ = writeln!(
            s,
            r#"<circle cx="{px:.1}" cy="{py:.1}" r="5" fill="{color}"/><text x="{:.1}" y="{:.1}" font-size="13" text-anchor="{anchor}">{}</text>"#,
            l.anchor_x(),
            l.baseline,
            escape(&p.label)
        );
    }
    let _ = writeln!(
        s,
        r#"<rect x="{}" y="{}" width="440" height="24" fill="white" stroke="black"/><line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{RED}" stroke-width="1.5"/><text x="{}" y="{}" font-size="12">Pareto front (red: no variant is both faster and more accurate)</text>"#,
        right - 450.0,
        top + 10.0,
        right - 440.0,
        top + 22.0,
        right - 420.0,
        top + 22.0,
        right - 414.0,
        top + 26.0
    );
    s.push_str("</svg>\n");
    svg
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;
    use crate::bench::variants::Config;
    use phongkit::variant::Variant;

    fn row(variant: Variant, ms: f64, error: f64) -> Row {
        Row {
            config: Config {
                variant,
                integer_shininess: false,
            },
            gpu_per_million: Duration::from_secs_f64(ms / 1e3),
            gpu_ratios: vec![],
            cpu_per_million: Duration::ZERO,
            max_error: error,
            p999_error: error,
            byte_mismatch: 0.0,
            max_error_own: error,
        }
    }

    #[test]
    fn a_log_axis_puts_each_decade_the_same_distance_on() {
        let a = LogAxis {
            lo: 1e-6,
            hi: 1e-3,
            from: 100.0,
            to: 400.0,
        };
        assert!((a.at(1e-6) - 100.0).abs() < 1e-9);
        assert!((a.at(1e-5) - 200.0).abs() < 1e-9);
        assert!((a.at(1e-3) - 400.0).abs() < 1e-9);
        // Upside down, as the time axis is (pixels grow downwards).
        let b = LogAxis {
            from: 400.0,
            to: 100.0,
            ..a
        };
        assert!((b.at(1e-4) - 200.0).abs() < 1e-9);
    }

    #[test]
    fn ticks_are_one_two_and_five_times_powers_of_ten_inside_the_axis() {
        let a = LogAxis::over([0.3, 4.0].into_iter(), 1.5, 0.0, 1.0);
        let ticks: Vec<String> = a.ticks().iter().map(|&t| tick_label(t, false)).collect();
        assert_eq!(ticks, ["0.2", "0.5", "1", "2", "5"]);
        let wide = LogAxis::over([1e-6, 1e-1].into_iter(), 3.0, 0.0, 1.0);
        let ticks: Vec<String> = wide.ticks().iter().map(|&t| tick_label(t, true)).collect();
        assert_eq!(ticks, ["1e-6", "1e-5", "1e-4", "1e-3", "1e-2", "1e-1"]);
        assert_eq!(tick_label(2e-6, true), "2e-6");
    }

    #[test]
    fn labels_move_down_off_the_ones_already_placed_and_left_near_the_edge() {
        let first = Label::beside(100.0, 200.0, "precise", 780.0, &[], &[]);
        assert_eq!(
            (first.left, first.baseline, first.left_of_point),
            (107.0, 193.0, false)
        );
        let second = Label::beside(104.0, 201.0, "stable", 780.0, &[first], &[]);
        assert_eq!(second.baseline, 193.0 + LABEL_HEIGHT);
        let third = Label::beside(102.0, 199.0, "fast", 780.0, &[first, second], &[]);
        assert_eq!(third.baseline, 193.0 + 2.0 * LABEL_HEIGHT);
        // Far from the others: where it would be alone.
        let apart = Label::beside(400.0, 200.0, "f16", 780.0, &[first, second, third], &[]);
        assert_eq!(apart.baseline, 193.0);
        let edge = Label::beside(770.0, 100.0, "blinn-phong", 780.0, &[], &[]);
        assert!(edge.left_of_point && edge.right == 763.0 && edge.anchor_x() == 763.0);
    }

    #[test]
    fn a_cluster_s_labels_cover_no_other_dot_nor_each_other() {
        // The dots of docs/variants-zen3.svg, top to bottom: four variants within a few
        // pixels on the left, two on the right whose labels (left of their dots, near the
        // edge) fell above each other's dot.
        let dots = [
            (502.3, 128.3, "f16"),
            (142.7, 342.8, "stable"),
            (139.5, 347.6, "pow-int (integer shininess)"),
            (730.5, 348.4, "blinn-phong"),
            (704.1, 350.4, "pow-int (Schlick)"),
            (140.9, 360.8, "precise"),
            (147.1, 361.7, "fast"),
        ];
        let labels = place_labels(&dots, 780.0);
        for (i, l) in labels.iter().enumerate() {
            for (j, other) in labels.iter().enumerate().filter(|&(j, _)| j != i) {
                assert!(!l.overlaps(other), "{} and {}", dots[i].2, dots[j].2);
                assert!(
                    !l.covers((dots[j].0, dots[j].1)),
                    "{}'s label on {}'s dot",
                    dots[i].2,
                    dots[j].2
                );
            }
        }
        // Alone, f16's label rests beside its dot; blinn-phong's, moved off the Schlick
        // dot, gets a line.
        assert!(!labels[0].moved_from(dots[0].1));
        assert!(labels[3].moved_from(dots[3].1));
    }

    #[test]
    fn a_zero_time_or_error_is_drawn_at_the_floor_not_lost() {
        let rows = [
            row(Variant::Precise, 0.0, 0.0),
            row(Variant::Fast, 1.0, 1e-5),
        ];
        let svg = plot(&rows);
        assert_eq!(svg.matches("<circle").count(), 2);
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
    }

    #[test]
    fn labels_are_escaped() {
        assert_eq!(
            escape(r#"a<b & "c">'"#),
            "a&lt;b &amp; &quot;c&quot;&gt;&apos;"
        );
    }

    #[test]
    fn the_plot_has_a_point_per_row_and_joins_the_front_left_to_right() {
        let rows = [
            row(Variant::Precise, 2.0, 1e-6),
            row(Variant::Fast, 1.0, 1e-5),
            // Dominated by precise: slower and less accurate.
            row(Variant::Stable, 3.0, 2e-6),
        ];
        let svg = plot(&rows);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert_eq!(svg.matches("<circle").count(), 3);
        assert_eq!(svg.matches(&format!(r#"r="5" fill="{RED}""#)).count(), 2);
        assert_eq!(svg.matches(&format!(r#"r="5" fill="{BLUE}""#)).count(), 1);
        for v in [Variant::Precise, Variant::Fast, Variant::Stable] {
            assert!(svg.contains(&format!(">{}</text>", v.name())), "{svg}");
        }
        // The front's line: precise (smaller error, left) then fast.
        let points = svg
            .split(r#"<polyline points=""#)
            .nth(1)
            .and_then(|rest| rest.split('"').next())
            .unwrap();
        let xs: Vec<f64> = points
            .split(' ')
            .map(|p| p.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(xs.len(), 2);
        assert!(xs[0] < xs[1], "{points}");
        // Every point inside the plot area.
        for c in svg.split("<circle").skip(1) {
            let attr = |name: &str| -> f64 {
                c.split(&format!(r#"{name}=""#))
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap()
            };
            assert!(
                (AREA.0..=AREA.1).contains(&attr("cx")) && (AREA.2..=AREA.3).contains(&attr("cy"))
            );
        }
    }
}
