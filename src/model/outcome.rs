/// What happened in one step (SPEC §1). These are data, not errors.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Lifts off with `ẏ > 0` and `ẋ ≥ 0`; the next apex exists and the body keeps running
    /// forward.
    Ok,
    /// Lifts off with `ẏ > 0` but `ẋ < 0`: the body bounces backwards. The next apex exists
    /// and is reported, but its speed is negative, so it is no apex a next step can start
    /// from (an [`crate::ApexState`] has `ẋ_a ≥ 0`).
    Reverses,
    /// Lifts off with `ẏ ≤ 0`: no next apex (the liftoff state is still reported).
    DescendingLiftoff,
    /// The body reaches the ground, or the leg never returns to its rest length.
    Falls,
    /// At touchdown `ṙ ≥ 0`: the leg would leave the ground at once.
    NoStance,
    /// An approximate map has no real solution here.
    NoSolution,
}

impl Outcome {
    /// All outcomes, in the order of SPEC §1.
    pub const ALL: [Outcome; 6] = [
        Outcome::Ok,
        Outcome::Reverses,
        Outcome::DescendingLiftoff,
        Outcome::Falls,
        Outcome::NoStance,
        Outcome::NoSolution,
    ];

    /// True when the step reaches a next apex (`Ok` or `Reverses`).
    pub fn reaches_apex(self) -> bool {
        matches!(self, Outcome::Ok | Outcome::Reverses)
    }

    /// The snake_case name used in files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Ok => "ok",
            Outcome::Reverses => "reverses",
            Outcome::DescendingLiftoff => "descending_liftoff",
            Outcome::Falls => "falls",
            Outcome::NoStance => "no_stance",
            Outcome::NoSolution => "no_solution",
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_match_serde() {
        for o in Outcome::ALL {
            assert_eq!(serde_json::to_string(&o).unwrap(), format!("\"{o}\""));
        }
    }
}
