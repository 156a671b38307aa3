//! The numbers and words people read, in one leaf that report, plot, ensemble,
//! rates, sim and the boundaries import: how tables print a number, how sentences
//! for students round one, shares, lists and capitals. It imports nothing of the
//! crate.

/// A number as every table prints it: four decimals, or three significant digits
/// in exponent form outside [1e-3, 1e4).
pub fn num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

/// [`num`], or "-" for a missing number.
pub fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), num)
}

/// A number rounded to three significant digits and written as briefly as it
/// reads (0.11, 40, 1230, 0.000123): what sentences for students show.
pub fn sig3(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    // Through the exponent form, which rounds to the digits asked for.
    let rounded: f64 = format!("{v:.2e}").parse().unwrap_or(v);
    format!("{rounded}")
}

/// A number rounded to four significant digits and written as briefly as it
/// reads (0.1235, 64, 1235, 1.235e-7), as a browser writes such a number: what the
/// page's readouts and the ensemble's table show.
pub fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let rounded: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    if (1e-6..1e21).contains(&rounded.abs()) {
        return format!("{rounded}");
    }
    // Outside that range a browser writes the exponent form, with its sign.
    let text = format!("{rounded:e}");
    match text.split_once('e') {
        Some((m, e)) if !e.starts_with('-') => format!("{m}e+{e}"),
        _ => text,
    }
}

/// A value as the page's readouts and chart tables show it: four significant
/// digits, in exponent form from 1e5 and below 1e-3 ("1.234e+5"), as a browser
/// writes such a number.
pub fn reading(v: f64) -> String {
    if v.is_finite() && (v.abs() >= 1e5 || (v != 0.0 && v.abs() < 1e-3)) {
        let text = format!("{v:.3e}");
        return match text.split_once('e') {
            Some((m, e)) if !e.starts_with('-') => format!("{m}e+{e}"),
            _ => text,
        };
    }
    sig4(v)
}

/// A number for a sentence: three significant digits, in exponent form below
/// 1e-3 and from 1e5 ("1.2e-5").
pub fn brief(v: f64) -> String {
    if v != 0.0 && v.is_finite() && (v.abs() < 1e-3 || v.abs() >= 1e5) {
        format!("{v:.1e}")
    } else {
        sig3(v)
    }
}

/// `v` for a sentence with its unit, if any.
pub fn with_unit(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        brief(v)
    } else {
        format!("{} {unit}", brief(v))
    }
}

/// A share of 0..1 as a percentage for a sentence.
pub fn percent(share: f64) -> String {
    let p = share * 100.0;
    if p == 0.0 {
        "0 %".into()
    } else if p < 1.0 {
        "under 1 %".into()
    } else {
        format!("{p:.0} %")
    }
}

/// A rate in words, in Hz or kHz: "100 Hz", "20 kHz", "2.5 kHz".
pub fn hertz(v: f64) -> String {
    if v.abs() >= 1000.0 {
        format!("{} kHz", v / 1000.0)
    } else {
        format!("{v} Hz")
    }
}

/// "a", "a and b", "a, b and c".
pub fn listed(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// `text` with its first letter in upper case.
pub fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_and_sentences_round_their_own_way() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(0.78213), "0.7821");
        assert_eq!(num(23456.0), "2.346e4");
        assert_eq!(num(0.000123), "1.230e-4");
        assert_eq!(opt(None), "-");
        assert_eq!(sig3(0.11234), "0.112");
        assert_eq!(sig3(1234.5), "1230");
        assert_eq!(sig4(0.123456), "0.1235");
        assert_eq!(sig4(64.0), "64");
        assert_eq!(sig4(f64::NAN), "NaN");
        assert_eq!(sig4(1.23456e-7), "1.235e-7");
        assert_eq!(sig4(0.0000123456), "0.00001235");
        assert_eq!(sig4(-2.5e22), "-2.5e+22");
        assert_eq!(reading(123456.0), "1.235e+5");
        assert_eq!(reading(0.00012345), "1.234e-4");
        assert_eq!(reading(12.3456), "12.35");
        assert_eq!(reading(0.0), "0");
        assert_eq!(brief(0.000012), "1.2e-5");
        assert_eq!(brief(123456.0), "1.2e5");
        assert_eq!(with_unit(2.0, "s"), "2 s");
        assert_eq!(percent(0.004), "under 1 %");
        assert_eq!(percent(0.5), "50 %");
        assert_eq!(listed(&["a".into(), "b".into(), "c".into()]), "a, b and c");
        assert_eq!(capitalised("joint 1"), "Joint 1");
        assert_eq!(hertz(100.0), "100 Hz");
        assert_eq!(hertz(20_000.0), "20 kHz");
    }
}
