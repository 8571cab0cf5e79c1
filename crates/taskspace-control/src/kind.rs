//! The eight controllers of SPEC sec. 3 by number, their names (the one place that names
//! them: reports, tables and bindings take the names from here), and what distinguishes them.
/// The eight controllers of SPEC sec. 3, numbered as there.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ControllerKind {
    /// 1: velocity-based with joint velocity integration.
    C1,
    /// 2: velocity-based without joint velocity integration.
    C2,
    /// 3: acceleration-based, Hsu-Hauser-Sastry.
    C3,
    /// 4: simplified acceleration-based, null space premultiplied by `M`.
    C4,
    /// 5: simplified acceleration-based, null-space torque (no `M`).
    C5,
    /// 6: Gauss / operational-space control.
    C6,
    /// 7: dynamical decoupling, null-space torque.
    C7,
    /// 8: dynamical decoupling, null-space acceleration premultiplied by `M`.
    C8,
}

impl ControllerKind {
    /// All eight, in order.
    pub const ALL: [ControllerKind; 8] =
        [Self::C1, Self::C2, Self::C3, Self::C4, Self::C5, Self::C6, Self::C7, Self::C8];

    /// The SPEC's number, 1-8.
    pub fn number(self) -> u8 {
        match self {
            Self::C1 => 1,
            Self::C2 => 2,
            Self::C3 => 3,
            Self::C4 => 4,
            Self::C5 => 5,
            Self::C6 => 6,
            Self::C7 => 7,
            Self::C8 => 8,
        }
    }

    /// The controller with SPEC number `n`, if `1 <= n <= 8`.
    pub fn from_number(n: u8) -> Option<Self> {
        Self::ALL.iter().copied().find(|k| k.number() == n)
    }

    /// A short descriptive name, for a table cell (the firmware report, the Python
    /// package); [`Self::description`] is the longer form for a legend.
    pub fn name(self) -> &'static str {
        match self {
            Self::C1 => "velocity, integrated",
            Self::C2 => "velocity",
            Self::C3 => "Hsu-Hauser-Sastry",
            Self::C4 => "simplified, M null space",
            Self::C5 => "simplified",
            Self::C6 => "operational space",
            Self::C7 => "decoupling, torque",
            Self::C8 => "decoupling, acceleration",
        }
    }

    /// What the controller is, for a legend (the simulation's tables): [`Self::name`] with
    /// what tells it from its sibling.
    pub fn description(self) -> &'static str {
        match self {
            Self::C1 => "velocity-based with joint velocity integration",
            Self::C2 => "velocity-based",
            Self::C3 => "Hsu-Hauser-Sastry",
            Self::C4 => "simplified (M in the null space)",
            Self::C5 => "simplified (null-space torque)",
            Self::C6 => "operational space (Khatib)",
            Self::C7 => "dynamical decoupling (null-space torque)",
            Self::C8 => "dynamical decoupling (null-space acceleration)",
        }
    }

    /// Whether the law solves with `M` (controllers 6-8).
    pub fn inverts_mass(self) -> bool {
        matches!(self, Self::C6 | Self::C7 | Self::C8)
    }

    /// Whether the law is velocity-based (controllers 1-2: reference `xd_r`).
    pub fn is_velocity_based(self) -> bool {
        matches!(self, Self::C1 | Self::C2)
    }
}
