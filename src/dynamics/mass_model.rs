//! The mass model and the motor limits of a five-bar, from a design file's `[dynamics]` table.
//!
//! Conventions: SI units, the design's lengths read as metres; masses in kg, inertias in kg·m²
//! about the body's centre of mass (rotors: about the motor axis, reflected through any gear),
//! angles in radians, gravity a vector in the base frame (m/s²). Each link has its own frame:
//! origin at its first joint, +x along the link (A → C, B → D, C → F, D → F), +y a quarter turn
//! counter-clockwise; a centre of mass is given in that frame as `com = [along, normal]`.
//!
//! Without a `[dynamics]` table (or for every field it leaves out) the defaults are uniform rods
//! of [`DEFAULT_LINK_DENSITY_KG_PER_M`] (mass ρl, centre l/2, inertia ml²/12), a payload of
//! [`DEFAULT_PAYLOAD_KG`] at P, [`DEFAULT_ROTOR_INERTIA`] per motor, no gravity (a five-bar
//! usually works in a horizontal plane) and the limits of a small desktop direct-drive motor
//! ([`DEFAULT_MAX_SPEED`], [`DEFAULT_MAX_ACCELERATION`], [`DEFAULT_MAX_TORQUE`]).
//!
//! ```toml
//! [dynamics]
//! gravity = [0.0, -9.81]      # base frame, m/s²
//! payload_mass = 0.2          # kg at P
//! rotor_inertia = 5e-5        # kg·m², both motors (or [φ motor, ψ motor])
//! link_density = 0.5          # kg/m, for links not given below
//! [dynamics.link_cf]          # also link_ac, link_bd, link_df
//! mass = 0.25
//! com = [0.17, 0.01]
//! inertia = 0.003
//! [dynamics.motors]
//! max_speed = 10.0            # rad/s (or a pair)
//! max_acceleration = 200.0    # rad/s²
//! max_torque = 1.0            # N·m
//! max_end_effector_speed = 1.5   # m/s, optional
//! ```

use serde::Serialize;

use crate::model::Design;

/// Default linear density of the links, kg/m (an aluminium tube of about 15 mm with its share
/// of the joints).
pub const DEFAULT_LINK_DENSITY_KG_PER_M: f64 = 0.5;
/// Default payload at P, kg.
pub const DEFAULT_PAYLOAD_KG: f64 = 0.1;
/// Default rotor inertia of each motor, kg·m².
pub const DEFAULT_ROTOR_INERTIA: f64 = 5e-5;
/// Default speed limit of each motor, rad/s.
pub const DEFAULT_MAX_SPEED: f64 = 10.0;
/// Default acceleration limit of each motor, rad/s².
pub const DEFAULT_MAX_ACCELERATION: f64 = 200.0;
/// Default torque limit of each motor, N·m.
pub const DEFAULT_MAX_TORQUE: f64 = 1.0;

/// Which link a body is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Link {
    /// A → C, driven by φ.
    Ac,
    /// B → D, driven by ψ.
    Bd,
    /// C → F, carries P.
    Cf,
    /// D → F.
    Df,
}

impl Link {
    /// The four links in file order.
    pub const ALL: [Link; 4] = [Link::Ac, Link::Bd, Link::Cf, Link::Df];

    /// The table name in a design file (`link_ac`, …).
    pub fn key(self) -> &'static str {
        match self {
            Link::Ac => "link_ac",
            Link::Bd => "link_bd",
            Link::Cf => "link_cf",
            Link::Df => "link_df",
        }
    }
}

/// One rigid link.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LinkBody {
    /// Mass, kg (≥ 0).
    pub mass_kg: f64,
    /// Centre of mass in the link's frame, m: [along, normal].
    pub com_in_link: [f64; 2],
    /// Inertia about the centre of mass, kg·m² (> 0 when the mass is).
    pub inertia_kg_m2: f64,
}

impl LinkBody {
    /// A uniform rod of `length_m` and linear density `density`.
    pub fn uniform_rod(length_m: f64, density: f64) -> Self {
        let mass_kg = density * length_m;
        Self {
            mass_kg,
            com_in_link: [0.5 * length_m, 0.0],
            inertia_kg_m2: mass_kg * length_m * length_m / 12.0,
        }
    }
}

/// Per-motor limits, [φ motor, ψ motor].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MotorLimits {
    /// |q̇| ≤ this, rad/s.
    pub max_speed: [f64; 2],
    /// |q̈| ≤ this, rad/s².
    pub max_acceleration: [f64; 2],
    /// |τ| ≤ this, N·m.
    pub max_torque: [f64; 2],
    /// |Ṗ| ≤ this, m/s, when set.
    pub max_end_effector_speed: Option<f64>,
}

impl Default for MotorLimits {
    fn default() -> Self {
        Self {
            max_speed: [DEFAULT_MAX_SPEED; 2],
            max_acceleration: [DEFAULT_MAX_ACCELERATION; 2],
            max_torque: [DEFAULT_MAX_TORQUE; 2],
            max_end_effector_speed: None,
        }
    }
}

/// The resolved mass model (every default filled in), echoed in every JSON that uses it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MassModel {
    /// Links AC, BD, CF, DF ([`Link::ALL`] order).
    pub links: [LinkBody; 4],
    /// Point mass at P, kg.
    pub payload_kg: f64,
    /// Rotor inertias [φ motor, ψ motor], kg·m².
    pub rotor_inertia_kg_m2: [f64; 2],
    /// Gravity in the base frame, m/s².
    pub gravity_m_s2: [f64; 2],
    /// The motors' limits.
    pub limits: MotorLimits,
}

/// Why a `[dynamics]` table (or a limit given on the command line) was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsConfigError {
    /// A key the table does not know.
    #[error("[{table}]: unknown key `{key}` (expected {expected})")]
    UnknownKey {
        /// The table (`dynamics`, `dynamics.motors`, …).
        table: String,
        /// The key.
        key: String,
        /// The keys it knows.
        expected: String,
    },
    /// A value of the wrong type.
    #[error("[{table}] {key}: must be {expected}")]
    WrongType {
        /// The table.
        table: String,
        /// The key.
        key: String,
        /// What it must be.
        expected: &'static str,
    },
    /// NaN or infinite.
    #[error("[{table}] {key}: not a finite number ({value})")]
    NonFinite {
        /// The table.
        table: String,
        /// The key.
        key: String,
        /// The value.
        value: f64,
    },
    /// A mass below zero.
    #[error("[{table}] {key}: a mass cannot be negative, got {value} kg")]
    NegativeMass {
        /// The table.
        table: String,
        /// The key.
        key: String,
        /// The value.
        value: f64,
    },
    /// An inertia or a limit that must be positive.
    #[error("[{table}] {key}: must be positive, got {value}")]
    NonPositive {
        /// The table.
        table: String,
        /// The key.
        key: String,
        /// The value.
        value: f64,
    },
    /// A link with mass but no rotational inertia (a point mass on a bar is not a rigid link).
    #[error(
        "[{table}]: mass {mass} kg with inertia {inertia} kg·m²: a link with mass needs a \
         positive inertia about its centre"
    )]
    MassWithoutInertia {
        /// The table.
        table: String,
        /// The mass.
        mass: f64,
        /// The inertia.
        inertia: f64,
    },
}

const TOP_KEYS: [&str; 9] = [
    "gravity",
    "payload_mass",
    "rotor_inertia",
    "link_density",
    "link_ac",
    "link_bd",
    "link_cf",
    "link_df",
    "motors",
];
const LINK_KEYS: [&str; 3] = ["mass", "com", "inertia"];
const MOTOR_KEYS: [&str; 4] = [
    "max_speed",
    "max_acceleration",
    "max_torque",
    "max_end_effector_speed",
];

/// A table's reader: every lookup is a key it knows, every number finite.
struct Reader<'a> {
    name: String,
    table: &'a toml::Table,
}

impl<'a> Reader<'a> {
    fn new(name: &str, table: &'a toml::Table, keys: &[&str]) -> Result<Self, DynamicsConfigError> {
        if let Some(key) = table.keys().find(|k| !keys.contains(&k.as_str())) {
            return Err(DynamicsConfigError::UnknownKey {
                table: name.to_owned(),
                key: key.clone(),
                expected: keys
                    .iter()
                    .map(|k| format!("`{k}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        Ok(Self {
            name: name.to_owned(),
            table,
        })
    }

    fn wrong(&self, key: &str, expected: &'static str) -> DynamicsConfigError {
        DynamicsConfigError::WrongType {
            table: self.name.clone(),
            key: key.to_owned(),
            expected,
        }
    }

    fn finite(&self, key: &str, v: &toml::Value) -> Result<f64, DynamicsConfigError> {
        let value = match v {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            _ => return Err(self.wrong(key, "a number")),
        };
        if !value.is_finite() {
            return Err(DynamicsConfigError::NonFinite {
                table: self.name.clone(),
                key: key.to_owned(),
                value,
            });
        }
        Ok(value)
    }

    fn number(&self, key: &str) -> Result<Option<f64>, DynamicsConfigError> {
        self.table.get(key).map(|v| self.finite(key, v)).transpose()
    }

    /// A pair `[a, b]` (a vector).
    fn pair(&self, key: &str) -> Result<Option<[f64; 2]>, DynamicsConfigError> {
        let Some(v) = self.table.get(key) else {
            return Ok(None);
        };
        match v {
            toml::Value::Array(items) if items.len() == 2 => Ok(Some([
                self.finite(key, &items[0])?,
                self.finite(key, &items[1])?,
            ])),
            _ => Err(self.wrong(key, "a pair of numbers [a, b]")),
        }
    }

    /// A number for both motors, or a pair [φ motor, ψ motor].
    fn per_motor(&self, key: &str) -> Result<Option<[f64; 2]>, DynamicsConfigError> {
        match self.table.get(key) {
            None => Ok(None),
            Some(toml::Value::Array(_)) => self.pair(key),
            Some(v) => {
                let x = self.finite(key, v)?;
                Ok(Some([x, x]))
            }
        }
    }

    fn positive(&self, key: &str, value: f64) -> Result<f64, DynamicsConfigError> {
        if value > 0.0 {
            Ok(value)
        } else {
            Err(DynamicsConfigError::NonPositive {
                table: self.name.clone(),
                key: key.to_owned(),
                value,
            })
        }
    }

    fn mass(&self, key: &str, value: f64) -> Result<f64, DynamicsConfigError> {
        if value < 0.0 {
            Err(DynamicsConfigError::NegativeMass {
                table: self.name.clone(),
                key: key.to_owned(),
                value,
            })
        } else {
            Ok(value)
        }
    }

    fn sub_table(&self, key: &str) -> Result<Option<&'a toml::Table>, DynamicsConfigError> {
        match self.table.get(key) {
            None => Ok(None),
            Some(toml::Value::Table(t)) => Ok(Some(t)),
            Some(_) => Err(self.wrong(key, "a table")),
        }
    }
}

impl MassModel {
    /// The defaults for `design` (see the module doc).
    pub fn defaults(design: &Design) -> Self {
        Self::from_table(design, &toml::Table::new()).expect("the empty table is valid")
    }

    /// The design's model: its `[dynamics]` table read and validated, defaults for the rest.
    pub fn of_design(design: &Design) -> Result<Self, DynamicsConfigError> {
        match design.dynamics_table() {
            Some(t) => Self::from_table(design, t),
            None => Ok(Self::defaults(design)),
        }
    }

    /// Reads a `[dynamics]` table for `design`.
    pub fn from_table(design: &Design, table: &toml::Table) -> Result<Self, DynamicsConfigError> {
        let top = Reader::new("dynamics", table, &TOP_KEYS)?;
        let density = match top.number("link_density")? {
            Some(d) => top.mass("link_density", d)?,
            None => DEFAULT_LINK_DENSITY_KG_PER_M,
        };
        let p = design.params();
        let lengths = [p.l1, p.l3, p.l2, p.l4];
        let mut links = [LinkBody::uniform_rod(1.0, 0.0); 4];
        for ((slot, link), length) in links.iter_mut().zip(Link::ALL).zip(lengths) {
            let rod = LinkBody::uniform_rod(length, density);
            *slot = match top.sub_table(link.key())? {
                None => rod,
                Some(t) => {
                    let name = format!("dynamics.{}", link.key());
                    let r = Reader::new(&name, t, &LINK_KEYS)?;
                    let mass_kg = match r.number("mass")? {
                        Some(m) => r.mass("mass", m)?,
                        None => rod.mass_kg,
                    };
                    let com_in_link = r.pair("com")?.unwrap_or(rod.com_in_link);
                    let inertia_kg_m2 = match r.number("inertia")? {
                        Some(i) => r.positive("inertia", i)?,
                        // a rod's inertia scaled to the given mass
                        None => mass_kg * length * length / 12.0,
                    };
                    if mass_kg > 0.0 && inertia_kg_m2 <= 0.0 {
                        return Err(DynamicsConfigError::MassWithoutInertia {
                            table: name,
                            mass: mass_kg,
                            inertia: inertia_kg_m2,
                        });
                    }
                    LinkBody {
                        mass_kg,
                        com_in_link,
                        inertia_kg_m2,
                    }
                }
            };
        }
        let payload_kg = match top.number("payload_mass")? {
            Some(m) => top.mass("payload_mass", m)?,
            None => DEFAULT_PAYLOAD_KG,
        };
        let rotor_inertia_kg_m2 = match top.per_motor("rotor_inertia")? {
            Some([a, b]) => [
                top.positive("rotor_inertia", a)?,
                top.positive("rotor_inertia", b)?,
            ],
            None => [DEFAULT_ROTOR_INERTIA; 2],
        };
        let gravity_m_s2 = top.pair("gravity")?.unwrap_or([0.0, 0.0]);
        let mut limits = MotorLimits::default();
        if let Some(t) = top.sub_table("motors")? {
            let r = Reader::new("dynamics.motors", t, &MOTOR_KEYS)?;
            for (key, slot) in [
                ("max_speed", &mut limits.max_speed),
                ("max_acceleration", &mut limits.max_acceleration),
                ("max_torque", &mut limits.max_torque),
            ] {
                if let Some([a, b]) = r.per_motor(key)? {
                    *slot = [r.positive(key, a)?, r.positive(key, b)?];
                }
            }
            if let Some(v) = r.number("max_end_effector_speed")? {
                limits.max_end_effector_speed = Some(r.positive("max_end_effector_speed", v)?);
            }
        }
        Ok(Self {
            links,
            payload_kg,
            rotor_inertia_kg_m2,
            gravity_m_s2,
            limits,
        })
    }

    /// The body of `link`.
    pub fn link(&self, link: Link) -> &LinkBody {
        &self.links[Link::ALL.iter().position(|l| *l == link).unwrap_or(0)]
    }
}

impl MotorLimits {
    /// Checks limits given by a caller (the CLI's flags, the app's fields): positive, finite.
    pub fn validate(&self) -> Result<(), DynamicsConfigError> {
        let bad = |key: &str, value: f64| {
            if !value.is_finite() {
                Err(DynamicsConfigError::NonFinite {
                    table: "limits".into(),
                    key: key.into(),
                    value,
                })
            } else if value <= 0.0 {
                Err(DynamicsConfigError::NonPositive {
                    table: "limits".into(),
                    key: key.into(),
                    value,
                })
            } else {
                Ok(())
            }
        };
        for k in 0..2 {
            bad("max_speed", self.max_speed[k])?;
            bad("max_acceleration", self.max_acceleration[k])?;
            bad("max_torque", self.max_torque[k])?;
        }
        if let Some(v) = self.max_end_effector_speed {
            bad("max_end_effector_speed", v)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design() -> Design {
        Design::builtin("case1").unwrap()
    }

    fn read(text: &str) -> Result<MassModel, DynamicsConfigError> {
        let t: toml::Table = text.parse().unwrap();
        MassModel::from_table(&design(), &t)
    }

    #[test]
    fn defaults_are_uniform_rods() {
        let m = MassModel::defaults(&design());
        let l1 = design().params().l1;
        let ac = m.link(Link::Ac);
        assert!((ac.mass_kg - DEFAULT_LINK_DENSITY_KG_PER_M * l1).abs() < 1e-15);
        assert!((ac.com_in_link[0] - l1 / 2.0).abs() < 1e-15);
        assert!((ac.inertia_kg_m2 - ac.mass_kg * l1 * l1 / 12.0).abs() < 1e-15);
        assert_eq!(m.gravity_m_s2, [0.0, 0.0]);
        assert_eq!(m.limits, MotorLimits::default());
    }

    #[test]
    fn fields_are_read() {
        let m = read(
            "gravity = [0.0, -9.81]\npayload_mass = 0.3\nrotor_inertia = [1e-4, 2e-4]\n\
             [link_cf]\nmass = 0.4\ncom = [0.1, 0.02]\ninertia = 0.01\n\
             [motors]\nmax_torque = [2.0, 3]\nmax_end_effector_speed = 1.5\n",
        )
        .unwrap();
        assert_eq!(m.gravity_m_s2, [0.0, -9.81]);
        assert_eq!(m.payload_kg, 0.3);
        assert_eq!(m.rotor_inertia_kg_m2, [1e-4, 2e-4]);
        assert_eq!(
            *m.link(Link::Cf),
            LinkBody {
                mass_kg: 0.4,
                com_in_link: [0.1, 0.02],
                inertia_kg_m2: 0.01
            }
        );
        assert_eq!(m.limits.max_torque, [2.0, 3.0]);
        assert_eq!(m.limits.max_speed, [DEFAULT_MAX_SPEED; 2]);
        assert_eq!(m.limits.max_end_effector_speed, Some(1.5));
    }

    #[test]
    fn every_bad_field_has_its_own_error() {
        use DynamicsConfigError as E;
        type Check = fn(&E) -> bool;
        let cases: [(&str, Check); 9] = [
            (
                "payload_mass = -1.0",
                |e| matches!(e, E::NegativeMass { key, .. } if key == "payload_mass"),
            ),
            ("payload_mass = nan", |e| matches!(e, E::NonFinite { .. })),
            (
                "mass = 2.0",
                |e| matches!(e, E::UnknownKey { key, table, .. } if key == "mass" && table == "dynamics"),
            ),
            (
                "[link_ac]\nmass = -0.1",
                |e| matches!(e, E::NegativeMass { table, .. } if table == "dynamics.link_ac"),
            ),
            (
                "[link_bd]\ninertia = 0.0",
                |e| matches!(e, E::NonPositive { key, .. } if key == "inertia"),
            ),
            (
                "[motors]\nmax_torque = -2.0",
                |e| matches!(e, E::NonPositive { key, .. } if key == "max_torque"),
            ),
            (
                "[motors]\nmax_speed = [1.0]",
                |e| matches!(e, E::WrongType { key, .. } if key == "max_speed"),
            ),
            (
                "[motors]\ntorque = 1.0",
                |e| matches!(e, E::UnknownKey { table, .. } if table == "dynamics.motors"),
            ),
            (
                "gravity = \"down\"",
                |e| matches!(e, E::WrongType { key, .. } if key == "gravity"),
            ),
        ];
        for (text, is_right) in cases {
            let e = read(text).expect_err(text);
            assert!(is_right(&e), "{text}: {e}");
        }
    }

    #[test]
    fn a_design_file_carries_its_table_through() {
        let text = format!(
            "{}\n[dynamics]\npayload_mass = 0.25\n[dynamics.motors]\nmax_torque = 1.5\n",
            design().to_toml_string()
        );
        let d = Design::from_toml_str(&text, "test").unwrap();
        let m = MassModel::of_design(&d).unwrap();
        assert_eq!(m.payload_kg, 0.25);
        assert_eq!(m.limits.max_torque, [1.5; 2]);
        // and round-trips through the writer
        let again = Design::from_toml_str(&d.to_toml_string(), "again").unwrap();
        assert_eq!(MassModel::of_design(&again).unwrap(), m);
    }
}
