//! [`FieldError`]: one input number or count that is not finite or is out of its range,
//! naming the field (as a path such as `aero.tables[3].k` or `flap.control.c`), and the
//! `check_*` functions that make one.
//!
//! It is the shared vocabulary of the input checks of the model ([`crate::ModelError`]),
//! of the aerodynamic settings (`asero-aero`), of the planform (`asero-wing`) and of the
//! p-k and k settings and sweeps (`asero-flutter`): each of their error types wraps it in
//! one transparent variant, so the messages are the same
//! whichever crate checks the field.
//!
//! ```
//! use asero_model::field::{self, FieldError};
//!
//! assert_eq!(field::check_positive("semichord", 2.0), Ok(2.0));
//! let e = field::check_positive("semichord", 0.0).unwrap_err();
//! assert!(matches!(e, FieldError::OutOfRange { .. }));
//! assert_eq!(e.to_string(), "semichord: value 0 is out of range: must be positive");
//! assert_eq!(field::check_finite("mach", f64::NAN).unwrap_err().to_string(), "mach: value NaN is not finite");
//! ```

use std::borrow::Cow;
use thiserror::Error;

/// A number or a count of an input that is not finite or is out of its allowed range.
/// Each variant names the field.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FieldError {
    /// A NaN or infinite number.
    #[error("{field}: value {} is not finite", number(*.value))]
    NonFinite {
        /// The field, e.g. `stiffness[1][0]`.
        field: String,
        /// The value.
        value: f64,
    },
    /// A number outside its allowed range.
    #[error("{field}: value {} is out of range: {reason}", number(*.value))]
    OutOfRange {
        /// The field.
        field: String,
        /// The value.
        value: f64,
        /// The allowed range, in words (`"must be positive"`, or formatted with the
        /// neighbouring value, as a planform's increasing stations are).
        reason: Cow<'static, str>,
    },
    /// A count or a list length outside its allowed range (numbers of modes, of Ritz
    /// functions, of beam stations, …).
    #[error("{field}: {value} is out of range: {reason}")]
    CountOutOfRange {
        /// The field.
        field: String,
        /// The count.
        value: usize,
        /// The allowed range, in words.
        reason: Cow<'static, str>,
    },
}

/// `x` if it is finite, else [`FieldError::NonFinite`].
pub fn check_finite(field: &str, x: f64) -> Result<f64, FieldError> {
    if x.is_finite() { Ok(x) } else { Err(FieldError::NonFinite { field: field.into(), value: x }) }
}

/// The largest magnitude a model entry may have, and the reciprocal of the smallest a
/// positive physical scalar (semichord, actuator coefficient, gust σ and scale length) may
/// have. The assembly multiplies up to four such numbers with a flight condition
/// (`q b² / V² · A2`, `R V / b`, `a0` of an actuator in the state matrix); within `10^±100`
/// those products stay far inside `f64` (`10^±308`), and every unit system users model in
/// (SI, ft-slug, in-slinch: stiffnesses to `10^14`, actuator `a0 = ω³` to `10^12`) is
/// many orders inside. Beyond it, the products overflow to `inf` or lose every digit.
pub const MAX_MAGNITUDE: f64 = 1e100;

/// `x` if it is finite and `|x| ≤` [`MAX_MAGNITUDE`], else [`FieldError::NonFinite`] or
/// [`FieldError::OutOfRange`].
pub fn check_magnitude(field: &str, x: f64) -> Result<f64, FieldError> {
    check_finite(field, x)?;
    if x.abs() <= MAX_MAGNITUDE {
        Ok(x)
    } else {
        Err(FieldError::OutOfRange {
            field: field.into(),
            value: x,
            reason: "its magnitude exceeds 1e100 (the products of the state-space assembly would overflow); rescale the model's units".into(),
        })
    }
}

/// A positive physical scalar: finite, `> 0`, within `[1/MAX_MAGNITUDE, MAX_MAGNITUDE]`
/// ([`MAX_MAGNITUDE`]: its reciprocal enters the assembly too, e.g. `V / L` of a gust
/// filter, `1 / b`).
pub fn check_physical(field: &str, x: f64) -> Result<f64, FieldError> {
    check_positive(field, x)?;
    if (1.0 / MAX_MAGNITUDE..=MAX_MAGNITUDE).contains(&x) {
        Ok(x)
    } else {
        Err(FieldError::OutOfRange {
            field: field.into(),
            value: x,
            reason: "must lie within 1e-100 .. 1e100 (its products and reciprocal enter the state-space assembly); rescale the model's units".into(),
        })
    }
}

/// A number as an error message shows it: as written (`0.5`, `-1`, `NaN`) where that is
/// short, in exponent form (`1e300`, `1e-300`) where Rust's shortest round-trip digits would
/// run to hundreds of characters.
pub fn number(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 24 { plain } else { format!("{x:e}") }
}

/// The decimal exponents [`significant`] prints without an exponent: after rounding,
/// magnitudes in `[10^-4, 10^6)` are plain. Below 1e-4 a plain number needs many leading
/// zeros; at 1e6 and above, more digits than six. Exponents, not magnitudes, are compared
/// (`10^-310` underflows).
pub const PLAIN_EXPONENTS: (i32, i32) = (-4, 6);

/// `x` rounded to `digits` significant digits (at least 1), trailing zeros dropped: plain
/// for magnitudes in `[1e-4, 1e6)` after rounding, otherwise `<mantissa>e<exponent>`
/// (`1.5e-7`, `-2e300`). Zero is `0` (also `-0`), NaN `NaN`, infinities `inf` and `-inf`.
pub fn significant(x: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    if x == 0.0 {
        return "0".into();
    }
    // Round once, in exponent form: the exponent after rounding decides the form
    // (999999.7 rounds to 1.00000e6, printed as 1e6, not as the 7-digit 1000000).
    let e_form = format!("{:.*e}", digits - 1, x);
    let (mantissa, exponent) = e_form.split_once('e').expect("Rust's {:e} has an exponent");
    let exponent: i32 = exponent.parse().expect("Rust's exponent is an integer");
    if (PLAIN_EXPONENTS.0..PLAIN_EXPONENTS.1).contains(&exponent) {
        // The exponent form's digits, with the decimal point moved: the same rounding.
        let (sign, m) = mantissa.strip_prefix('-').map_or(("", mantissa), |m| ("-", m));
        let d: String = m.chars().filter(|&c| c != '.').collect();
        let plain = if exponent >= 0 {
            let whole = exponent as usize + 1;
            if d.len() <= whole {
                format!("{d}{}", "0".repeat(whole - d.len()))
            } else {
                format!("{}.{}", &d[..whole], &d[whole..])
            }
        } else {
            format!("0.{}{d}", "0".repeat((-exponent - 1) as usize))
        };
        format!("{sign}{}", trim_zeros(&plain))
    } else {
        format!("{}e{exponent}", trim_zeros(mantissa))
    }
}

/// `1.500` → `1.5`, `2.000` → `2`; text without a decimal point is returned unchanged.
fn trim_zeros(text: &str) -> &str {
    if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.') } else { text }
}

/// `x` if it is finite and `> 0`, else [`FieldError::NonFinite`] or
/// [`FieldError::OutOfRange`] (`must be positive`).
pub fn check_positive(field: &str, x: f64) -> Result<f64, FieldError> {
    check_finite(field, x)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(FieldError::OutOfRange { field: field.into(), value: x, reason: "must be positive".into() })
    }
}

/// `x` if it is finite and `≥ 0`, else [`FieldError::NonFinite`] or
/// [`FieldError::OutOfRange`] (`must not be negative`).
pub fn check_non_negative(field: &str, x: f64) -> Result<f64, FieldError> {
    check_finite(field, x)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(FieldError::OutOfRange { field: field.into(), value: x, reason: "must not be negative".into() })
    }
}

/// A reduced frequency `k` if it is finite and `≥ 0`, else [`FieldError::NonFinite`] or
/// [`FieldError::OutOfRange`] (`reduced frequency must not be negative`). Sorting and the
/// steady table are [`crate::Model::validate`]'s.
pub fn check_reduced_frequency(field: &str, k: f64) -> Result<f64, FieldError> {
    check_finite(field, k)?;
    if k >= 0.0 {
        Ok(k)
    } else {
        Err(FieldError::OutOfRange {
            field: field.into(),
            value: k,
            reason: "reduced frequency must not be negative".into(),
        })
    }
}
