//! One stride over a [`Terrain`]: the flight until the toe reaches the ground under it, the
//! stance on that level through any [`StanceMap`], the rise to the next apex (SPEC §6.1).
//!
//! The plant of a closed-loop run calls it with the exact map; a model-based controller calls
//! it with its model, so prediction and plant share every line but the stance.

use crate::apex_map::{apex_return_map, Step};
use crate::error::{finite, SlipError};
use crate::math::brent::brent;
use crate::model::{ApexState, Outcome, SlipParams};
use crate::names::named_enum;
use crate::simulate::WorldApex;
use crate::stance::StanceMap;

use super::Terrain;

impl WorldApex {
    /// Height above the ground under the apex, `Y − h(x)` (the reported apex height).
    #[inline]
    pub fn height_above(&self, terrain: &Terrain) -> f64 {
        self.height - terrain.height_at(self.x)
    }
}

/// How the leg is placed for the coming touchdown.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum LegPlacement {
    /// Held at this angle from the apex to touchdown (rad).
    Fixed(f64),
    /// Swing-leg retraction: `θ(t) = angle_at_apex − rate · t` after the apex (rad, rad/s).
    Retracting {
        /// Leg angle at the apex (rad).
        angle_at_apex: f64,
        /// Retraction rate `ω` (rad/s; positive moves the toe backwards).
        rate: f64,
    },
}

impl LegPlacement {
    /// The leg angle `t` seconds after the apex.
    #[inline]
    pub fn angle_at(&self, t: f64) -> f64 {
        match *self {
            LegPlacement::Fixed(angle) => angle,
            LegPlacement::Retracting {
                angle_at_apex,
                rate,
            } => angle_at_apex - rate * t,
        }
    }
}

/// Where the flight from an apex ends.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Landing {
    /// The toe touches down on the ground at `level`, with the leg at `angle`.
    On {
        /// Ground level under the toe (m).
        level: f64,
        /// Touchdown angle (rad).
        angle: f64,
    },
    /// The toe meets the riser of a step up at `edge` while below its top.
    Trips {
        /// The step's position (m).
        edge: f64,
    },
    /// The toe is below the ground already at the apex: the leg cannot be placed.
    NotPlaced,
}

named_enum! {
    /// How a stride over terrain ended.
    #[derive(PartialOrd, Ord)]
    pub enum StrideEnd as "stride_end" {
        /// The next apex was reached (moving forward, above the ground).
        Apex => "apex",
        /// The body reached the ground (in stance, or the next apex is not above the ground).
        Falls => "falls",
        /// The toe met the riser of a step.
        Trips => "trips",
        /// The leg could not be placed at the commanded angle.
        LegNotPlaced => "leg_not_placed",
        /// At touchdown the leg would leave the ground at once.
        NoStance => "no_stance",
        /// Lifted off moving down.
        DescendingLiftoff => "descending_liftoff",
        /// The next apex moves backwards.
        Reverses => "reverses",
        /// The model map has no solution here (never the exact plant).
        NoSolution => "no_solution",
    }
}

/// One stride over terrain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerrainStep {
    /// How it ended.
    pub end: StrideEnd,
    /// Where the flight ended.
    pub landing: Landing,
    /// The flat-ground step on the touchdown level (apex height `Y − H`), when the toe
    /// touched down.
    pub step: Option<Step>,
    /// The next apex, when `end` is [`StrideEnd::Apex`].
    pub next: Option<WorldApex>,
}

/// Root tolerance of the retracting touchdown time (s).
const TIME_TOLERANCE: f64 = 1e-14;

/// Where the toe of `leg` placed at `apex` first reaches the ground (SPEC §6.1).
pub fn landing(
    params: &SlipParams,
    terrain: &Terrain,
    apex: &WorldApex,
    leg: &LegPlacement,
) -> Result<Landing, SlipError> {
    let l0 = params.leg_length();
    let g = params.gravity();
    let toe = |t: f64| {
        let (s, c) = leg.angle_at(t).sin_cos();
        (
            apex.x + (apex.speed * t + l0 * s),
            apex.height - 0.5 * g * t * t - l0 * c,
        )
    };
    let (x0, y0) = toe(0.0);
    crate::flight::check_touchdown_angle(leg.angle_at(0.0))?;
    let mut segment = terrain.segment(x0);
    if !(y0 > terrain.level(segment)) {
        return Ok(Landing::NotPlaced);
    }
    // Time at which the toe reaches `level` (it falls monotonically while θ ≥ 0 retracts).
    let reach = |level: f64| -> Result<f64, SlipError> {
        match *leg {
            // The flat-ground fall time of SPEC §1 from the apex height Y − H.
            LegPlacement::Fixed(angle) => {
                Ok((2.0 * ((apex.height - level) - l0 * angle.cos()) / g).sqrt())
            }
            LegPlacement::Retracting { .. } => {
                let gap = |t: f64| toe(t).1 - level;
                let mut hi = (2.0 * (apex.height - level + l0) / g).sqrt();
                while gap(hi) > 0.0 {
                    hi *= 2.0;
                    finite("retraction_touchdown_time", hi)?;
                }
                brent(gap, (0.0, gap(0.0)), (hi, gap(hi)), TIME_TOLERANCE, 200)
                    .map_err(SlipError::from)
            }
        }
    };
    loop {
        let level = terrain.level(segment);
        let t = reach(level)?;
        let (x, _) = toe(t);
        match terrain.segment_end(segment) {
            Some(edge) if x >= edge && apex.speed > 0.0 => {
                // The toe crosses the edge before reaching this level.
                let t_edge = brent(
                    |t| toe(t).0 - edge,
                    (0.0, x0 - edge),
                    (t, x - edge),
                    TIME_TOLERANCE,
                    200,
                )?;
                let next = terrain.level(segment + 1);
                if toe(t_edge).1 < next {
                    return Ok(Landing::Trips { edge });
                }
                segment += 1;
            }
            _ => {
                let angle = leg.angle_at(t);
                crate::flight::check_touchdown_angle(angle)?;
                return Ok(Landing::On { level, angle });
            }
        }
    }
}

/// One stride of `map` over `terrain` from `apex` with the leg placed as `leg`, on the body
/// `params` (SPEC §6.1). On flat ground it is bit-identical to
/// [`apex_return_map`] from the apex height `Y`.
///
/// Errors only on invalid input or a numerical failure of the map; physical ends are in
/// [`TerrainStep::end`].
pub fn terrain_stride<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    terrain: &Terrain,
    apex: &WorldApex,
    leg: &LegPlacement,
) -> Result<TerrainStep, SlipError> {
    let landing = landing(params, terrain, apex, leg)?;
    let ended = |end| TerrainStep {
        end,
        landing,
        step: None,
        next: None,
    };
    let (level, angle) = match landing {
        Landing::On { level, angle } => (level, angle),
        Landing::Trips { .. } => return Ok(ended(StrideEnd::Trips)),
        Landing::NotPlaced => return Ok(ended(StrideEnd::LegNotPlaced)),
    };
    let relative = ApexState::new(apex.height - level, apex.speed)?;
    let step = apex_return_map(map, params, &relative, angle)?;
    let mut out = TerrainStep {
        end: match step.outcome {
            Outcome::Ok => StrideEnd::Apex,
            Outcome::Reverses => StrideEnd::Reverses,
            Outcome::DescendingLiftoff => StrideEnd::DescendingLiftoff,
            Outcome::Falls => StrideEnd::Falls,
            Outcome::NoStance => StrideEnd::NoStance,
            Outcome::NoSolution => StrideEnd::NoSolution,
        },
        landing,
        step: Some(step),
        next: None,
    };
    let (Some(next), Some(t_stance), Some((_, vy_lo))) = (
        step.next_apex,
        step.stance.stance_time(),
        step.liftoff_velocity,
    ) else {
        if out.end == StrideEnd::Apex {
            out.end = StrideEnd::Falls;
        }
        return Ok(out);
    };
    let reached = WorldApex {
        t: apex.t + step.touchdown.fall_time + t_stance + vy_lo / params.gravity(),
        x: apex.x + next.x,
        height: level + next.height,
        speed: next.speed,
    };
    out.end = if !(reached.speed >= 0.0) {
        StrideEnd::Reverses
    } else if !(reached.height_above(terrain) > 0.0) {
        StrideEnd::Falls
    } else {
        out.next = Some(reached);
        StrideEnd::Apex
    };
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stance::Geyer;

    fn params() -> SlipParams {
        SlipParams::builder(20000.0)
            .mass(80.0)
            .leg_length(1.0)
            .gravity(9.81)
            .build()
            .unwrap()
    }

    fn apex(height: f64) -> WorldApex {
        WorldApex {
            t: 0.0,
            x: 0.0,
            height,
            speed: 5.0,
        }
    }

    #[test]
    fn flat_ground_is_the_flat_apex_return_map_bit_for_bit() {
        let p = params();
        for &(y, th) in &[(1.0, 0.41), (1.05, 0.45), (0.98, 0.38)] {
            let s = terrain_stride(
                &Geyer,
                &p,
                &Terrain::flat(),
                &apex(y),
                &LegPlacement::Fixed(th),
            )
            .unwrap();
            let flat = apex_return_map(&Geyer, &p, &ApexState::new(y, 5.0).unwrap(), th).unwrap();
            assert_eq!(s.step, Some(flat));
            let next = s.next.unwrap();
            let n = flat.next_apex.unwrap();
            assert_eq!((next.x, next.height, next.speed), (n.x, n.height, n.speed));
        }
    }

    #[test]
    fn a_step_is_a_flat_stride_from_the_relative_apex() {
        let p = params();
        // The toe lands beyond x = 0.5 on the level 0.1: the stride equals the flat one
        // from Y − 0.1, shifted up by 0.1.
        let t = Terrain::from_steps(0.0, &[(0.5, 0.1), (3.0, 0.2)]).unwrap();
        let s = terrain_stride(&Geyer, &p, &t, &apex(1.1), &LegPlacement::Fixed(0.3)).unwrap();
        assert_eq!(
            s.landing,
            Landing::On {
                level: 0.1,
                angle: 0.3
            }
        );
        let flat = apex_return_map(&Geyer, &p, &ApexState::new(1.0, 5.0).unwrap(), 0.3).unwrap();
        let n = flat.next_apex.unwrap();
        let next = s.next.unwrap();
        assert_eq!(next.height, 0.1 + n.height);
        assert_eq!(next.x, n.x);
    }

    #[test]
    fn toes_trip_on_risers_and_cannot_be_placed_in_the_ground() {
        let p = params();
        // The toe starts at x = sin 0.3 ≈ 0.296, 1 − cos 0.3 ≈ 0.045 m above flat ground, and
        // is 0.036 m up when it reaches x = 0.5 (after 0.041 s at 5 m/s): below a 0.04 m step.
        let t = Terrain::from_steps(0.0, &[(0.5, 0.04)]).unwrap();
        let s = terrain_stride(&Geyer, &p, &t, &apex(1.0), &LegPlacement::Fixed(0.3)).unwrap();
        assert_eq!(
            (s.end, s.landing),
            (StrideEnd::Trips, Landing::Trips { edge: 0.5 })
        );
        let t = Terrain::from_steps(0.0, &[(0.2, 0.1)]).unwrap();
        let s = terrain_stride(&Geyer, &p, &t, &apex(1.0), &LegPlacement::Fixed(0.3)).unwrap();
        assert_eq!(s.end, StrideEnd::LegNotPlaced);
        // A step down ahead: the toe passes over the edge and lands on the lower level.
        let t = Terrain::from_steps(0.0, &[(0.35, -0.2)]).unwrap();
        let s = terrain_stride(&Geyer, &p, &t, &apex(1.0), &LegPlacement::Fixed(0.3)).unwrap();
        assert_eq!(
            s.landing,
            Landing::On {
                level: -0.2,
                angle: 0.3
            }
        );
    }

    #[test]
    fn a_retracting_leg_lands_where_its_angle_meets_the_ground() {
        let p = params();
        let leg = LegPlacement::Retracting {
            angle_at_apex: 0.45,
            rate: 1.5,
        };
        let flat = Terrain::flat();
        let Landing::On { level, angle } = landing(&p, &flat, &apex(1.0), &leg).unwrap() else {
            panic!()
        };
        assert_eq!(level, 0.0);
        // At touchdown the body is l0 cos θ above the ground after the fall time of θ.
        let t = (0.45 - angle) / 1.5;
        let body = 1.0 - 0.5 * 9.81 * t * t;
        assert!((body - angle.cos()).abs() < 1e-12, "{body} {angle}");
        // Holding the touchdown angle from the apex reaches the same point.
        let held = landing(&p, &flat, &apex(1.0), &LegPlacement::Fixed(angle)).unwrap();
        assert_eq!(held, Landing::On { level: 0.0, angle });
    }
}
