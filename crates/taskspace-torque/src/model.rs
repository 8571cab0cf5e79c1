//! The actuator as the torque loop sees it: the linearised valve-chamber model about the
//! centred valve and equal chamber pressures.
//!
//! Blocked joint, load pressure `p_L = p_A - p_B`, torque `tau = D p_L`: with the valve's
//! flow gain `K_q = k sqrt((p_s - p_t) / 2)` (m^3/s per unit opening, each edge dropping half
//! the supply) and chambers of volume `V` each (mid stroke, hose included),
//! `p_L' = (2 beta / V) (K_q x - C p_L / 2)`, so `tau' = G x - a tau` with `G = 2 beta D K_q / V`
//! (N m/s per unit opening) and `a = beta C / V`, `C = 2 C_int + C_ext`. On a free inertia `J`
//! the chambers are a spring of stiffness `4 beta D^2 / V`: hydraulic natural frequency
//! `w_h = sqrt(4 beta D^2 / (V J))`. Reference: H. E. Merritt, *Hydraulic Control Systems*,
//! 1967, sec. 6.2-6.4.
use fpu_real::Real;

/// Linearised parameters of one actuator (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorModel<T> {
    /// Displacement `D` (m^3/rad): chamber area times moment arm at the nominal angle.
    pub displacement: T,
    /// Chamber volume at mid stroke, hose included (m^3).
    pub chamber_volume: T,
    /// Effective bulk modulus at mid stroke (Pa).
    pub bulk_modulus: T,
    /// Flow coefficient of one metering edge at full opening (m^3/s/sqrt(Pa)).
    pub flow_coefficient: T,
    /// Supply pressure (Pa).
    pub supply_pressure: T,
    /// Tank pressure (Pa).
    pub tank_pressure: T,
    /// Leakage `2 C_int + C_ext` (m^3/s/Pa).
    pub leakage: T,
    /// Valve bandwidth (Hz).
    pub valve_bandwidth_hz: T,
    /// Rated valve current (A).
    pub rated_current: T,
    /// Torque limit (N m).
    pub tau_max: T,
}

impl ActuatorModel<f64> {
    /// The same model in `f32`, each number rounded to nearest (what a firmware embeds).
    pub fn to_f32(&self) -> ActuatorModel<f32> {
        ActuatorModel {
            displacement: self.displacement as f32,
            chamber_volume: self.chamber_volume as f32,
            bulk_modulus: self.bulk_modulus as f32,
            flow_coefficient: self.flow_coefficient as f32,
            supply_pressure: self.supply_pressure as f32,
            tank_pressure: self.tank_pressure as f32,
            leakage: self.leakage as f32,
            valve_bandwidth_hz: self.valve_bandwidth_hz as f32,
            rated_current: self.rated_current as f32,
            tau_max: self.tau_max as f32,
        }
    }
}

impl<T: Real> ActuatorModel<T> {
    /// Flow gain `K_q` (m^3/s per unit opening).
    pub fn flow_gain(&self) -> T {
        self.flow_coefficient * ((self.supply_pressure - self.tank_pressure) * T::c(0.5)).root()
    }

    /// Plant gain `G = 2 beta D K_q / V` (N m/s per unit opening).
    pub fn plant_gain(&self) -> T {
        T::c(2.0) * self.bulk_modulus * self.displacement * self.flow_gain() / self.chamber_volume
    }

    /// Leakage pole `a = beta C / V` (1/s).
    pub fn leakage_pole(&self) -> T {
        self.bulk_modulus * self.leakage / self.chamber_volume
    }

    /// Hydraulic natural frequency `w_h` (rad/s) on a load inertia `inertia` (kg m^2).
    pub fn hydraulic_natural_frequency(&self, inertia: T) -> T {
        (T::c(4.0) * self.bulk_modulus * self.displacement * self.displacement
            / (self.chamber_volume * inertia))
            .root()
    }
}
