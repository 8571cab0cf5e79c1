//! Parameters of one hydraulic joint actuator and their validation.
//!
//! SI units throughout: pressures in Pa (absolute), volumes in m^3, areas in m^2, flows in
//! m^3/s, frequencies in Hz, currents in A. Angles are the joint coordinate (rad). A
//! parameter set is checked once, against the integration sub-step it will run with, by
//! [`HydraulicParams::validate`]; the first violation is returned as a [`ParamError`].
use super::orifice::max_slope;
use core::fmt;

/// Spool model of the servo valve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SpoolModel {
    /// `x' = w (u - x)`.
    FirstOrder,
    /// `x'' = w^2 (u - x) - 2 zeta w x'`, `zeta = damping`.
    SecondOrder {
        /// Damping ratio (> 0).
        damping: f64,
    },
    /// No spool dynamics: the opening is the command (for comparisons with models that have
    /// none, e.g. Exudyn's HydraulicActuatorSimple); the bandwidth is not used.
    Instant,
}

/// How the chamber pressures become joint torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Geometry {
    /// Rotary actuator (vane or rack-and-pinion): `displacement` m^3/rad per chamber, stroke
    /// `q - q_lo` over the angle range `[q_lo, q_hi]` (rad).
    Rotary {
        /// Displacement (m^3/rad).
        displacement: f64,
        /// Angle at which chamber A is empty (rad).
        q_lo: f64,
        /// Angle at which chamber B is empty (rad).
        q_hi: f64,
    },
    /// Linear cylinder between a mount fixed to the parent (`base`, m, in the joint's plane
    /// of rotation, origin on the axis) and one on the link (`link`, m, in the link's frame,
    /// rotated by `q`); extension fills chamber A (piston side).
    Lever {
        /// Piston-side area (m^2).
        area_a: f64,
        /// Rod-side area (m^2).
        area_b: f64,
        /// Base mount (m).
        base: [f64; 2],
        /// Link mount at `q = 0` (m).
        link: [f64; 2],
        /// Mount distance at zero stroke (m).
        offset_length: f64,
        /// Stroke length (m).
        stroke_length: f64,
    },
}

/// Parameters of one actuator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydraulicParams {
    /// Spool natural frequency (Hz; the valve's bandwidth).
    pub valve_bandwidth_hz: f64,
    /// Spool dynamics.
    pub spool: SpoolModel,
    /// Rated current (A): full opening, and the driver's saturation.
    pub rated_current: f64,
    /// Flow coefficient of one metering edge at full opening (m^3/s/sqrt(Pa)).
    pub flow_coefficient: f64,
    /// Laminar transition pressure of the orifice law (Pa).
    pub transition_pressure: f64,
    /// Supply pressure (Pa, absolute).
    pub supply_pressure: f64,
    /// Tank (return) pressure (Pa, absolute).
    pub tank_pressure: f64,
    /// Pressure floor (Pa, absolute): vapour pressure of the oil, where it cavitates.
    pub vapour_pressure: f64,
    /// Bulk modulus of the oil (Pa).
    pub oil_bulk_modulus: f64,
    /// Effective bulk modulus of the hoses (Pa; `f64::INFINITY`: rigid lines).
    pub hose_bulk_modulus: f64,
    /// Hose and dead volume on side A (m^3).
    pub hose_volume_a: f64,
    /// Hose and dead volume on side B (m^3).
    pub hose_volume_b: f64,
    /// Cross-piston leakage coefficient (m^3/s/Pa).
    pub internal_leakage: f64,
    /// Leakage of each chamber to the drain at tank pressure (m^3/s/Pa).
    pub external_leakage: f64,
    /// Actuator geometry.
    pub geometry: Geometry,
    /// Seal Coulomb friction (N, or N m for a rotary actuator).
    pub seal_coulomb: f64,
    /// Seal viscous friction (N s/m, or N m s/rad).
    pub seal_viscous: f64,
    /// Velocity of the `tanh` smoothing of the Coulomb term (m/s or rad/s).
    pub seal_smoothing: f64,
}

/// Why a parameter set is refused.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamError {
    /// A parameter that must be positive and finite is not (its name, its value).
    NotPositive(&'static str, f64),
    /// A parameter that must be non-negative is not, or is not finite.
    Negative(&'static str, f64),
    /// Supply pressure not above tank pressure, or tank below the vapour pressure (Pa).
    Pressures {
        /// Supply (Pa).
        supply: f64,
        /// Tank (Pa).
        tank: f64,
        /// Vapour floor (Pa).
        vapour: f64,
    },
    /// The valve's bandwidth is not resolved by the integration sub-step.
    ValveUnresolved {
        /// Valve bandwidth (Hz).
        bandwidth_hz: f64,
        /// Highest bandwidth the sub-step resolves (Hz).
        max_hz: f64,
    },
    /// The pressure equations' fastest rate is beyond the sub-step's stability limit.
    PressureTooStiff {
        /// Fastest rate (1/s).
        rate: f64,
        /// Sub-step (s).
        substep: f64,
    },
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotPositive(n, v) => write!(f, "hydraulic parameter {n} = {v}: must be positive and finite"),
            Self::Negative(n, v) => write!(f, "hydraulic parameter {n} = {v}: must be non-negative and finite"),
            Self::Pressures { supply, tank, vapour } => write!(
                f,
                "pressures: need vapour {vapour} Pa <= tank {tank} Pa < supply {supply} Pa"
            ),
            Self::ValveUnresolved { bandwidth_hz, max_hz } => write!(
                f,
                "valve bandwidth {bandwidth_hz} Hz is above the {max_hz:.0} Hz the integration step resolves; shorten the step"
            ),
            Self::PressureTooStiff { rate, substep } => write!(
                f,
                "pressure dynamics of rate {rate:.3e} 1/s are unstable with the {substep:.3e} s step; shorten the step or raise the transition pressure"
            ),
        }
    }
}

/// `w h` at most this for the spool: RK4 is accurate (phase error below 0.1 %) and stable;
/// the linearly implicit step moves the spool exactly but samples its flow at the step's
/// two ends, which this keeps within a tenth of the spool's period.
pub const MAX_VALVE_STEP: f64 = 0.5;
/// `lambda h` at most this for the pressures (RK4's real stability limit is 2.78).
pub const MAX_PRESSURE_STEP: f64 = 2.0;

fn positive(name: &'static str, v: f64) -> Result<(), ParamError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(ParamError::NotPositive(name, v))
    }
}

fn non_negative(name: &'static str, v: f64) -> Result<(), ParamError> {
    if v >= 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(ParamError::Negative(name, v))
    }
}

impl HydraulicParams {
    /// Fastest rate of the linearised pressure equations (1/s): oil stiffness over the
    /// smallest volume times the largest flow slope (laminar edge plus leakages).
    pub fn pressure_rate(&self) -> f64 {
        let v_min = self.hose_volume_a.min(self.hose_volume_b);
        let slope = self.flow_coefficient * max_slope(self.transition_pressure)
            + 2.0 * self.internal_leakage
            + self.external_leakage;
        self.oil_bulk_modulus / v_min * slope
    }

    /// Checks every parameter, and that the RK4 sub-step `h` (s) resolves the valve and
    /// keeps the pressure equations stable (the bench's integrator).
    pub fn validate(&self, h: f64) -> Result<(), ParamError> {
        self.validate_linearly_implicit(h)?;
        let rate = self.pressure_rate();
        if rate * h > MAX_PRESSURE_STEP {
            return Err(ParamError::PressureTooStiff { rate, substep: h });
        }
        Ok(())
    }

    /// Checks every parameter, and that the step `h` (s) resolves the valve: all that the
    /// L-stable linearly implicit step of the plant's actuator
    /// ([`super::rosenbrock`]) needs; the pressures' rate sets it no limit.
    pub fn validate_linearly_implicit(&self, h: f64) -> Result<(), ParamError> {
        positive("substep", h)?;
        positive("valve_bandwidth_hz", self.valve_bandwidth_hz)?;
        if let SpoolModel::SecondOrder { damping } = self.spool {
            positive("spool damping", damping)?;
        }
        positive("rated_current", self.rated_current)?;
        positive("flow_coefficient", self.flow_coefficient)?;
        positive("transition_pressure", self.transition_pressure)?;
        positive("oil_bulk_modulus", self.oil_bulk_modulus)?;
        // Infinite is allowed: rigid lines.
        if !(self.hose_bulk_modulus > 0.0) {
            return Err(ParamError::NotPositive("hose_bulk_modulus", self.hose_bulk_modulus));
        }
        positive("hose_volume_a", self.hose_volume_a)?;
        positive("hose_volume_b", self.hose_volume_b)?;
        non_negative("internal_leakage", self.internal_leakage)?;
        non_negative("external_leakage", self.external_leakage)?;
        non_negative("seal_coulomb", self.seal_coulomb)?;
        non_negative("seal_viscous", self.seal_viscous)?;
        positive("seal_smoothing", self.seal_smoothing)?;
        let (ps, pt, pv) = (self.supply_pressure, self.tank_pressure, self.vapour_pressure);
        if !(ps.is_finite() && pt.is_finite() && pv.is_finite() && pv >= 0.0 && pv <= pt && pt < ps)
        {
            return Err(ParamError::Pressures { supply: ps, tank: pt, vapour: pv });
        }
        match self.geometry {
            Geometry::Rotary { displacement, q_lo, q_hi } => {
                positive("displacement", displacement)?;
                positive("angle range q_hi - q_lo", q_hi - q_lo)?;
            }
            Geometry::Lever { area_a, area_b, base, link, offset_length, stroke_length } => {
                positive("area_a", area_a)?;
                positive("area_b", area_b)?;
                positive("offset_length", offset_length)?;
                positive("stroke_length", stroke_length)?;
                positive("base mount radius", libm::hypot(base[0], base[1]))?;
                positive("link mount radius", libm::hypot(link[0], link[1]))?;
            }
        }
        let w = 2.0 * core::f64::consts::PI * self.valve_bandwidth_hz;
        if self.spool != SpoolModel::Instant && w * h > MAX_VALVE_STEP {
            let max_hz = MAX_VALVE_STEP / (2.0 * core::f64::consts::PI * h);
            return Err(ParamError::ValveUnresolved {
                bandwidth_hz: self.valve_bandwidth_hz,
                max_hz,
            });
        }
        Ok(())
    }
}
