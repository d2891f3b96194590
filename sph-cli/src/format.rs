//! Number, duration and table formatting for the reports.

use std::time::Duration;

/// An integer with thousands separators: `32768` as `32,768`.
pub fn count(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// A number with an SI prefix: `2.65e5` as `265.0 k`, `1.2e7` as `12.00 M`.
pub fn si(x: f64) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    let (value, prefix) = if x >= 1e9 {
        (x / 1e9, "G")
    } else if x >= 1e6 {
        (x / 1e6, "M")
    } else if x >= 1e3 {
        (x / 1e3, "k")
    } else {
        (x, "")
    };
    let digits = if value >= 100.0 {
        1
    } else if value >= 10.0 {
        2
    } else {
        3
    };
    if prefix.is_empty() {
        format!("{value:.digits$}")
    } else {
        format!("{value:.digits$} {prefix}")
    }
}

/// A wall-clock duration: `850 ms`, `12.34 s`, `3 min 05.2 s`, `1 h 02 min`.
pub fn duration(d: Duration) -> String {
    seconds(d.as_secs_f64())
}

/// Seconds as in [`duration`].
pub fn seconds(s: f64) -> String {
    if !s.is_finite() || s < 0.0 {
        "n/a".into()
    } else if s < 0.01 {
        format!("{:.2} ms", s * 1e3)
    } else if s < 1.0 {
        format!("{:.0} ms", s * 1e3)
    } else if s < 60.0 {
        format!("{s:.2} s")
    } else if s < 3600.0 {
        let m = (s / 60.0).floor();
        format!("{m:.0} min {:04.1} s", s - 60.0 * m)
    } else {
        let h = (s / 3600.0).floor();
        format!("{h:.0} h {:02.0} min", ((s - 3600.0 * h) / 60.0).floor())
    }
}

/// Milliseconds with a precision suited to their size.
pub fn ms(s: f64) -> String {
    let ms = s * 1e3;
    if ms >= 100.0 {
        format!("{ms:.1}")
    } else if ms >= 1.0 {
        format!("{ms:.2}")
    } else {
        format!("{ms:.3}")
    }
}

/// Percentage of `part` in `total` (0 when the total is 0).
pub fn share(part: f64, total: f64) -> f64 {
    if total > 0.0 {
        100.0 * part / total
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_get_separators() {
        assert_eq!(count(0), "0");
        assert_eq!(count(999), "999");
        assert_eq!(count(1000), "1,000");
        assert_eq!(count(32768), "32,768");
        assert_eq!(count(1234567), "1,234,567");
    }

    #[test]
    fn rates_get_prefixes() {
        assert_eq!(si(12.0), "12.00");
        assert_eq!(si(1.5), "1.500");
        assert_eq!(si(265_000.0), "265.0 k");
        assert_eq!(si(1.2e7), "12.00 M");
    }

    #[test]
    fn durations_read_naturally() {
        assert_eq!(seconds(0.85), "850 ms");
        assert_eq!(seconds(0.00034), "0.34 ms");
        assert_eq!(seconds(12.345), "12.35 s");
        assert_eq!(seconds(185.2), "3 min 05.2 s");
        assert_eq!(seconds(3720.0), "1 h 02 min");
    }
}
