use crate::names::named_enum;

named_enum! {
    /// What happened in one step (SPEC §1). These are data, not errors.
    #[derive(PartialOrd, Ord)]
    pub enum Outcome as "outcome" {
        /// Lifts off with `ẏ > 0` and `ẋ ≥ 0`; the next apex exists and the body keeps
        /// running forward.
        Ok => "ok",
        /// Lifts off with `ẏ > 0` but `ẋ < 0`: the body bounces backwards. The next apex
        /// exists and is reported, but its speed is negative, so no step starts from it (an
        /// [`crate::ApexState`] has `ẋ_a ≥ 0`).
        Reverses => "reverses",
        /// Lifts off with `ẏ ≤ 0`: no next apex (the liftoff state is still reported).
        DescendingLiftoff => "descending_liftoff",
        /// The body reaches the ground, or the leg never lifts off (it never returns to its
        /// rest length or zero force: an overdamped leg, or too little energy).
        Falls => "falls",
        /// At touchdown `ṙ ≥ 0`: the leg would leave the ground at once.
        NoStance => "no_stance",
        /// An approximate map has no real solution here.
        NoSolution => "no_solution",
    }
}

impl Outcome {
    /// True when the step reaches a next apex (`Ok` or `Reverses`).
    pub fn reaches_apex(self) -> bool {
        matches!(self, Outcome::Ok | Outcome::Reverses)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_match_serde() {
        for o in Outcome::ALL {
            assert_eq!(serde_json::to_string(&o).unwrap(), format!("\"{o}\""));
            assert_eq!(o.as_str().parse::<Outcome>().unwrap(), o);
        }
        let e = "fell".parse::<Outcome>().unwrap_err().to_string();
        assert!(
            e.starts_with("invalid outcome = \"fell\": must be one of ok, "),
            "{e}"
        );
    }
}
