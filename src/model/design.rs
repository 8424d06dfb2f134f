//! Five-bar dimensions, their validation, and loading from TOML design files.
//!
//! A [`Design`] is always valid: it can only be made through [`Design::new`],
//! [`Design::from_toml_str`], [`Design::load`] or [`Design::builtin`], which check every
//! parameter and report the first problem as a specific [`DesignError`].

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::frame::CanonicalFrame;

/// The ten dimensions of a five-bar in the base frame (the paper's Table 1 layout).
///
/// A = (a_x, a_y), B = (b_x, b_y) are the ground pivots; l1 = |AC|, l2 = |CF|, l3 = |BD|,
/// l4 = |DF| are link lengths; the end effector P sits at (p, q) in the frame of link CF
/// (origin C, +x from C towards F, +y a quarter turn counter-clockwise from it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct DesignParams {
    /// x of ground pivot A, base frame.
    pub a_x: f64,
    /// y of ground pivot A, base frame.
    pub a_y: f64,
    /// x of ground pivot B, base frame.
    pub b_x: f64,
    /// y of ground pivot B, base frame.
    pub b_y: f64,
    /// Proximal link |AC| (driven by φ).
    pub l1: f64,
    /// Distal link |CF| of the left chain (carries P).
    pub l2: f64,
    /// Proximal link |BD| (driven by ψ).
    pub l3: f64,
    /// Distal link |DF| of the right chain.
    pub l4: f64,
    /// End-effector offset along CF.
    pub p: f64,
    /// End-effector offset normal to CF (counter-clockwise side).
    pub q: f64,
}

/// Names of the numeric fields, in file order.
pub const PARAM_NAMES: [&str; 10] = ["a_x", "a_y", "b_x", "b_y", "l1", "l2", "l3", "l4", "p", "q"];

impl DesignParams {
    /// The ten dimensions in [`PARAM_NAMES`] order.
    pub fn to_array(&self) -> [f64; 10] {
        [
            self.a_x, self.a_y, self.b_x, self.b_y, self.l1, self.l2, self.l3, self.l4, self.p,
            self.q,
        ]
    }

    /// The dimensions from an array in [`PARAM_NAMES`] order.
    pub fn from_array(values: [f64; 10]) -> Self {
        let [a_x, a_y, b_x, b_y, l1, l2, l3, l4, p, q] = values;
        Self {
            a_x,
            a_y,
            b_x,
            b_y,
            l1,
            l2,
            l3,
            l4,
            p,
            q,
        }
    }
}

/// Optional descriptive fields a design file may carry.
const TEXT_FIELDS: [&str; 2] = ["name", "description"];

/// The optional table of the mass model and motor limits. The model layer keeps it as written;
/// `crate::dynamics::MassModel::of_design` reads and validates it, since only the layers that
/// time motions need it.
pub const DYNAMICS_TABLE: &str = "dynamics";

/// Designs shipped with the program, by name (the paper's two case studies).
pub const BUILTIN_DESIGNS: [(&str, &str); 2] = [
    ("case1", include_str!("../../assets/designs/case1.toml")),
    ("case2", include_str!("../../assets/designs/case2.toml")),
];

/// Why a design was rejected.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// The file could not be read.
    #[error("cannot read design file {path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error (shown in the message, so not chained as a source).
        reason: std::io::Error,
    },
    /// The text is not TOML.
    #[error("{origin} is not valid TOML: {message}")]
    Syntax {
        /// File path or `<string>`.
        origin: String,
        /// The parser's message.
        message: String,
    },
    /// A key that is not a design field.
    #[error("{origin}: unknown field `{field}` (expected {expected})")]
    UnknownField {
        /// File path or `<string>`.
        origin: String,
        /// The offending key.
        field: String,
        /// The accepted keys.
        expected: String,
    },
    /// A required numeric field is absent.
    #[error("{origin}: missing field `{field}`")]
    MissingField {
        /// File path or `<string>`.
        origin: String,
        /// The absent field.
        field: &'static str,
    },
    /// A field has the wrong type (for example a string where a number belongs).
    #[error("{origin}: field `{field}` must be {expected}, found {found}")]
    WrongType {
        /// File path or `<string>`.
        origin: String,
        /// The field.
        field: String,
        /// What was expected.
        expected: &'static str,
        /// The TOML type found.
        found: &'static str,
    },
    /// A parameter is NaN or infinite.
    #[error("parameter `{field}` is not a finite number ({value})")]
    NonFinite {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A link length is zero or negative.
    #[error("link length `{field}` must be positive, got {value}")]
    NonPositiveLength {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The ground pivots coincide, so the canonical frame (B on +x) is undefined.
    #[error(
        "ground pivots A = ({a_x}, {a_y}) and B = ({b_x}, {b_y}) coincide \
         (|AB| = {distance:e} ≤ {tolerance:e})"
    )]
    CoincidentPivots {
        /// A, x.
        a_x: f64,
        /// A, y.
        a_y: f64,
        /// B, x.
        b_x: f64,
        /// B, y.
        b_y: f64,
        /// |AB|.
        distance: f64,
        /// The tolerance used (1e-9 × the largest length).
        tolerance: f64,
    },
    /// p = q = 0 puts P on joint C: F and the loop closure degenerate.
    #[error(
        "end effector P coincides with joint C (p = {p}, q = {q}): the link CF cannot be \
         located from P and the paper's F2 vanishes identically"
    )]
    CouplerPointAtJoint {
        /// p.
        p: f64,
        /// q.
        q: f64,
    },
    /// No (φ, ψ) assembles the mechanism.
    #[error(
        "the configuration space is empty: |CD| ranges over [{cd_min}, {cd_max}] as φ and ψ \
         turn, but the dyad C-F-D closes only for |CD| in [{dyad_min}, {dyad_max}]"
    )]
    EmptyConfigurationSpace {
        /// Smallest |CD| over all inputs.
        cd_min: f64,
        /// Largest |CD| over all inputs.
        cd_max: f64,
        /// |l2 − l4|.
        dyad_min: f64,
        /// l2 + l4.
        dyad_max: f64,
    },
    /// No built-in design of that name (and no design file at that path).
    #[error("`{name}` is neither a design file nor a built-in design (built-ins: {available})")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// The names there are.
        available: String,
    },
}

/// A validated five-bar design with its canonical frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    name: String,
    params: DesignParams,
    frame: CanonicalFrame,
    /// The file's `[dynamics]` table, unread here (see [`DYNAMICS_TABLE`]).
    dynamics: Option<toml::Table>,
}

impl Design {
    /// Validates `params` (see [`DesignError`] for what is checked).
    pub fn new(name: impl Into<String>, params: DesignParams) -> Result<Self, DesignError> {
        for (field, value) in PARAM_NAMES.into_iter().zip(params.to_array()) {
            if !value.is_finite() {
                return Err(DesignError::NonFinite { field, value });
            }
        }
        for (field, value) in [
            ("l1", params.l1),
            ("l2", params.l2),
            ("l3", params.l3),
            ("l4", params.l4),
        ] {
            if value <= 0.0 {
                return Err(DesignError::NonPositiveLength { field, value });
            }
        }
        let scale = length_scale(&params);
        let distance = (params.b_x - params.a_x).hypot(params.b_y - params.a_y);
        let tolerance = 1e-9 * scale;
        if distance <= tolerance {
            return Err(DesignError::CoincidentPivots {
                a_x: params.a_x,
                a_y: params.a_y,
                b_x: params.b_x,
                b_y: params.b_y,
                distance,
                tolerance,
            });
        }
        if params.p.hypot(params.q) <= 1e-9 * scale {
            return Err(DesignError::CouplerPointAtJoint {
                p: params.p,
                q: params.q,
            });
        }
        let (cd_min, cd_max) = cd_range(distance, params.l1, params.l3);
        let dyad_min = (params.l2 - params.l4).abs();
        let dyad_max = params.l2 + params.l4;
        if cd_min > dyad_max || cd_max < dyad_min {
            return Err(DesignError::EmptyConfigurationSpace {
                cd_min,
                cd_max,
                dyad_min,
                dyad_max,
            });
        }
        let frame = CanonicalFrame::from_pivots([params.a_x, params.a_y], [params.b_x, params.b_y]);
        Ok(Self {
            name: name.into(),
            params,
            frame,
            dynamics: None,
        })
    }

    /// Parses and validates a design from TOML text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, DesignError> {
        let table: toml::Table =
            text.parse()
                .map_err(|e: toml::de::Error| DesignError::Syntax {
                    origin: origin.to_owned(),
                    message: e.message().to_owned(),
                })?;
        let known: BTreeSet<&str> = PARAM_NAMES
            .iter()
            .chain(&TEXT_FIELDS)
            .chain(&[DYNAMICS_TABLE])
            .copied()
            .collect();
        if let Some(field) = table.keys().find(|k| !known.contains(k.as_str())) {
            return Err(DesignError::UnknownField {
                origin: origin.to_owned(),
                field: field.clone(),
                expected: PARAM_NAMES
                    .iter()
                    .chain(&TEXT_FIELDS)
                    .chain(&[DYNAMICS_TABLE])
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        let mut values = [0.0; 10];
        for (slot, field) in values.iter_mut().zip(PARAM_NAMES) {
            let value = table.get(field).ok_or_else(|| DesignError::MissingField {
                origin: origin.to_owned(),
                field,
            })?;
            *slot = match value {
                toml::Value::Float(v) => *v,
                toml::Value::Integer(v) => *v as f64,
                other => {
                    return Err(DesignError::WrongType {
                        origin: origin.to_owned(),
                        field: field.to_owned(),
                        expected: "a number",
                        found: other.type_str(),
                    });
                }
            };
        }
        let mut name = origin.to_owned();
        for field in TEXT_FIELDS {
            if let Some(value) = table.get(field) {
                let text = value.as_str().ok_or_else(|| DesignError::WrongType {
                    origin: origin.to_owned(),
                    field: field.to_owned(),
                    expected: "a string",
                    found: value.type_str(),
                })?;
                if field == "name" {
                    name = text.to_owned();
                }
            }
        }
        let dynamics = match table.get(DYNAMICS_TABLE) {
            None => None,
            Some(toml::Value::Table(t)) => Some(t.clone()),
            Some(other) => {
                return Err(DesignError::WrongType {
                    origin: origin.to_owned(),
                    field: DYNAMICS_TABLE.to_owned(),
                    expected: "a table ([dynamics])",
                    found: other.type_str(),
                });
            }
        };
        let mut design = Self::new(name, DesignParams::from_array(values))?;
        design.dynamics = dynamics;
        Ok(design)
    }

    /// The same design with another `[dynamics]` table (or none).
    pub fn with_dynamics_table(mut self, table: Option<toml::Table>) -> Self {
        self.dynamics = table;
        self
    }

    /// The file's `[dynamics]` table as written, if it had one.
    pub fn dynamics_table(&self) -> Option<&toml::Table> {
        self.dynamics.as_ref()
    }

    /// Reads and validates a design file.
    pub fn load(path: &Path) -> Result<Self, DesignError> {
        let text = std::fs::read_to_string(path).map_err(|reason| DesignError::Io {
            path: path.to_owned(),
            reason,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// A design file when `arg` names an existing file or ends in `.toml`, else the built-in
    /// design of that name (what every command and the app accept as DESIGN).
    pub fn from_file_or_builtin(arg: &str) -> Result<Self, DesignError> {
        let path = Path::new(arg);
        if path.exists() || arg.ends_with(".toml") {
            Self::load(path)
        } else {
            Self::builtin(arg)
        }
    }

    /// One of the designs shipped with the program (`case1`, `case2`).
    pub fn builtin(name: &str) -> Result<Self, DesignError> {
        let text = BUILTIN_DESIGNS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
            .ok_or_else(|| DesignError::UnknownBuiltin {
                name: name.to_owned(),
                available: BUILTIN_DESIGNS
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        Self::from_toml_str(text, &format!("built-in design `{name}`"))
    }

    /// Serialises the design as a TOML design file (round-trips through [`Self::from_toml_str`]).
    pub fn to_toml_string(&self) -> String {
        let p = &self.params;
        let mut s = format!("name = {:?}\n", self.name);
        for (field, value) in PARAM_NAMES.iter().zip(p.to_array()) {
            // `{:?}` prints the shortest representation that parses back exactly.
            s.push_str(&format!("{field} = {value:?}\n"));
        }
        if let Some(table) = &self.dynamics {
            let mut outer = toml::Table::new();
            outer.insert(DYNAMICS_TABLE.to_owned(), toml::Value::Table(table.clone()));
            s.push('\n');
            s.push_str(&toml::to_string(&outer).unwrap_or_default());
        }
        s
    }

    /// The design's name (file `name` field, else where it came from).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The dimensions, base frame.
    pub fn params(&self) -> &DesignParams {
        &self.params
    }

    /// The rigid change between the base frame and the canonical frame.
    pub fn frame(&self) -> &CanonicalFrame {
        &self.frame
    }

    /// |AB|: the x coordinate of B in the canonical frame (the paper's b_x with a = b_y = 0).
    pub fn ground_length(&self) -> f64 {
        self.frame.ground_length()
    }

    /// ρ = |CP| = √(p² + q²).
    pub fn coupler_radius(&self) -> f64 {
        self.params.p.hypot(self.params.q)
    }

    /// The largest of the lengths |AB|, l1..l4, ρ: the design's natural length scale.
    pub fn length_scale(&self) -> f64 {
        length_scale(&self.params)
    }

    /// The interval of |CD| over all inputs (φ, ψ).
    pub fn cd_range(&self) -> (f64, f64) {
        cd_range(self.ground_length(), self.params.l1, self.params.l3)
    }
}

fn length_scale(p: &DesignParams) -> f64 {
    let ab = (p.b_x - p.a_x).hypot(p.b_y - p.a_y);
    [ab, p.l1, p.l2, p.l3, p.l4, p.p.hypot(p.q)]
        .into_iter()
        .fold(0.0, f64::max)
}

/// Range of |C − D| for C on the circle of radius `l1` about A and D on the circle of radius
/// `l3` about B, with |AB| = `ab`. The set is connected (the torus is), so it is an interval.
fn cd_range(ab: f64, l1: f64, l3: f64) -> (f64, f64) {
    let min = if ab >= l1 + l3 {
        ab - l1 - l3
    } else if ab <= (l1 - l3).abs() {
        (l1 - l3).abs() - ab
    } else {
        0.0
    };
    (min, ab + l1 + l3)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case1_params() -> DesignParams {
        *Design::builtin("case1").unwrap().params()
    }

    #[test]
    fn builtins_load_with_table1_values() {
        let d1 = Design::builtin("case1").unwrap();
        assert_eq!(d1.name(), "case1");
        assert_eq!(d1.params().l4, 0.411);
        assert_eq!(d1.params().q, 0.328);
        let d2 = Design::builtin("case2").unwrap();
        assert_eq!(d2.params().b_x, -0.642);
        assert_eq!(d2.params().q, 1.304);
    }

    #[test]
    fn toml_round_trip_is_exact() {
        let d = Design::builtin("case2").unwrap();
        let again = Design::from_toml_str(&d.to_toml_string(), "round trip").unwrap();
        assert_eq!(again.params(), d.params());
        assert_eq!(again.name(), "case2");
    }

    #[test]
    fn integers_are_accepted_as_lengths() {
        let text =
            "a_x = 0\na_y = 0\nb_x = 2\nb_y = 0\nl1 = 1\nl2 = 2\nl3 = 1\nl4 = 2\np = 1\nq = 0\n";
        let d = Design::from_toml_str(text, "ints").unwrap();
        assert_eq!(d.ground_length(), 2.0);
    }

    #[test]
    fn each_invalid_input_has_its_own_error() {
        let base = case1_params();
        let mut nan = base;
        nan.l2 = f64::NAN;
        assert!(matches!(
            Design::new("x", nan),
            Err(DesignError::NonFinite { field: "l2", .. })
        ));
        let mut inf = base;
        inf.a_y = f64::INFINITY;
        assert!(matches!(
            Design::new("x", inf),
            Err(DesignError::NonFinite { field: "a_y", .. })
        ));
        let mut neg = base;
        neg.l3 = -0.1;
        assert!(matches!(
            Design::new("x", neg),
            Err(DesignError::NonPositiveLength { field: "l3", .. })
        ));
        let mut zero = base;
        zero.l1 = 0.0;
        assert!(matches!(
            Design::new("x", zero),
            Err(DesignError::NonPositiveLength { field: "l1", .. })
        ));
        let mut same = base;
        same.b_x = same.a_x;
        same.b_y = same.a_y;
        assert!(matches!(
            Design::new("x", same),
            Err(DesignError::CoincidentPivots { .. })
        ));
        let mut at_c = base;
        at_c.p = 0.0;
        at_c.q = 0.0;
        assert!(matches!(
            Design::new("x", at_c),
            Err(DesignError::CouplerPointAtJoint { .. })
        ));
        // Pivots 10 apart, arms and dyad far too short to close.
        let far = DesignParams {
            a_x: 0.0,
            a_y: 0.0,
            b_x: 10.0,
            b_y: 0.0,
            l1: 1.0,
            l2: 1.0,
            l3: 1.0,
            l4: 1.0,
            p: 0.5,
            q: 0.1,
        };
        let err = Design::new("x", far).unwrap_err();
        assert!(
            matches!(err, DesignError::EmptyConfigurationSpace { cd_min, .. } if cd_min == 8.0)
        );
        // Dyad too unequal to close even at the largest |CD|.
        let unequal = DesignParams { l2: 20.0, ..far };
        assert!(matches!(
            Design::new("x", unequal),
            Err(DesignError::EmptyConfigurationSpace { .. })
        ));
    }

    #[test]
    fn file_errors_are_specific() {
        let good = Design::builtin("case1").unwrap().to_toml_string();
        let unknown = format!("{good}l5 = 1.0\n");
        match Design::from_toml_str(&unknown, "f.toml") {
            Err(DesignError::UnknownField { field, .. }) => assert_eq!(field, "l5"),
            other => panic!("expected UnknownField, got {other:?}"),
        }
        let missing: String = good
            .lines()
            .filter(|l| !l.starts_with("l4 "))
            .map(|l| format!("{l}\n"))
            .collect();
        assert!(matches!(
            Design::from_toml_str(&missing, "f.toml"),
            Err(DesignError::MissingField { field: "l4", .. })
        ));
        let wrong = good.replace("l1 = 0.465", "l1 = \"long\"");
        assert!(matches!(
            Design::from_toml_str(&wrong, "f.toml"),
            Err(DesignError::WrongType { ref field, .. }) if field == "l1"
        ));
        assert!(matches!(
            Design::from_toml_str("a_x = = 1", "f.toml"),
            Err(DesignError::Syntax { .. })
        ));
        assert!(matches!(
            Design::load(Path::new("/nonexistent/design.toml")),
            Err(DesignError::Io { .. })
        ));
        assert!(matches!(
            Design::builtin("case9"),
            Err(DesignError::UnknownBuiltin { .. })
        ));
    }

    #[test]
    fn error_messages_name_the_problem() {
        let mut bad = case1_params();
        bad.l4 = -1.0;
        let msg = Design::new("x", bad).unwrap_err().to_string();
        assert!(msg.contains("l4") && msg.contains("positive"), "{msg}");
    }
}
