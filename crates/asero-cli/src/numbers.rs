//! Numbers and quantities as a user reads them in text output (JSON keeps full precision).
//!
//! Rust's `{}` prints the shortest text that reads back to the same `f64`, so arithmetic
//! noise shows (`1.1468000000000002e-7`), and a large or small number is printed without an
//! exponent (`1e300` as 301 digits). [`sig`] prints [`SIGNIFICANT`] significant digits,
//! trailing zeros dropped, in plain form for magnitudes in `[1e-4, 1e6)` and in exponent
//! form outside (`1.1468e-7`, `1e300`); [`sig_digits`] takes the number of digits.
//! [`Quantities`] names the units of speeds, densities, dynamic pressures and lengths from
//! the model's `units` field ("model units" when the model does not state it), and
//! [`sweep`] describes a swept range in words.

use asero_flutter::Sweep;
use asero_model::Units;

/// Significant digits of [`sig`]: enough for flutter speeds and frequencies read off a
/// table (the fits and searches behind them are good to about 1e-6 at best), few enough
/// that arithmetic noise (`…0000002`) never shows.
pub const SIGNIFICANT: usize = 6;

/// The magnitude from which [`sig`] writes an exponent, `10^`[`asero_model::field::PLAIN_EXPONENTS`]`.1`.
pub const PLAIN_MAX: f64 = 1e6;

/// `x` with [`SIGNIFICANT`] significant digits ([`sig_digits`]).
pub fn sig(x: f64) -> String {
    sig_digits(x, SIGNIFICANT)
}

/// `x` rounded to `digits` significant digits (at least 1), trailing zeros dropped: plain
/// for magnitudes in `[1e-4, 1e6)` after rounding, otherwise `<mantissa>e<exponent>`
/// (`1.5e-7`, `-2e300`). Zero is `0` (also `-0`), NaN `NaN`, infinities `inf` and `-inf`
/// ([`asero_model::field::significant`], which the libraries' messages use too).
pub fn sig_digits(x: f64, digits: usize) -> String {
    asero_model::field::significant(x, digits)
}

/// The two ends of a range, `a` and `b`, each with [`SIGNIFICANT`] digits, or with as many
/// more (up to 17) as they need to read differently when they differ: a step of 10⁻⁷ of
/// its ends printed as `between q = 9.92918 and 9.92918` (HA145B's forced steps at 3000 in/s,
/// helper-48).
pub fn sig_range(a: f64, b: f64) -> (String, String) {
    let mut digits = SIGNIFICANT;
    loop {
        let (x, y) = (sig_digits(a, digits), sig_digits(b, digits));
        if x != y || a == b || digits >= 17 {
            return (x, y);
        }
        digits += 1;
    }
}

/// The unit symbols of a model's quantities, from its `units` field; each is
/// `model units` when the model does not state its unit system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Quantities {
    /// Speeds (`m/s`, `ft/s`, …).
    pub velocity: &'static str,
    /// Densities (`kg/m^3`, `slug/ft^3`, …).
    pub density: &'static str,
    /// Dynamic pressures (`Pa`, `lbf/ft^2`, …).
    pub pressure: &'static str,
    /// Lengths (`m`, `ft`, …).
    pub length: &'static str,
}

/// What a unit is called when the model does not state its unit system.
pub const MODEL_UNITS: &str = "model units";

/// A unit as printed after a number: with its leading space, or nothing in model units
/// (where a table's header or legend says `model units` once).
pub fn unit_suffix(unit: &str) -> String {
    if unit == MODEL_UNITS { String::new() } else { format!(" {unit}") }
}

impl Quantities {
    /// The symbols of `units` (`None`: every one [`MODEL_UNITS`]).
    pub fn of(units: Option<Units>) -> Quantities {
        match units {
            Some(u) => {
                Quantities { velocity: u.velocity(), density: u.density(), pressure: u.pressure(), length: u.length() }
            }
            None => {
                Quantities { velocity: MODEL_UNITS, density: MODEL_UNITS, pressure: MODEL_UNITS, length: MODEL_UNITS }
            }
        }
    }
}

/// A swept range in words, with units: `speed sweep 22.5 to 450 m/s at density 1.225
/// kg/m^3`, or `dynamic-pressure sweep 0 to 5000 Pa at speed 150 m/s`.
pub fn sweep(s: &Sweep, units: Option<Units>) -> String {
    let u = Quantities::of(units);
    match *s {
        Sweep::Velocity { density, v_min, v_max } => format!(
            "speed sweep {} to {} {} at density {} {}",
            sig(v_min),
            sig(v_max),
            u.velocity,
            sig(density),
            u.density
        ),
        Sweep::DynamicPressure { velocity, q_min, q_max } => format!(
            "dynamic-pressure sweep {} to {} {} at speed {} {}",
            sig(q_min),
            sig(q_max),
            u.pressure,
            sig(velocity),
            u.velocity
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ends that differ read differently, with the fewest digits from six that do it; equal
    /// ends, and ends that differ at six digits, are `sig`'s.
    #[test]
    fn a_range_s_ends_read_apart() {
        assert_eq!(sig_range(9.929181234, 9.929182345), ("9.929181".into(), "9.929182".into()));
        assert_eq!(sig_range(1.0, 2.0), (sig(1.0), sig(2.0)));
        assert_eq!(sig_range(3.5, 3.5), (sig(3.5), sig(3.5)));
        let (a, b) = (1.0, 1.0 + f64::EPSILON);
        let (x, y) = sig_range(a, b);
        assert!(x != y && x.parse::<f64>().unwrap() == a && y.parse::<f64>().unwrap() == b, "{x} {y}");
    }

    /// The text reads back to `x` within half a unit in the last of `digits` digits: the
    /// identity that defines rounding to significant digits.
    fn reads_back(x: f64, digits: usize) {
        let text = sig_digits(x, digits);
        let y: f64 = text.parse().unwrap_or_else(|_| panic!("{text} parses"));
        // 10^e in two steps: 10^-310 alone underflows to 0 in `powi`.
        let e = x.abs().log10().floor() as i32 - digits as i32 + 1;
        let ulp = 10f64.powi(e + 20) * 1e-20;
        // Half a unit in the last digit, and 1e-12 relative for the parse's own rounding.
        assert!((y - x).abs() <= 0.5 * ulp * (1.0 + 1e-12) + 1e-12 * x.abs(), "{x} -> {text} -> {y}");
        let mantissa = text.split('e').next().unwrap();
        // Leading zeros are not significant, nor trailing zeros of a whole number (`10`).
        let whole = !mantissa.contains('.');
        let d = mantissa.trim_start_matches('-').replace('.', "");
        let d = d.trim_start_matches('0');
        let significant = if whole { d.trim_end_matches('0').len() } else { d.len() };
        assert!(significant <= digits, "{x} -> {text}: {significant} significant digits");
    }

    #[test]
    fn arithmetic_noise_is_rounded_away() {
        // Two units in the last place off 1.1468e-7: `{}` prints every digit of the noise.
        let noisy = 1.1468e-7 * (1.0 + 2.0 * f64::EPSILON);
        assert_ne!(noisy, 1.1468e-7);
        assert!(format!("{noisy}").len() > 20, "{noisy}");
        assert_eq!(sig(noisy), "1.1468e-7");
        assert_eq!(sig(0.1 + 0.2), "0.3");
    }

    #[test]
    fn large_and_small_numbers_take_an_exponent() {
        assert_eq!(sig(1e300), "1e300");
        assert_eq!(sig(-2.5e-300), "-2.5e-300");
        assert_eq!(sig(f64::MAX), "1.79769e308");
        assert_eq!(sig(5e-324), "4.94066e-324");
        assert_eq!(sig(123456.7), "123457");
        // Rounding moves 999999.7 to 1e6, outside the plain range.
        assert_eq!(sig(999_999.7), "1e6");
        assert_eq!(sig(0.0001), "0.0001");
        assert_eq!(sig(0.000_099_999_99), "0.0001");
        assert_eq!(sig(0.000_099_9), "9.99e-5");
    }

    #[test]
    fn the_plain_range_is_that_of_the_constants() {
        assert_eq!(10f64.powi(asero_model::field::PLAIN_EXPONENTS.1), PLAIN_MAX);
        assert_eq!(sig(0.999_999_9e-4), "0.0001");
        assert_eq!(sig(0.999_999e-4), "9.99999e-5");
    }

    #[test]
    fn plain_numbers_lose_trailing_zeros() {
        assert_eq!(sig(450.0), "450");
        assert_eq!(sig(22.5), "22.5");
        assert_eq!(sig(1.225), "1.225");
        assert_eq!(sig(-0.0), "0");
        assert_eq!(sig(f64::NAN), "NaN");
        assert_eq!(sig(f64::NEG_INFINITY), "-inf");
        assert_eq!(sig_digits(2.0 / 3.0, 0), "0.7");
        // Fewer digits than the whole part has: rounded to tens, not printed as 13.
        assert_eq!(sig_digits(12.64, 1), "10");
        assert_eq!(sig_digits(-987_654.0, 3), "-988000");
        assert_eq!(sig_digits(98_765.4, 2), "99000");
    }

    #[test]
    fn every_magnitude_reads_back_within_half_a_digit() {
        let mut x = 1.234_567_890_123e-310_f64;
        while x < 1e308 {
            for digits in [1, 3, 6, 10] {
                reads_back(x, digits);
                reads_back(-x * 0.987_654_321, digits);
            }
            x *= 7.31;
        }
    }

    #[test]
    fn a_sweep_reads_with_the_model_units() {
        let s = Sweep::Velocity { density: 1.225, v_min: 22.5, v_max: 450.0 };
        assert_eq!(sweep(&s, Some(Units::Si)), "speed sweep 22.5 to 450 m/s at density 1.225 kg/m^3");
        let q = Sweep::DynamicPressure { velocity: 150.0, q_min: 0.0, q_max: 5000.0 };
        assert_eq!(sweep(&q, None), "dynamic-pressure sweep 0 to 5000 model units at speed 150 model units");
        assert_eq!(sweep(&q, Some(Units::FtSlug)), "dynamic-pressure sweep 0 to 5000 lbf/ft^2 at speed 150 ft/s");
    }
}
