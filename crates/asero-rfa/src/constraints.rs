//! Constraint sets of Eqs. (26)–(28), as data.
//!
//! Every term `(i, j)` of `Q` gets three constraints (seed, "Aerodynamic Approximation
//! Constraints"):
//!
//! - `A_0 = Re Q(0)` (Eq. 26), always;
//! - either `Im Q̃(ik_g) = Im Q(ik_g)` at a tabulated `k_g ≠ 0`, or `A_1 = 0` (Eq. 27);
//! - either `Re Q̃(ik_f) = Re Q(ik_f)` at a tabulated `k_f ≠ 0`, or `A_2 = 0` (Eq. 28).
//!
//! Gust columns always have `A_2 = 0` (no `ẅ_g` term; the seed's remark before Eq. 4).
//!
//! A [`ConstraintSet`] is serde data. The presets are `regular` (data match at the
//! largest tabulated `k` for every term, as in the seed's example) and
//! `special(eliminated: [..])` (regular, plus the zero partitions that dynamic
//! residualization neglects, see [`ConstraintSet::Special`]); `custom(..)` applies
//! [`Override`]s to partitions on top of a preset. In RON:
//!
//! ```text
//! custom(
//!     base: special(eliminated: [3, 4]),
//!     overrides: [
//!         (rows: all, columns: gusts, a1: zero),
//!         (rows: modes([0]), columns: controls, a1: match_at(0.3), a2: match_at(0.3)),
//!     ],
//! )
//! ```
//!
//! [`ConstraintSet::resolve`] turns a set into one [`TermConstraint`] per term, checking
//! indices and `k` values against the data.

use crate::data::AeroData;
use crate::error::FitError;
use serde::{Deserialize, Serialize};

/// Which constraints each term of the fit satisfies (Eqs. 26–28).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ConstraintSet {
    /// Data match at the largest tabulated `k` for every term: `k_f = k_g = k_max`
    /// (`A_2 = 0` in gust columns).
    #[default]
    Regular,
    /// Regular, and zero the partitions that dynamic residualization neglects (seed,
    /// after Eq. 28): `[A_s1]_ee = [A_g1]_e = [A_s2]_re = [A_s2]_er = [A_s2]_ee = 0`, where
    /// `e` are the modes `eliminated` (rows and structural columns), `r` the others,
    /// `A_s` the structural columns and `A_g` the gust columns (`[A_g1]_e`: the `e` rows of
    /// the gust columns). So `A_1 = 0` in rows `e` of the structural columns `e` and of
    /// the gust columns, and `A_2 = 0` in every structural term whose row or column is in
    /// `e`.
    Special {
        /// 0-based indices of the modes to be eliminated.
        eliminated: Vec<usize>,
    },
    /// A preset with per-partition overrides, applied in order (a later one wins).
    Custom {
        /// The set the overrides start from (default `regular`).
        #[serde(default)]
        base: Box<ConstraintSet>,
        /// The overrides.
        #[serde(default)]
        overrides: Vec<Override>,
    },
}

/// The choice for one coefficient (`A_1` or `A_2`) in a partition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Coefficient {
    /// Data match at the largest tabulated `k`.
    MatchHighest,
    /// Data match at this `k`, which must be tabulated (to a relative `1e-9`) and not the
    /// steady table.
    MatchAt(f64),
    /// The coefficient is zero.
    Zero,
}

/// Rows a partition covers.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RowSelection {
    /// Every row.
    #[default]
    All,
    /// The rows of these modes (0-based).
    Modes(Vec<usize>),
}

/// Columns a partition covers.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ColumnSelection {
    /// Every column (an `a2` data match then skips the gust columns, whose `A_2` is 0).
    #[default]
    All,
    /// The structural columns.
    Structure,
    /// The control columns.
    Controls,
    /// The gust columns.
    Gusts,
    /// The structural columns of these modes (0-based).
    Modes(Vec<usize>),
    /// These columns of `Q` (0-based, counting modes, controls, gusts).
    Columns(Vec<usize>),
}

/// Set the choice for `A_1` and/or `A_2` on a partition `rows × columns` of `Q`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Override {
    /// The rows (default all).
    #[serde(default)]
    pub rows: RowSelection,
    /// The columns (default all).
    #[serde(default)]
    pub columns: ColumnSelection,
    /// The choice for `A_1` (Eq. 27); unchanged when absent.
    #[serde(default)]
    pub a1: Option<Coefficient>,
    /// The choice for `A_2` (Eq. 28); unchanged when absent. A data match is refused on an
    /// explicitly selected gust column.
    #[serde(default)]
    pub a2: Option<Coefficient>,
}

/// The resolved choice for one coefficient of one term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// Data match at table `table` (`k = k_table`): `Im` for `A_1` (Eq. 27), `Re` for
    /// `A_2` (Eq. 28).
    Match {
        /// Index of the table.
        table: usize,
        /// Its `k`.
        k: f64,
    },
    /// The coefficient is zero.
    Zero,
}

impl Rule {
    /// Whether this is a data match.
    pub fn is_match(&self) -> bool {
        matches!(self, Rule::Match { .. })
    }
}

/// The constraints of one term `(i, j)`, besides `A_0 = Re Q(0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TermConstraint {
    /// Eq. (27): `Im` match at `k_g`, or `A_1 = 0`.
    pub a1: Rule,
    /// Eq. (28): `Re` match at `k_f`, or `A_2 = 0`.
    pub a2: Rule,
}

/// One [`TermConstraint`] per term of `Q`, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct TermConstraints {
    n_rows: usize,
    n_columns: usize,
    terms: Vec<TermConstraint>,
}

impl TermConstraints {
    /// The constraints of term `(i, j)`.
    pub fn get(&self, i: usize, j: usize) -> TermConstraint {
        assert!(i < self.n_rows && j < self.n_columns, "term ({i}, {j}) outside {}x{}", self.n_rows, self.n_columns);
        self.terms[i * self.n_columns + j]
    }

    /// `n_s`.
    pub fn n_rows(&self) -> usize {
        self.n_rows
    }

    /// `n_q`.
    pub fn n_columns(&self) -> usize {
        self.n_columns
    }
}

fn tabulated_list(data: &AeroData) -> String {
    data.k().iter().map(|k| format!("{k}")).collect::<Vec<_>>().join(", ")
}

fn resolve_coefficient(c: &Coefficient, data: &AeroData, field: &str) -> Result<Rule, FitError> {
    let n = data.n_tables();
    match c {
        Coefficient::Zero => Ok(Rule::Zero),
        Coefficient::MatchHighest => Ok(Rule::Match { table: n - 1, k: data.k_max() }),
        Coefficient::MatchAt(k) => {
            let k = *k;
            let found = data.k().iter().position(|&kl| (kl - k).abs() <= 1e-9 * k.abs().max(kl.abs()).max(1e-300));
            match found {
                None => Err(FitError::ConstraintK {
                    field: field.into(),
                    k,
                    reason: "is not a tabulated reduced frequency",
                    tabulated: tabulated_list(data),
                }),
                Some(0) => Err(FitError::ConstraintK {
                    field: field.into(),
                    k,
                    reason: "is the steady table; a data match needs k != 0 (Eqs. 27-28)",
                    tabulated: tabulated_list(data),
                }),
                Some(l) => Ok(Rule::Match { table: l, k: data.k()[l] }),
            }
        }
    }
}

fn check_indices(list: &[usize], count: usize, what: &'static str, field: &str) -> Result<(), FitError> {
    for (n, &i) in list.iter().enumerate() {
        if i >= count {
            return Err(FitError::IndexOutOfRange { field: format!("{field}[{n}]"), index: i, count, what });
        }
        if let Some(m) = list[..n].iter().position(|&x| x == i) {
            return Err(FitError::Constraint {
                field: format!("{field}[{n}]"),
                message: format!("index {i} is listed twice (also at [{m}])"),
            });
        }
    }
    Ok(())
}

impl ConstraintSet {
    /// The default constraints for a model: [`ConstraintSet::Regular`], with `A_1` of the
    /// structural columns of its rigid-body modes ([`asero_model::rigid_body_modes`])
    /// matched at the lowest tabulated `k ≠ 0` instead of `k_max` (Eq. 27's free choice of
    /// `k_g`), a [`ConstraintSet::Custom`] with one override; plain `Regular` for a model
    /// without rigid-body modes or with one unsteady table.
    ///
    /// Why: a rigid-body mode's column has no aerodynamic stiffness to speak of (a free
    /// roll: `Re Q(0)` is zero there), so near `p = 0` its aerodynamics are its damping
    /// `Im Q(ik)/k` as `k → 0` — the roll damping of a wing on a roll sting. The state
    /// space's static divergence is then where `det` of `K_s − q A_0` with that column
    /// replaced by the fit's damping slope `A_1 + D(−R)⁻¹E` vanishes, which the seed's
    /// regular match at `k_max` leaves to the least squares. Measured on the default model
    /// (`asero flutter fixtures/fighter-wing.ron --velocity 300`): the regular fit's
    /// divergence is 628,995 Pa, 10 % below the independent criterion with the tabulated
    /// damping at `k = 0.02` (701,877 Pa) and the p-k method's 701,953 Pa; with this default
    /// 702,045 Pa (+0.02 %), while its flutter point moves towards the p-k one (1.39 % →
    /// 0.74 % in `q`) and the normalized fit error is unchanged (3.1425e-3 → 3.1424e-3).
    /// The study, which reproduces the seed's example, gives `regular` explicitly.
    pub fn for_model(model: &asero_model::Model) -> ConstraintSet {
        let rigid = asero_model::rigid_body_modes(model);
        match model.k_lowest_unsteady() {
            Some(k) if !rigid.is_empty() && k < model.k_max() => ConstraintSet::Custom {
                base: Box::new(ConstraintSet::Regular),
                overrides: vec![Override {
                    rows: RowSelection::All,
                    columns: ColumnSelection::Modes(rigid),
                    a1: Some(Coefficient::MatchAt(k)),
                    a2: None,
                }],
            },
            _ => ConstraintSet::Regular,
        }
    }

    /// Resolves the set against the data: one [`TermConstraint`] per term, with every
    /// index and `k` checked. Errors name the field, e.g.
    /// `constraints.special.eliminated[1]` or `constraints.custom.overrides[0].a1`.
    pub fn resolve(&self, data: &AeroData) -> Result<TermConstraints, FitError> {
        let (ns, nq) = (data.n_modes(), data.n_columns());
        let mut out = TermConstraints {
            n_rows: ns,
            n_columns: nq,
            terms: vec![TermConstraint { a1: Rule::Zero, a2: Rule::Zero }; ns * nq],
        };
        self.resolve_into(data, "constraints", &mut out)?;
        Ok(out)
    }

    fn resolve_into(&self, data: &AeroData, field: &str, out: &mut TermConstraints) -> Result<(), FitError> {
        let (ns, nq) = (data.n_modes(), data.n_columns());
        let highest = Rule::Match { table: data.n_tables() - 1, k: data.k_max() };
        let regular = |out: &mut TermConstraints| {
            for i in 0..ns {
                for j in 0..nq {
                    out.terms[i * nq + j] =
                        TermConstraint { a1: highest, a2: if data.is_gust_column(j) { Rule::Zero } else { highest } };
                }
            }
        };
        match self {
            ConstraintSet::Regular => regular(out),
            ConstraintSet::Special { eliminated } => {
                let f = format!("{field}.special.eliminated");
                check_indices(eliminated, ns, "modes", &f)?;
                regular(out);
                let is_e = |m: usize| eliminated.contains(&m);
                for i in 0..ns {
                    for j in 0..nq {
                        let t = &mut out.terms[i * nq + j];
                        let structural = j < ns;
                        // [A_s1]_ee = 0 and [A_g1]_e = 0.
                        if is_e(i) && ((structural && is_e(j)) || data.is_gust_column(j)) {
                            t.a1 = Rule::Zero;
                        }
                        // [A_s2]_re = [A_s2]_er = [A_s2]_ee = 0.
                        if structural && (is_e(i) || is_e(j)) {
                            t.a2 = Rule::Zero;
                        }
                    }
                }
            }
            ConstraintSet::Custom { base, overrides } => {
                let f = format!("{field}.custom");
                base.resolve_into(data, &format!("{f}.base"), out)?;
                for (n, o) in overrides.iter().enumerate() {
                    let of = format!("{f}.overrides[{n}]");
                    let rows: Vec<usize> = match &o.rows {
                        RowSelection::All => (0..ns).collect(),
                        RowSelection::Modes(m) => {
                            check_indices(m, ns, "modes", &format!("{of}.rows.modes"))?;
                            m.clone()
                        }
                    };
                    let (cols, explicit): (Vec<usize>, bool) = match &o.columns {
                        ColumnSelection::All => ((0..nq).collect(), false),
                        ColumnSelection::Structure => ((0..ns).collect(), true),
                        ColumnSelection::Controls => ((ns..ns + data.n_controls()).collect(), true),
                        ColumnSelection::Gusts => ((ns + data.n_controls()..nq).collect(), true),
                        ColumnSelection::Modes(m) => {
                            check_indices(m, ns, "modes", &format!("{of}.columns.modes"))?;
                            (m.clone(), true)
                        }
                        ColumnSelection::Columns(c) => {
                            check_indices(c, nq, "columns", &format!("{of}.columns.columns"))?;
                            (c.clone(), true)
                        }
                    };
                    let a1 = o.a1.as_ref().map(|c| resolve_coefficient(c, data, &format!("{of}.a1"))).transpose()?;
                    let a2 = o.a2.as_ref().map(|c| resolve_coefficient(c, data, &format!("{of}.a2"))).transpose()?;
                    if let Some(rule) = a2 {
                        if rule.is_match() && explicit {
                            if let Some(&g) = cols.iter().find(|&&j| data.is_gust_column(j)) {
                                return Err(FitError::Constraint {
                                    field: format!("{of}.a2"),
                                    message: format!(
                                        "column {g} is a gust column, whose A2 is always 0 (no gust-acceleration term); \
                                         a data match for A2 cannot be set there"
                                    ),
                                });
                            }
                        }
                    }
                    for &i in &rows {
                        for &j in &cols {
                            let t = &mut out.terms[i * nq + j];
                            if let Some(r) = a1 {
                                t.a1 = r;
                            }
                            if let Some(r) = a2 {
                                if !data.is_gust_column(j) {
                                    t.a2 = r;
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }
}
