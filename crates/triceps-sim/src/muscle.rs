//! The two triceps-surae muscles as tension-only spring/dampers, and the sides.

use serde::{Deserialize, Serialize};

/// Which muscle is activated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Muscle {
    /// Soleus: shank to heel (one joint, the ankle).
    Soleus,
    /// Gastrocnemius: thigh to heel (two joints, knee and ankle).
    Gastrocnemius,
    /// Both at once, each at half the stiffness.
    Both,
}

impl Muscle {
    /// The three conditions in report order.
    pub const ALL: [Muscle; 3] = [Muscle::Soleus, Muscle::Gastrocnemius, Muscle::Both];

    /// The name used in files and on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Muscle::Soleus => "soleus",
            Muscle::Gastrocnemius => "gastrocnemius",
            Muscle::Both => "both",
        }
    }

    /// The single muscles this condition activates.
    pub fn parts(&self) -> &'static [Muscle] {
        match self {
            Muscle::Soleus => &[Muscle::Soleus],
            Muscle::Gastrocnemius => &[Muscle::Gastrocnemius],
            Muscle::Both => &[Muscle::Soleus, Muscle::Gastrocnemius],
        }
    }
}

impl std::str::FromStr for Muscle {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "soleus" => Ok(Muscle::Soleus),
            "gastrocnemius" => Ok(Muscle::Gastrocnemius),
            "both" => Ok(Muscle::Both),
            _ => Err(format!(
                "unknown muscle `{s}` (soleus, gastrocnemius, both)"
            )),
        }
    }
}

/// Body side (the one side type of every gaitkit crate). Lab Y points left, so the
/// right side is at −Y ([`Side::y_sign`]).
pub use gait_core::Side;
