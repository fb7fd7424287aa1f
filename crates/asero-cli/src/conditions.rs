//! Flight conditions as users give them to `asero flutter`: altitudes of the 1976 U.S.
//! Standard Atmosphere (`--altitude`, lists and ranges, in m, km, ft or the model's length
//! unit), equivalent airspeeds (`--eas`), lists of densities (`--density 1.225,0.9`) and
//! of Mach sets (`--mach 0.5,0.8`): each combination is one [`Condition`], a speed (or q)
//! sweep of its own. The atmosphere is computed in SI ([`asero_atmosphere`]) and
//! converted into the model's `units`; a model without `units` cannot take an altitude or
//! an EAS, and the error says how to state them.

use crate::args::SweepArgs;
use crate::numbers::sig;
use anyhow::{Context, Result, bail};
use asero_atmosphere::{Altitude, SEA_LEVEL_DENSITY, standard_atmosphere};
use asero_flutter::Sweep;
use asero_model::{Model, Units};
use serde::Serialize;

/// Most flight conditions of one `asero flutter` run (Mach sets × altitudes or densities):
/// 500. Each is a full sweep (a second or more on a large model), and FLFACT lists in
/// practice hold up to a few dozen values.
pub const MAX_CONDITIONS: usize = 500;

/// The flight-condition options of `asero flutter` (with `--density`, `--v-min`,
/// `--v-max` of the sweep and `--mach` of the fit options).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct ConditionArgs {
    /// Altitudes of speed sweeps in the 1976 U.S. Standard Atmosphere (-5 to 86 km): a
    /// list (`0,5000,10000`) and ranges `FROM:TO:STEP` (`0:20km:2km`); each number may end
    /// in `m`, `km` or `ft`, a bare number is in the model's length unit. Needs the model's
    /// `units`. Each altitude is a speed sweep at its density (with --v-max, or the
    /// matched-point analysis).
    #[arg(long, value_name = "H[,H..|FROM:TO:STEP]", value_delimiter = ',', allow_hyphen_values = true,
          value_parser = parse_altitudes, conflicts_with_all = ["density", "velocity"])]
    pub altitude: Vec<Vec<Length>>,
    /// What `--altitude` means: geometric (height above sea level, the 1976 standard's
    /// tables) or geopotential (its equations' H; the pressure altitude of an altimeter
    /// in the standard atmosphere). They differ by Z^2/r0: 19 m at 11 km.
    #[arg(long, value_enum, default_value_t = AltitudeKind::Geometric)]
    pub altitude_kind: AltitudeKind,
    /// The speeds of --v-min and --v-max are equivalent airspeeds, EAS = V (rho/rho0)^(1/2)
    /// with rho0 = 1.225 kg/m^3 in the model's units (needs the model's `units`).
    #[arg(long, requires = "v_max")]
    pub eas: bool,
    /// The matched-point analysis: at each Mach number (--mach, or the model's first
    /// set), the altitude of --altitude's range (default 0:20km:1km) where the flutter
    /// speed equals Mach times the speed of sound (docs/flight-conditions.md).
    #[arg(long, conflicts_with_all = ["eas", "density", "velocity", "loci"])]
    pub matched_point: bool,
}

/// `--altitude-kind`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AltitudeKind {
    /// Height above sea level `Z`.
    #[default]
    Geometric,
    /// Geopotential altitude `H`.
    Geopotential,
}

/// A length as written on the command line: a number with an optional unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Length {
    /// The number as written.
    pub value: f64,
    /// `m`, `km`, `ft`, or none (the model's length unit).
    pub unit: Option<LengthUnit>,
}

/// The units `--altitude` takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LengthUnit {
    /// Metre.
    M,
    /// Kilometre.
    Km,
    /// International foot, 0.3048 m.
    Ft,
}

impl Length {
    /// In metres, with the model's length unit for a bare number.
    pub fn metres(self, units: Units) -> f64 {
        self.value
            * match self.unit {
                Some(LengthUnit::M) => 1.0,
                Some(LengthUnit::Km) => 1000.0,
                Some(LengthUnit::Ft) => 0.3048,
                None => units.length_in_m(),
            }
    }

    /// The unit's name (`m`, `km`, `ft`, or the model's length unit).
    pub fn unit_name(self, units: Units) -> String {
        match self.unit {
            Some(LengthUnit::M) => "m".into(),
            Some(LengthUnit::Km) => "km".into(),
            Some(LengthUnit::Ft) => "ft".into(),
            None => units.length().into(),
        }
    }

    /// As written, with the unit (the model's for a bare number): `5 km`, `3000 m`.
    fn written(self, units: Units) -> String {
        // Six significant digits as the tables print them (`10000 ft`; the limits' own
        // formatting printed `1e4 ft` in the report's header).
        format!("{} {}", crate::numbers::sig(self.value), self.unit_name(units))
    }
}

fn parse_length(text: &str) -> Result<Length, String> {
    let t = text.trim();
    let (number, unit) = if let Some(n) = t.strip_suffix("km") {
        (n, Some(LengthUnit::Km))
    } else if let Some(n) = t.strip_suffix("ft") {
        (n, Some(LengthUnit::Ft))
    } else if let Some(n) = t.strip_suffix('m') {
        (n, Some(LengthUnit::M))
    } else {
        (t, None)
    };
    let value: f64 = number
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not an altitude (a number, optionally ending in m, km or ft)"))?;
    // ±1e9 of any unit is far outside the atmosphere; the atmosphere's own range check
    // names the altitude after conversion.
    if !value.is_finite() || value.abs() > 1e9 {
        return Err(format!("altitude '{text}' is not a finite number of at most 1e9"));
    }
    Ok(Length { value, unit })
}

/// One item of `--altitude`: a value, or `FROM:TO:STEP` expanded (at most
/// [`MAX_CONDITIONS`] values).
fn parse_altitudes(text: &str) -> Result<Vec<Length>, String> {
    let parts: Vec<&str> = text.split(':').collect();
    match parts.as_slice() {
        [one] => Ok(vec![parse_length(one)?]),
        [from, to, step] => {
            let (mut from, mut to, mut step) = (parse_length(from)?, parse_length(to)?, parse_length(step)?);
            // One unit for the range: a bare number takes the unit of the others
            // (`0:20km:1km`); two different units are refused.
            let mut given = [from.unit, to.unit, step.unit].into_iter().flatten();
            let unit = given.next();
            if given.any(|u| Some(u) != unit) {
                return Err(format!("'{text}': give FROM, TO and STEP in one unit"));
            }
            (from.unit, to.unit, step.unit) = (unit, unit, unit);
            if step.value <= 0.0 || to.value < from.value {
                return Err(format!("'{text}': a range FROM:TO:STEP needs FROM <= TO and STEP > 0"));
            }
            let count = ((to.value - from.value) / step.value + 1e-9).floor() + 1.0;
            if count > MAX_CONDITIONS as f64 {
                return Err(format!("'{text}': {count} altitudes; at most {MAX_CONDITIONS} ({})", crate::limits::FILE));
            }
            Ok((0..count as usize)
                .map(|i| Length { value: from.value + i as f64 * step.value, unit: from.unit })
                .collect())
        }
        _ => Err(format!("'{text}': an altitude is a number or a range FROM:TO:STEP")),
    }
}

/// The atmosphere at one altitude, in the model's units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AtmosphereAt {
    /// The altitude as given (`5000m`, `36000ft`, `3000` in model units).
    pub altitude: String,
    /// The altitude in metres.
    pub altitude_m: f64,
    /// Geometric or geopotential.
    pub altitude_kind: AltitudeKind,
    /// Density, model units.
    pub density: f64,
    /// Speed of sound, model units.
    pub speed_of_sound: f64,
    /// Pressure, Pa.
    pub pressure_pa: f64,
    /// Temperature, K.
    pub temperature_k: f64,
}

/// The standard atmosphere at `h`, converted to `units`.
pub fn atmosphere(h: Length, kind: AltitudeKind, units: Units) -> Result<AtmosphereAt> {
    let metres = h.metres(units);
    let altitude = match kind {
        AltitudeKind::Geometric => Altitude::Geometric(metres),
        AltitudeKind::Geopotential => Altitude::Geopotential(metres),
    };
    let a = standard_atmosphere(altitude).with_context(|| format!("--altitude {}", h.written(units)))?;
    Ok(AtmosphereAt {
        altitude: h.written(units),
        altitude_m: metres,
        altitude_kind: kind,
        density: a.density / units.density_in_kg_m3(),
        speed_of_sound: a.speed_of_sound / units.length_in_m(),
        pressure_pa: a.pressure,
        temperature_k: a.temperature,
    })
}

/// The sea-level density `ρ0` of the equivalent airspeed in the model's units, `None`
/// where the model does not state them.
pub fn sea_level_density(model: &Model) -> Option<f64> {
    model.units.map(|u| SEA_LEVEL_DENSITY / u.density_in_kg_m3())
}

/// The model's unit system, or the error that says how to state it.
pub fn units_for(model: &Model, what: &str) -> Result<Units> {
    model.units.with_context(|| {
        format!(
            "{what} needs the model's unit system, and the model '{}' does not state it: add `units: si` \
             (or mm_tonne, ft_slug, in_slinch) to the model file (docs/model-format.md)",
            model.name
        )
    })
}

/// One flight condition of a run: a Mach set and a sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Condition {
    /// The Mach number of the set used.
    pub mach: f64,
    /// The altitude and its atmosphere, for `--altitude`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub atmosphere: Option<AtmosphereAt>,
    /// The swept range (true air speeds; with `--eas` converted from the EAS given).
    pub sweep: Sweep,
    /// With `--eas`: the EAS range given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eas_range: Option<(f64, f64)>,
}

impl Condition {
    /// The condition in words, for the header of its report.
    pub fn header(&self, units: Option<Units>) -> String {
        let mut s = format!("Mach {}", self.mach);
        let (rho, vel) = units.map_or(("model units", "model units"), |u| (u.density(), u.velocity()));
        match (&self.atmosphere, self.sweep) {
            (Some(a), _) => {
                s += &format!(
                    ", altitude {} ({}): density {} {rho}, speed of sound {} {vel}",
                    a.altitude,
                    match a.altitude_kind {
                        AltitudeKind::Geometric => "geometric",
                        AltitudeKind::Geopotential => "geopotential",
                    },
                    sig(a.density),
                    sig(a.speed_of_sound),
                )
            }
            (None, Sweep::Velocity { density, .. }) => s += &format!(", density {} {rho}", sig(density)),
            (None, Sweep::DynamicPressure { velocity, .. }) => s += &format!(", V = {} {vel}", sig(velocity)),
        }
        if let Some((lo, hi)) = self.eas_range {
            s += &format!(", EAS {} to {} {vel}", sig(lo), sig(hi));
        }
        s
    }
}

/// The conditions of `asero flutter`: each Mach set of `mach` (the model's first set when
/// empty) times each altitude of `c` or density of `sweep` (one sweep without either).
pub fn conditions(model: &Model, mach: &[f64], sweep: &SweepArgs, c: &ConditionArgs) -> Result<Vec<Condition>> {
    let machs: Vec<f64> = if mach.is_empty() { vec![model.aero.mach] } else { mach.to_vec() };
    for &m in &machs {
        model.at_mach(m).with_context(|| format!("--mach {m}"))?;
    }
    let altitudes: Vec<Length> = c.altitude.iter().flatten().copied().collect();
    let per_mach: Vec<(Option<AtmosphereAt>, Option<f64>)> = if !altitudes.is_empty() {
        let units = units_for(model, "--altitude")?;
        altitudes.iter().map(|&h| Ok((Some(atmosphere(h, c.altitude_kind, units)?), None))).collect::<Result<_>>()?
    } else if sweep.density.len() > 1 {
        sweep.density.iter().map(|&d| (None, Some(d))).collect()
    } else {
        vec![(None, None)]
    };
    let count = machs.len() * per_mach.len();
    if count > MAX_CONDITIONS {
        bail!(
            "{count} flight conditions (Mach sets x altitudes or densities); at most {MAX_CONDITIONS} ({})",
            crate::limits::FILE
        );
    }
    let rho0 = if c.eas {
        Some(sea_level_density(model).map_or_else(|| units_for(model, "--eas").map(|_| 0.0), Ok)?)
    } else {
        None
    };
    let mut out = Vec::with_capacity(count);
    for &m in &machs {
        for (atm, density) in &per_mach {
            let base = match (atm, density) {
                (Some(a), _) => velocity_sweep(sweep, a.density)?,
                (None, Some(d)) => velocity_sweep(sweep, *d)?,
                (None, None) => sweep.sweep()?,
            };
            let (sweep, eas_range) = match (rho0, base) {
                (Some(rho0), Sweep::Velocity { density, v_min, v_max }) => {
                    let tas = (rho0 / density).sqrt();
                    (Sweep::Velocity { density, v_min: v_min * tas, v_max: v_max * tas }, Some((v_min, v_max)))
                }
                (Some(_), Sweep::DynamicPressure { .. }) => bail!(
                    "--eas: equivalent airspeeds need a speed sweep (--density or --altitude with --v-max), not a q sweep"
                ),
                (None, s) => (s, None),
            };
            out.push(Condition { mach: m, atmosphere: atm.clone(), sweep, eas_range });
        }
    }
    Ok(out)
}

/// The speed sweep of `sweep`'s `--v-min`/`--v-max` at `density`.
fn velocity_sweep(sweep: &SweepArgs, density: f64) -> Result<Sweep> {
    let Some(v_max) = sweep.v_max else {
        bail!("--altitude and a list of --density need --v-max (the top of each speed sweep)")
    };
    Ok(Sweep::Velocity { density, v_min: sweep.v_min.unwrap_or(v_max / 20.0), v_max })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An altitude is written as the tables write numbers (it read `1e4 ft` in headers).
    #[test]
    fn altitudes_are_written_in_plain_digits() {
        let h = |text: &str| parse_altitudes(text).unwrap()[0].written(Units::FtSlug);
        assert_eq!(h("10000"), "10000 ft");
        assert_eq!(h("36089ft"), "36089 ft");
        assert_eq!(h("11km"), "11 km");
        assert_eq!(h("0.5km"), "0.5 km");
    }

    #[test]
    fn altitudes_parse_with_units_and_ranges() {
        assert_eq!(parse_altitudes("5000").unwrap(), vec![Length { value: 5000.0, unit: None }]);
        assert_eq!(parse_altitudes("11km").unwrap()[0].metres(Units::FtSlug), 11_000.0);
        assert_eq!(parse_altitudes("36089ft").unwrap()[0].metres(Units::Si), 36089.0 * 0.3048);
        assert_eq!(parse_altitudes("1000").unwrap()[0].metres(Units::InSlinch), 25.4);
        let r = parse_altitudes("0:10km:2.5km").unwrap();
        assert_eq!(r.iter().map(|l| l.value).collect::<Vec<_>>(), vec![0.0, 2.5, 5.0, 7.5, 10.0]);
        assert_eq!(parse_altitudes("0:10km:2.5km").unwrap(), parse_altitudes("0km:10:2.5").unwrap());
        assert!(parse_altitudes("0:10km:2.5").unwrap().iter().all(|l| l.unit == Some(LengthUnit::Km)));
        for bad in
            ["", "nan", "1e308", "5 miles", "0:1km:0km", "10:0:1", "0:1000m:1km", "0:1km:100ft", "1:2", "0:1e6:1"]
        {
            assert!(parse_altitudes(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_atmosphere_is_converted_into_the_models_units() {
        // 11 km in ft-slug: 0.36480 kg/m^3 = 7.0783e-4 slug/ft^3, 295.15 m/s = 968.34 ft/s
        // (the standard's English tables: 7.0784E-04 at 36089 ft; the factors are exact).
        let h = Length { value: 11.0, unit: Some(LengthUnit::Km) };
        let si = atmosphere(h, AltitudeKind::Geometric, Units::Si).unwrap();
        let ft = atmosphere(h, AltitudeKind::Geometric, Units::FtSlug).unwrap();
        assert!((ft.density * Units::FtSlug.density_in_kg_m3() / si.density - 1.0).abs() < 1e-14);
        assert!((ft.speed_of_sound * 0.3048 / si.speed_of_sound - 1.0).abs() < 1e-14);
        assert!((ft.density / 7.0783e-4 - 1.0).abs() < 2e-4, "{}", ft.density);
        let e = atmosphere(Length { value: 90.0, unit: Some(LengthUnit::Km) }, AltitudeKind::Geometric, Units::Si)
            .unwrap_err();
        assert!(format!("{e:#}").contains("--altitude 90 km") && format!("{e:#}").contains("outside"), "{e:#}");
    }
}
