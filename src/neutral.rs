//! The neutral touchdown angle: the angle whose stance is symmetric, `θ_lo = −θ_td` (SPEC §4).
//!
//! For `ẋ_a = 0` it is `0` by symmetry. For `ẋ_a > 0` it is the root of
//! $f(\theta) = \theta_{lo}(\theta) + \theta$ nearest the vertical with the toe ahead: the
//! search scans outward from `θ = 0` in steps of [`SCAN_STEP`] until `f` changes sign between
//! two angles at which the stance lifts off, then polishes the bracket with Brent's method.
//! Any [`StanceMap`] can be used: with [`crate::stance::ExactStance`] this is the true neutral
//! angle; with an approximation it is the angle at which *that* map predicts a symmetric
//! stance.
//!
//! [`neutral_angle_seeded`] finds the same root with far fewer evaluations of an expensive map
//! by starting from the neutral angle of a cheap, accurate one (the study seeds the exact map
//! with [`crate::stance::GravityAveraged`]): secant steps from the seed until the sign changes,
//! then Brent's method on that small bracket. Where the seed gives no bracket it falls back to
//! the scan.
//!
//! Both are driven by [`NeutralSearch`], which asks for one step at a time; [`neutral_angles`]
//! advances many searches together, computing their steps at once (in lockstep for the exact
//! map), with the same answers to the bit.

use crate::apex_map::{apex_return_map, apex_return_maps, Step};
use crate::error::SlipError;
use crate::flight::touchdown_height;
use crate::math::brent::{Brent, BrentStep};
use crate::model::{ApexState, SlipParams};
use crate::stance::StanceMap;

/// Step of the outward scan (rad): fine enough not to step over a pair of roots on the
/// paper's grid, coarse enough to bracket in a few dozen evaluations.
pub const SCAN_STEP: f64 = 0.02;
/// The scan stops this far from the horizontal (rad).
const SCAN_MARGIN: f64 = 0.02;
/// Root tolerance in angle (rad); the exact map's own error adds about `1e-12`.
const ANGLE_TOLERANCE: f64 = 1e-13;

/// First step from the seed (rad): about the seed map's error in the neutral angle.
const SEED_STEP: f64 = 1e-3;
/// Secant steps from the seed before falling back to the scan.
const SEED_TRIES: usize = 8;

/// The result of a neutral-angle search.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum Neutral {
    /// The neutral angle (rad).
    Angle(f64),
    /// No neutral angle exists in `[0, π/2)`; the text says why.
    None(String),
}

impl Neutral {
    /// The angle, if one was found.
    pub fn angle(&self) -> Option<f64> {
        match self {
            Neutral::Angle(a) => Some(*a),
            Neutral::None(_) => None,
        }
    }
}

/// `θ_lo(θ) + θ` from the step at touchdown angle `angle`, or `None` when the stance does not
/// lift off.
fn symmetry_defect(step: Result<Step, SlipError>, angle: f64) -> Result<Option<f64>, SlipError> {
    Ok(step?.stance.liftoff().map(|lo| lo.angle + angle))
}

/// The range of touchdown angles searched, from the first at which the body touches down;
/// `None` when it touches down at none.
fn search_range(params: &SlipParams, apex: &ApexState) -> Result<Option<(f64, f64)>, SlipError> {
    let last = std::f64::consts::FRAC_PI_2 - SCAN_MARGIN;
    Ok(first_touchdown_angle(params, apex, last)?.map(|first| (first, last)))
}

/// A neutral-angle search as a resumable state machine: [`NeutralSearch::next_angle`] gives
/// the touchdown angle whose step it needs next (or the answer), [`NeutralSearch::feed`] takes
/// that step. The searches of many conditions can so advance together, their steps computed
/// at once ([`neutral_angles`]); [`neutral_angle`] and [`neutral_angle_seeded`] drive one.
#[derive(Debug)]
pub struct NeutralSearch {
    params: SlipParams,
    apex: ApexState,
    phase: Phase,
    /// The angle [`NeutralSearch::next_angle`] last asked for.
    asked: f64,
}

/// What a [`NeutralSearch`] needs next.
#[derive(Debug)]
pub enum NeutralRequest {
    /// The step from the search's apex at this touchdown angle, given to
    /// [`NeutralSearch::feed`].
    Step(f64),
    /// The search's answer.
    Done(Result<Neutral, SlipError>),
}

#[derive(Debug)]
enum Phase {
    /// Seeded: the defect at the seed's neutral angle.
    SeedStart {
        range: (f64, f64),
        start: f64,
    },
    /// Seeded: secant steps from the seed, `x0` evaluated, `x1` next.
    Secant {
        range: (f64, f64),
        x0: f64,
        f0: f64,
        x1: f64,
        tries: usize,
    },
    /// The outward scan; `previous` is the last angle that lifted off, if the one before this
    /// did.
    Scan {
        range: (f64, f64),
        k: usize,
        previous: Option<(f64, f64)>,
        lifted_off: bool,
    },
    /// Brent's method on the bracket `a < b`; a failure falls back to the scan of `range`
    /// when it came from the seed, and is the answer when it came from the scan.
    Polish {
        brent: Brent,
        a: f64,
        b: f64,
        fallback: Option<(f64, f64)>,
    },
    Done(Option<Result<Neutral, SlipError>>),
}

impl NeutralSearch {
    /// The scan of [`neutral_angle`] for `apex` and the stiffness in `params`.
    pub fn scan(params: &SlipParams, apex: &ApexState) -> Self {
        let phase = if apex.speed() == 0.0 {
            Phase::Done(Some(Ok(Neutral::Angle(0.0))))
        } else {
            match search_range(params, apex) {
                Ok(Some(range)) => Self::scan_of(range),
                Ok(None) => Phase::Done(Some(Ok(Neutral::None(format!(
                    "the apex height {} m is too low to touch down with the leg less than {} \
                     rad from the vertical",
                    apex.height(),
                    std::f64::consts::FRAC_PI_2 - SCAN_MARGIN
                ))))),
                Err(e) => Phase::Done(Some(Err(e))),
            }
        };
        Self::with(params, apex, phase)
    }

    /// The search of [`neutral_angle_seeded`]: the neutral angle of `seed` is found here, at
    /// once; the map searched is the one whose steps are fed.
    pub fn seeded<S: StanceMap + ?Sized>(seed: &S, params: &SlipParams, apex: &ApexState) -> Self {
        let mut search = Self::scan(params, apex);
        if let Phase::Scan { range, .. } = search.phase {
            // The seed's own scan, over the same range.
            let (first, last) = range;
            match Self::with(params, apex, Self::scan_of(range)).run(seed) {
                Ok(Neutral::Angle(start)) if (first..=last).contains(&start) => {
                    search.phase = Phase::SeedStart { range, start };
                }
                _ => {}
            }
        }
        search
    }

    fn with(params: &SlipParams, apex: &ApexState, phase: Phase) -> Self {
        Self {
            params: *params,
            apex: *apex,
            phase,
            asked: f64::NAN,
        }
    }

    fn scan_of(range: (f64, f64)) -> Phase {
        Phase::Scan {
            range,
            k: 0,
            previous: None,
            lifted_off: false,
        }
    }

    /// The touchdown angle whose step the search needs next, or its answer (given once; after
    /// it the search is spent).
    pub fn next_angle(&mut self) -> NeutralRequest {
        loop {
            let angle = match &mut self.phase {
                Phase::SeedStart { start, .. } => *start,
                Phase::Secant {
                    range: (first, last),
                    x1,
                    tries,
                    ..
                } => {
                    if *tries == SEED_TRIES || !(*first..=*last).contains(x1) {
                        self.phase = Self::scan_of((*first, *last));
                        continue;
                    }
                    *x1
                }
                Phase::Scan {
                    range: (first, last),
                    k,
                    lifted_off,
                    ..
                } => {
                    let angle = *first + SCAN_STEP * *k as f64;
                    if angle > *last {
                        let (first, last) = (*first, *last);
                        return NeutralRequest::Done(Ok(Neutral::None(if *lifted_off {
                            format!(
                                "θ_lo + θ_td never changes sign from negative to positive for \
                                 θ_td in [{first}, {last}] rad"
                            )
                        } else {
                            format!("the stance never lifts off for θ_td in [{first}, {last}] rad")
                        })));
                    }
                    angle
                }
                Phase::Polish { brent, .. } => match brent.next_point() {
                    BrentStep::Evaluate(x) => x,
                    BrentStep::Root(root) => return NeutralRequest::Done(Ok(Neutral::Angle(root))),
                },
                Phase::Done(answer) => {
                    return NeutralRequest::Done(answer.take().expect("the answer is given once"))
                }
            };
            self.asked = angle;
            return NeutralRequest::Step(angle);
        }
    }

    /// The step at the angle [`NeutralSearch::next_angle`] last asked for. Panics when the
    /// search has given its answer (there is no step to take).
    pub fn feed(&mut self, step: Result<Step, SlipError>) {
        let x = self.asked;
        let defect = symmetry_defect(step, x);
        self.phase = match (
            std::mem::replace(&mut self.phase, Phase::Done(None)),
            defect,
        ) {
            (Phase::Done(_), _) => panic!("a finished neutral-angle search was fed a step"),
            (
                Phase::Polish {
                    mut brent,
                    a,
                    b,
                    fallback,
                },
                defect,
            ) => {
                // Where the stance does not lift off (or fails), f is undefined: Brent stops.
                let (value, undefined_at) = match defect {
                    Ok(Some(v)) => (v, None),
                    _ => (f64::NAN, Some(x)),
                };
                match brent.feed(value) {
                    Ok(()) => Phase::Polish {
                        brent,
                        a,
                        b,
                        fallback,
                    },
                    Err(_) => Self::unpolished(a, b, undefined_at, fallback),
                }
            }
            // Before Brent's method, a failed step is the answer, and so is an exact root.
            (_, Err(e)) => Phase::Done(Some(Err(e))),
            (_, Ok(Some(0.0))) => Phase::Done(Some(Ok(Neutral::Angle(x)))),
            (Phase::SeedStart { range, .. } | Phase::Secant { range, .. }, Ok(None)) => {
                Self::scan_of(range)
            }
            // f rises through the root: it lies above the seed where f < 0.
            (Phase::SeedStart { range, start }, Ok(Some(f0))) => Phase::Secant {
                range,
                x0: start,
                f0,
                x1: start + SEED_STEP.copysign(-f0),
                tries: 0,
            },
            (
                Phase::Secant {
                    range, x0, f0, x1, ..
                },
                Ok(Some(f1)),
            ) if f1.signum() != f0.signum() => {
                let (lo, hi) = if x0 < x1 {
                    ((x0, f0), (x1, f1))
                } else {
                    ((x1, f1), (x0, f0))
                };
                if lo.1 < 0.0 {
                    Self::polish(lo, hi, Some(range))
                } else {
                    // A root where f falls: not the neutral angle.
                    Self::scan_of(range)
                }
            }
            (
                Phase::Secant {
                    range,
                    x0,
                    f0,
                    x1,
                    tries,
                },
                Ok(Some(f1)),
            ) => {
                // Past the secant's root by half a step again, to bracket it; never
                // farther than a scan step, and always onward.
                let secant = -f1 * (x1 - x0) / (f1 - f0);
                let step = if secant.is_finite() && secant.signum() == (x1 - x0).signum() {
                    1.5 * secant
                } else {
                    2.0 * (x1 - x0)
                };
                Phase::Secant {
                    range,
                    x0: x1,
                    f0: f1,
                    x1: x1 + step.clamp(-SCAN_STEP, SCAN_STEP),
                    tries: tries + 1,
                }
            }
            (
                Phase::Scan {
                    range,
                    k,
                    lifted_off,
                    ..
                },
                Ok(None),
            ) => Phase::Scan {
                range,
                k: k + 1,
                previous: None,
                lifted_off,
            },
            (
                Phase::Scan {
                    range, k, previous, ..
                },
                Ok(Some(f)),
            ) => match previous {
                Some((a, fa)) if fa < 0.0 && f > 0.0 => Self::polish((a, fa), (x, f), None),
                _ => Phase::Scan {
                    range,
                    k: k + 1,
                    previous: Some((x, f)),
                    lifted_off: true,
                },
            },
        };
    }

    /// Brent's method on the bracket `lo < hi` with `f(lo) < 0 < f(hi)`.
    fn polish((a, fa): (f64, f64), (b, fb): (f64, f64), fallback: Option<(f64, f64)>) -> Phase {
        match Brent::new((a, fa), (b, fb), ANGLE_TOLERANCE, 200) {
            Ok(brent) => Phase::Polish {
                brent,
                a,
                b,
                fallback,
            },
            Err(_) => Self::unpolished(a, b, None, fallback),
        }
    }

    /// After Brent's method failed on `[a, b]`: the scan of the seeded search, or the answer.
    fn unpolished(
        a: f64,
        b: f64,
        undefined_at: Option<f64>,
        fallback: Option<(f64, f64)>,
    ) -> Phase {
        match fallback {
            Some(range) => Self::scan_of(range),
            None => Phase::Done(Some(Ok(Neutral::None(format!(
                "θ_lo + θ_td changes sign in [{a}, {b}] rad but the stance does not lift off at \
                 {} rad inside it",
                undefined_at.unwrap_or(a)
            ))))),
        }
    }

    /// Runs the search to its answer with the steps of `map`, one at a time.
    fn run<M: StanceMap + ?Sized>(mut self, map: &M) -> Result<Neutral, SlipError> {
        loop {
            match self.next_angle() {
                NeutralRequest::Step(angle) => {
                    let step = apex_return_map(map, &self.params, &self.apex, angle);
                    self.feed(step);
                }
                NeutralRequest::Done(answer) => return answer,
            }
        }
    }
}

/// Runs `searches` to their answers (in order) with the steps of `map`, the steps the
/// pending searches ask for computed together ([`apex_return_maps`]; the exact map integrates
/// them in lockstep). The same answers as running each alone.
pub fn neutral_angles<M: StanceMap + ?Sized>(
    map: &M,
    mut searches: Vec<NeutralSearch>,
) -> Vec<Result<Neutral, SlipError>> {
    let mut answers: Vec<Option<Result<Neutral, SlipError>>> =
        searches.iter().map(|_| None).collect();
    let mut pending: Vec<usize> = (0..searches.len()).collect();
    let mut steps = Vec::with_capacity(searches.len());
    while !pending.is_empty() {
        steps.clear();
        pending.retain(|&i| match searches[i].next_angle() {
            NeutralRequest::Step(angle) => {
                steps.push((searches[i].params, searches[i].apex, angle));
                true
            }
            NeutralRequest::Done(answer) => {
                answers[i] = Some(answer);
                false
            }
        });
        for (&i, step) in pending.iter().zip(apex_return_maps(map, &steps)) {
            searches[i].feed(step);
        }
    }
    answers
        .into_iter()
        .map(|a| a.expect("every search answered"))
        .collect()
}

/// The neutral touchdown angle of `map`, searched from the neutral angle of `seed`, a cheaper
/// map that approximates it well (see the module documentation). Falls back to
/// [`neutral_angle`] when the seed has no neutral angle or gives no bracket.
///
/// The root is the same as [`neutral_angle`]'s to within the root tolerance and the map's own
/// error (about `1e-12` rad for the exact map) wherever the two maps' roots lie in the same
/// scan interval, which a test checks over the paper's grid.
pub fn neutral_angle_seeded<M, S>(
    map: &M,
    seed: &S,
    params: &SlipParams,
    apex: &ApexState,
) -> Result<Neutral, SlipError>
where
    M: StanceMap + ?Sized,
    S: StanceMap + ?Sized,
{
    NeutralSearch::seeded(seed, params, apex).run(map)
}

/// The smallest angle in `[0, last]` at which the body touches down from `apex`
/// (`y_a > l0 cos θ`), or `None` when it touches down at none.
fn first_touchdown_angle(
    params: &SlipParams,
    apex: &ApexState,
    last: f64,
) -> Result<Option<f64>, SlipError> {
    let l0 = params.leg_length();
    let height = apex.height();
    let mut angle = if height > l0 {
        0.0
    } else {
        (height / l0).acos()
    };
    // acos rounds, and near the vertical cos θ rounds to 1: step out until the apex is above
    // the touchdown height, doubling the step from 1e-12 rad.
    let mut step = 1e-12;
    while angle <= last && !(height > touchdown_height(params, angle)?) {
        angle += step;
        step *= 2.0;
    }
    Ok((angle <= last).then_some(angle))
}

/// The neutral touchdown angle of `map` for `apex` and the stiffness in `params`.
///
/// Errors only on invalid input or a numerical failure of the map.
pub fn neutral_angle<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    apex: &ApexState,
) -> Result<Neutral, SlipError> {
    NeutralSearch::scan(params, apex).run(map)
}
