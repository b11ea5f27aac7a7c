//! Numbers as people read them: the one place that turns an `f64` into text,
//! for messages, readouts, links, labels on images and CSV cells.
//!
//! * [`round_trip`]: the shortest text that reads back to the same `f64` (CSV).
//! * [`short`]: a value a user gave, echoed in a message: as typed, but
//!   `1e300`, not three hundred digits.
//! * [`sig`]: a computed value to so many significant digits, trailing zeros
//!   dropped (`0.20944`, `30`, `1.5e-7`): readouts, fields, limits, links.
//! * [`out_of_range`]: the one sentence for a value outside its range.
//!
//! A leaf module: it imports nothing of the crate, and everything may use it.

/// The shortest text that parses back to exactly `v` (ryu); finite values only
/// are meant (a non-finite one reads `NaN` or `inf`).
pub fn round_trip(v: f64) -> String {
    let mut s = String::new();
    push_round_trip(&mut s, v);
    s
}

/// Appends [`round_trip`]`(v)` to `out` without allocating.
pub fn push_round_trip(out: &mut String, v: f64) {
    if v.is_finite() {
        let mut b = ryu::Buffer::new();
        out.push_str(b.format(v));
    } else {
        out.push_str(&short(v));
    }
}

/// A value a user gave, for a message: shortest round-trip form, in
/// exponent notation when it is very large or very small (`1e300`, `2.5e-9`).
pub fn short(v: f64) -> String {
    if v.is_nan() {
        return "NaN".to_string();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".to_string()
    } else if !(1e-5..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// `v` to `digits` significant digits (1 to 17), trailing zeros dropped;
/// exponent notation below 1e-4 and from 1e6 on. Zero (also −0) is `0`.
pub fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return short(v);
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let digits = digits.clamp(1, 17);
    let magnitude = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&magnitude) {
        let s = format!("{:.*e}", digits - 1, v);
        return match s.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim_zeros(mantissa)),
            None => s,
        };
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    trim_zeros(&format!("{v:.decimals$}"))
}

/// "NAME = VALUE UNIT is out of range: it must be between MIN and MAX UNIT"
/// (or "is not a finite number"), the sentence every range check ends in.
/// `unit` may be empty.
pub fn out_of_range(name: &str, value: f64, unit: &str, min: f64, max: f64) -> String {
    let what = if value.is_finite() {
        "is out of range"
    } else {
        "is not a finite number"
    };
    let with_unit = |v: String| {
        if unit.is_empty() {
            v
        } else {
            format!("{v} {unit}")
        }
    };
    format!(
        "{name} = {} {what}: it must be between {} and {}",
        with_unit(short(value)),
        sig(min, 6),
        with_unit(sig(max, 6))
    )
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_is_readable() {
        assert_eq!(short(1e300), "1e300");
        assert_eq!(short(-1.0), "-1");
        assert_eq!(short(0.825), "0.825");
        assert_eq!(short(2.5e-9), "2.5e-9");
        assert_eq!(short(f64::NAN), "NaN");
        assert_eq!(short(f64::NEG_INFINITY), "-inf");
        assert_eq!(short(-0.0), "0");
        assert!(short(f64::MAX).len() < 30);
    }

    #[test]
    fn sig_drops_noise() {
        assert_eq!(sig(0.825, 6), "0.825");
        assert_eq!(sig(std::f64::consts::TAU / 30.0, 6), "0.20944");
        assert_eq!(sig(30.000000000000004, 12), "30");
        assert_eq!(sig(9.9999996, 6), "10");
        assert_eq!(sig(1e-4, 6), "0.0001");
        assert_eq!(sig(62831.85307, 6), "62831.9");
        assert_eq!(sig(1e6, 6), "1e6");
        assert_eq!(sig(1.5e-7, 4), "1.5e-7");
        assert_eq!(sig(-0.0, 4), "0");
        assert_eq!(sig(3.4483196, 4), "3.448");
        assert_eq!(sig(std::f64::consts::TAU / 30.0, 12), "0.209439510239");
    }

    #[test]
    fn exact_round_trips() {
        for v in [0.1, 1.0 / 3.0, 1e-300, 123456789.0, -2.5] {
            assert_eq!(round_trip(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(round_trip(30.0), "30.0");
    }

    #[test]
    fn range_sentence() {
        assert_eq!(
            out_of_range("cable length l", -1.0, "m", 0.01, 100.0),
            "cable length l = -1 m is out of range: it must be between 0.01 and 100 m"
        );
        assert_eq!(
            out_of_range("--points", 0.0, "", 1.0, 1e5),
            "--points = 0 is out of range: it must be between 1 and 100000"
        );
        assert!(out_of_range("ω", f64::INFINITY, "rad/s", 1e-4, 10.0)
            .contains("ω = inf rad/s is not a finite number"));
    }
}
