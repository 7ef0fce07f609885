crate::names::named_enum! {
    /// What happened in one step (SPEC §1). These are data, not errors.
    #[derive(PartialOrd, Ord)]
    pub enum Outcome as "outcome" {
        /// Lifts off with `ẏ > 0`; the next apex exists.
        Ok = "ok",
        /// Lifts off with `ẏ ≤ 0`: no next apex (the liftoff state is still reported).
        DescendingLiftoff = "descending_liftoff",
        /// The body reaches the ground, or the leg never returns to its rest length.
        Falls = "falls",
        /// At touchdown `ṙ ≥ 0`: the leg would leave the ground at once.
        NoStance = "no_stance",
        /// An approximate map has no real solution here.
        NoSolution = "no_solution",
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
