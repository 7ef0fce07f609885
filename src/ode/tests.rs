use super::tableau::{A, C, STAGES, STAGES_EXTENDED};
use super::*;

/// `y'' = −y` as a first-order system; the solution from `(1, 0)` is `(cos t, −sin t)`.
struct Harmonic;

impl OdeSystem<2> for Harmonic {
    fn derivative(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
        [y[1], -y[0]]
    }
}

/// [`Harmonic`] from `y = (1, 0)` at `t = 0` to `t_end`, without events: `y = (cos t, −sin t)`.
fn harmonic_until(t_end: f64, options: Options) -> Result<Solution<2>, OdeError> {
    integrate(
        &Harmonic,
        &Crossings::<0>([]),
        0.0,
        [1.0, 0.0],
        t_end,
        options,
        &mut (),
    )
}

/// Free fall `y'' = −g` from height `h0` with upward speed `v0`.
struct Ballistic {
    g: f64,
}

impl OdeSystem<2> for Ballistic {
    fn derivative(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
        [y[1], -self.g]
    }
}

/// Guards on the first component: zero crossings in the given directions.
struct Crossings<const M: usize>([Event; M]);

impl Crossings<2> {
    /// Every falling crossing recorded, the first rising one terminal.
    fn falling_then_rising() -> Self {
        Crossings([
            Event {
                direction: Direction::Falling,
                terminal: false,
            },
            Event {
                direction: Direction::Rising,
                terminal: true,
            },
        ])
    }
}

impl<const N: usize, const M: usize> EventFunctions<N, M> for Crossings<M> {
    fn events(&self) -> [Event; M] {
        self.0
    }
    fn guard(&self, _index: usize, _t: f64, y: &[f64; N]) -> f64 {
        y[0]
    }
}

#[derive(Default)]
struct Recorder {
    hits: Vec<(usize, f64)>,
}

impl<const N: usize> Observer<N> for Recorder {
    fn event(&mut self, hit: &EventHit<N>) {
        self.hits.push((hit.index, hit.t));
    }
}

fn accept_everything(h: f64) -> Options {
    Options {
        relative_tolerance: 1e10,
        absolute_tolerance: 1e10,
        max_step: f64::INFINITY,
        initial_step: Some(h),
        max_steps: 10,
    }
}

#[test]
fn tableau_satisfies_the_quadrature_order_conditions() {
    // Σ b_j c_j^q = 1/(q+1) for q = 0..7 (order 8), and each row of A sums to c.
    let b = &A[STAGES][..STAGES];
    for q in 0..8 {
        let s: f64 = b.iter().zip(C).map(|(bj, cj)| bj * cj.powi(q)).sum();
        assert!((s - 1.0 / (q as f64 + 1.0)).abs() < 1e-14, "q = {q}: {s}");
    }
    for (s, row) in A.iter().enumerate().take(STAGES_EXTENDED) {
        let sum: f64 = row.iter().sum();
        assert!((sum - C[s]).abs() < 1e-13, "row {s}: {sum} vs {}", C[s]);
    }
}

#[test]
fn local_error_is_of_order_nine_and_dense_output_of_order_eight() {
    // One step of size h from (1, 0): the local error of an order-8 method scales as h^9, that
    // of the order-7 interpolant at the midpoint as h^8.
    let errors = |h: f64| {
        let mut s = Dop853::new(&Harmonic, 0.0, [1.0, 0.0], accept_everything(h)).unwrap();
        s.step(h).unwrap();
        let end = (s.y()[0] - h.cos()).abs() + (s.y()[1] + h.sin()).abs();
        let mid = s.dense_output().eval(h / 2.0);
        let mid = (mid[0] - (h / 2.0).cos()).abs() + (mid[1] + (h / 2.0).sin()).abs();
        (end, mid)
    };
    let (e1, m1) = errors(0.8);
    let (e2, m2) = errors(0.4);
    let order_end = (e1 / e2).log2();
    let order_mid = (m1 / m2).log2();
    assert!(
        (8.5..9.7).contains(&order_end),
        "end-point order {order_end}"
    );
    assert!(
        (7.5..8.7).contains(&order_mid),
        "dense-output order {order_mid}"
    );
}

#[test]
fn dense_output_is_exact_at_both_ends_of_a_step() {
    let mut s = Dop853::new(
        &Harmonic,
        0.0,
        [1.0, 0.0],
        Options::with_tolerance(1e-6).unwrap(),
    )
    .unwrap();
    s.step(10.0).unwrap();
    let d = s.dense_output();
    assert_eq!(d.eval(d.t_start()), [1.0, 0.0]);
    let end = d.eval(d.t_end());
    for i in 0..2 {
        assert!((end[i] - s.y()[i]).abs() <= 1e-15);
    }
}

#[test]
fn global_error_follows_the_tolerance() {
    for tol in [1e-6, 1e-9, 1e-12] {
        let sol = harmonic_until(20.0, Options::with_tolerance(tol).unwrap()).unwrap();
        let err = (sol.y[0] - 20f64.cos())
            .abs()
            .max((sol.y[1] + 20f64.sin()).abs());
        // Over three periods the error stays within a small multiple of the tolerance.
        assert!(err < 50.0 * tol, "tol {tol}: error {err}");
        assert_eq!(sol.t, 20.0);
    }
}

#[test]
fn events_of_the_harmonic_oscillator_are_located_to_machine_precision() {
    let events = Crossings::falling_then_rising();
    let mut rec = Recorder::default();
    let sol = integrate(
        &Harmonic,
        &events,
        0.0,
        [1.0, 0.0],
        10.0,
        Options::with_tolerance(1e-12).unwrap(),
        &mut rec,
    )
    .unwrap();
    use std::f64::consts::PI;
    // cos t falls through zero at π/2, rises at 3π/2 (terminal).
    assert_eq!(rec.hits.len(), 2);
    assert_eq!(rec.hits[0].0, 0);
    assert!((rec.hits[0].1 - PI / 2.0).abs() < 1e-12, "{:?}", rec.hits);
    assert_eq!(rec.hits[1].0, 1);
    assert!((rec.hits[1].1 - 1.5 * PI).abs() < 1e-12, "{:?}", rec.hits);
    assert_eq!(sol.terminal_event.unwrap().index, 1);
    // The state there carries the global error of 25 steps at tolerance 1e-12.
    assert!(sol.y[0].abs() < 1e-11);
    assert!((sol.y[1] - 1.0).abs() < 1e-11, "{sol:?}");
}

#[test]
fn ballistic_landing_time_is_exact() {
    // y(t) = 2 + 3t − 4.905 t², y = 0 at t = (3 + sqrt(9 + 8·4.905))/9.81.
    let g = 9.81;
    let events = Crossings([Event {
        direction: Direction::Falling,
        terminal: true,
    }]);
    let sol = integrate(
        &Ballistic { g },
        &events,
        0.0,
        [2.0, 3.0],
        100.0,
        Options::with_tolerance(1e-12).unwrap(),
        &mut (),
    )
    .unwrap();
    let t_land = (3.0 + (9.0f64 + 2.0 * g * 2.0).sqrt()) / g;
    assert!((sol.t - t_land).abs() < 1e-13, "{} vs {t_land}", sol.t);
}

#[test]
fn a_guard_starting_at_zero_is_not_an_event_at_the_start() {
    // sin t starts at 0 and rises: a rising event must not fire at t = 0 but at 2π; the
    // falling one fires at π.
    struct Sine;
    impl OdeSystem<2> for Sine {
        fn derivative(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
            [y[1], -y[0]]
        }
    }
    for (direction, expected) in [
        (Direction::Rising, 2.0 * std::f64::consts::PI),
        (Direction::Falling, std::f64::consts::PI),
    ] {
        let events = Crossings([Event {
            direction,
            terminal: true,
        }]);
        let sol = integrate(
            &Sine,
            &events,
            0.0,
            [0.0, 1.0],
            10.0,
            Options::with_tolerance(1e-12).unwrap(),
            &mut (),
        )
        .unwrap();
        assert!((sol.t - expected).abs() < 1e-12, "{direction:?}: {}", sol.t);
    }
    // With one huge step the whole dip below zero lies inside it: the sampled dense output
    // still finds the return through zero near π (−sin t for y0 = (0, −1)), not the start. The
    // interpolant of a step this long is only accurate to a few percent.
    let events = Crossings([Event {
        direction: Direction::Rising,
        terminal: true,
    }]);
    let mut opts = accept_everything(4.0);
    opts.max_steps = 1;
    let sol = integrate(&Sine, &events, 0.0, [0.0, -1.0], 4.0, opts, &mut ()).unwrap();
    assert!((sol.t - std::f64::consts::PI).abs() < 0.2, "{}", sol.t);
}

#[test]
fn step_limit_and_bad_input_are_errors() {
    let mut opts = Options::with_tolerance(1e-12).unwrap();
    opts.max_steps = 3;
    let err = harmonic_until(100.0, opts).unwrap_err();
    assert!(
        matches!(err, OdeError::StepLimit { max_steps: 3, .. }),
        "{err}"
    );
    assert!(Options::with_tolerance(0.0).is_err());
    assert!(Options::with_tolerance(1e-20)
        .unwrap_err()
        .to_string()
        .contains("tolerance = 0.00000000000000000001"));
    assert!(Dop853::new(&Harmonic, 0.0, [f64::NAN, 0.0], opts).is_err());
}

/// Van der Pol's equation in the form of Hairer's driver `dr_dop853.f`:
/// `y1' = y2`, `y2' = ((1 − y1²) y2 − y1)/ε`.
struct VanDerPol {
    epsilon: f64,
}

impl OdeSystem<2> for VanDerPol {
    fn derivative(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
        [y[1], ((1.0 - y[0] * y[0]) * y[1] - y[0]) / self.epsilon]
    }
}

/// `dop853.f` (Hairer's code) on Van der Pol's equation with `ε = 1e-3`, `y(0) = (2, 0)`, to
/// `x = 2`, `RTOL = ATOL = 1e-9`, first step `1e-6`, dense output at every step (`IOUT = 3`):
/// the setting of Hairer's driver `dr_dop853.f` with the first step given. The published
/// output is the run of `dop853.f` recorded in russell's repository
/// (`russell_ode/data/logs/fortran_dop853_van_der_pol.txt`, pinned by its test
/// `test_dopri8_van_der_pol.rs`): the end state, the dense output at `x = 0.1, …, 1.9` with
/// the number of accepted steps before each, and the counts
/// `fcn = 21553, step = 1469, accpt = 1348, rejct = 121`.
#[test]
#[allow(clippy::excessive_precision)] // the digits as dop853.f prints them
fn van_der_pol_matches_hairers_dop853() {
    const DENSE: [(usize, f64, f64); 19] = [
        (75, 1.931611417501184, -0.7070951240604973),
        (128, 1.858493744364602, -0.7571048730691862),
        (177, 1.779738552663070, -0.8207783428730331),
        (243, 1.693630125574239, -0.9059325720860119),
        (316, 1.597323684590663, -1.028599021502069),
        (389, 1.485399833444327, -1.229027713191856),
        (462, 1.344513388516560, -1.655964097245392),
        (525, 1.102733648413240, -4.482889108091831),
        (631, -1.959570969570627, 0.6898639929483857),
        (687, -1.888370653007531, 0.7357375003150176),
        (738, -1.812037940682048, 0.7932568811217787),
        (795, -1.729133704161278, 0.8685148673473582),
        (867, -1.637364675331517, 0.9733118754352394),
        (940, -1.532633806061223, 1.134615914816403),
        (1014, -1.406045188743373, 1.434684142405845),
        (1085, -1.227570508060995, 2.379082947865465),
        (1186, 1.986867061114394, -0.6739232474182355),
        (1246, 1.917429871210668, -0.7162099941399320),
        (1298, 1.843292936171062, -0.7685214701753735),
    ];
    let options = Options::with_tolerance(1e-9)
        .unwrap()
        .with_initial_step(1e-6)
        .unwrap();
    let system = VanDerPol { epsilon: 1e-3 };
    let mut s = Dop853::new(&system, 0.0, [2.0, 0.0], options).unwrap();
    let close = |a: f64, b: f64, rel: f64| (a - b).abs() <= rel * b.abs();
    let mut next = 0;
    while s.t() < 2.0 {
        s.step(2.0).unwrap();
        let d = s.dense_output();
        while next < DENSE.len() && s.t() >= (next + 1) as f64 * 0.1 {
            let (steps, y1, y2) = DENSE[next];
            let y = d.eval((next + 1) as f64 * 0.1);
            assert_eq!(s.steps(), steps, "x = {}", (next + 1) as f64 * 0.1);
            // The interpolant agrees to rounding (the last printed digit, ~3e-15).
            assert!(close(y[0], y1, 1e-14) && close(y[1], y2, 1e-14), "{y:?}");
            next += 1;
        }
    }
    assert_eq!(next, DENSE.len());
    // The end state agrees in every printed digit.
    assert!(close(s.y()[0], 1.763234540172087, 1e-15), "{:?}", s.y());
    assert!(close(s.y()[1], -0.8356886819301910, 1e-15), "{:?}", s.y());
    assert_eq!((s.steps(), s.rejected_steps()), (1348, 121));
    // dop853.f adds 2 to NFCN at the start for f(x0, y0) and `hinit`'s one evaluation even
    // when the first step is given and `hinit` is not called: it counts one evaluation it
    // does not make. We count f(x0, y0), 11 per attempted step, 1 per accepted step and 3
    // per dense output: 1 + 11·1469 + 4·1348 = 21552.
    assert_eq!(s.evaluations(), 21553 - 1);
}

/// The restricted three-body problem of Arenstorf, Hairer, Nørsett & Wanner, Solving ODEs I,
/// 2nd ed., Sec. II.0, eq. (0.1): `(y1, y2, y1', y2')`.
struct Arenstorf;

const ARENSTORF_MU: f64 = 0.012277471;

impl OdeSystem<4> for Arenstorf {
    fn derivative(&self, _t: f64, y: &[f64; 4]) -> [f64; 4] {
        let (mu, mu1) = (ARENSTORF_MU, 1.0 - ARENSTORF_MU);
        let d1 = ((y[0] + mu).powi(2) + y[1] * y[1]).powf(1.5);
        let d2 = ((y[0] - mu1).powi(2) + y[1] * y[1]).powf(1.5);
        [
            y[2],
            y[3],
            y[0] + 2.0 * y[3] - mu1 * (y[0] + mu) / d1 - mu * (y[0] - mu1) / d2,
            y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - mu * y[1] / d2,
        ]
    }
}

/// The Arenstorf orbit is periodic: from the published initial values, after the published
/// period (Hairer, Nørsett & Wanner, Solving ODEs I, 2nd ed., Sec. II.0, eq. (0.2):
/// `y(0) = (0.994, 0, 0, −2.00158510637908252240537862224)`,
/// `T = 17.0652165601579625588917206249`), the state returns to `y(0)`. The book publishes
/// no step counts for DOP853 on this orbit, so none are pinned here; the closing error must
/// shrink with the tolerance (measured: 6.7e-4, 7.3e-6, 7.5e-9 at 1e-7, 1e-9, 1e-11; the
/// bound `1e4 · tol` leaves a margin of 1.4 to 13).
#[test]
#[allow(clippy::excessive_precision)] // the book's digits, as published
fn arenstorf_orbit_closes_after_one_period() {
    let y0 = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
    let period = 17.0652165601579625588917206249;
    for tolerance in [1e-7, 1e-9, 1e-11] {
        let options = Options::with_tolerance(tolerance).unwrap();
        let mut s = Dop853::new(&Arenstorf, 0.0, y0, options).unwrap();
        while s.t() < period {
            s.step(period).unwrap();
        }
        let error = (0..4).map(|i| (s.y()[i] - y0[i]).abs()).fold(0.0, f64::max);
        assert!(
            error < 1e4 * tolerance,
            "tolerance {tolerance:e}: {error:e}"
        );
    }
}

/// `y'' = −ω² y` for one `ω²` per lane.
#[derive(Clone, Copy)]
struct Spring<T> {
    omega2: T,
}

impl<T: Arithmetic> OdeSystem<2, T> for Spring<T> {
    fn derivative(&self, _t: T, y: &[T; 2]) -> [T; 2] {
        [y[1], T::splat(0.0) - self.omega2 * y[0]]
    }
}

impl<const L: usize> LaneSystem<2, L> for Spring<f64> {
    type Lanes<V: LaneVector<L>> = Spring<V>;
    fn splat<V: LaneVector<L>>(&self) -> Spring<V> {
        Spring {
            omega2: V::splat(self.omega2),
        }
    }
    fn put<V: LaneVector<L>>(&self, lanes: &mut Spring<V>, lane: usize) {
        lanes.omega2.set_lane(lane, self.omega2);
    }
}

/// `y₀' = r y₀²`, `y₁' = y₀` for one `r` per lane: from `y₀ = 1` at `t = 0`, `y₀ = 1/(1 − r t)`,
/// which is infinite at `t = 1/r` for `r > 0` and finite for all `t ≥ 0` otherwise.
#[derive(Clone, Copy)]
struct Quadratic<T> {
    rate: T,
}

impl<T: Arithmetic> OdeSystem<2, T> for Quadratic<T> {
    fn derivative(&self, _t: T, y: &[T; 2]) -> [T; 2] {
        [self.rate * y[0] * y[0], y[0]]
    }
}

impl<const L: usize> LaneSystem<2, L> for Quadratic<f64> {
    type Lanes<V: LaneVector<L>> = Quadratic<V>;
    fn splat<V: LaneVector<L>>(&self) -> Quadratic<V> {
        Quadratic {
            rate: V::splat(self.rate),
        }
    }
    fn put<V: LaneVector<L>>(&self, lanes: &mut Quadratic<V>, lane: usize) {
        lanes.rate.set_lane(lane, self.rate);
    }
}

/// How one problem ended, with the events it recorded.
type Outcome = (Result<Solution<2>, OdeError>, Vec<(usize, f64)>);

/// One problem: its system, `y0` at `t = 0` and `t_end`.
type Problem<S> = (S, [f64; 2], f64);

/// A problem of [`in_lockstep`], with its position in the input.
type IndexedProblem<S> = LaneProblem<S, Crossings<2>, (usize, Recorder), 2>;

/// Every problem of `problems` through the scalar [`integrate`], one after another.
fn alone<S: OdeSystem<2>>(
    problems: &[Problem<S>],
    guards: &Crossings<2>,
    options: Options,
) -> Vec<Outcome> {
    problems
        .iter()
        .map(|(system, y0, t_end)| {
            let mut recorder = Recorder::default();
            let solution = integrate(system, guards, 0.0, *y0, *t_end, options, &mut recorder);
            (solution, recorder.hits)
        })
        .collect()
}

/// Every problem of `problems` through `integrator` (which integrates a queue of them and hands
/// each back with its solution), in input order.
fn in_lockstep<S: Clone>(
    problems: &[Problem<S>],
    guards: &Crossings<2>,
    integrator: impl FnOnce(
        &mut dyn Iterator<Item = IndexedProblem<S>>,
        &mut dyn FnMut(IndexedProblem<S>, Result<Solution<2>, OdeError>),
    ),
) -> Vec<Outcome> {
    let mut out: Vec<_> = problems.iter().map(|_| None).collect();
    let mut queue = problems
        .iter()
        .enumerate()
        .map(|(i, (system, y0, t_end))| LaneProblem {
            system: system.clone(),
            guards: Crossings(guards.0),
            observer: (i, Recorder::default()),
            t0: 0.0,
            y0: *y0,
            t_end: *t_end,
        });
    integrator(&mut queue, &mut |problem, solution| {
        let (i, recorder) = problem.observer;
        out[i] = Some((solution, recorder.hits));
    });
    out.into_iter().map(Option::unwrap).collect()
}

/// [`in_lockstep`] through [`integrate_lanes`] with `L` portable lanes.
fn in_portable_lanes<S: LaneSystem<2, L> + Clone, const L: usize>(
    problems: &[Problem<S>],
    guards: &Crossings<2>,
    options: Options,
) -> Vec<Outcome> {
    in_lockstep(problems, guards, |queue, done| {
        integrate_lanes::<_, _, _, Lanes<L>, 2, 2, L>(queue, options, done)
    })
}

/// [`in_lockstep`] through [`integrate_in`] with the lanes of `numbers`.
fn in_lanes_of<S: LaneSystem<2, 4> + Clone>(
    numbers: LaneNumbers,
    problems: &[Problem<S>],
    guards: &Crossings<2>,
    options: Options,
) -> Vec<Outcome> {
    in_lockstep(problems, guards, |queue, done| {
        integrate_in(numbers, queue, options, done)
    })
}

/// `problems` in three portable lanes and in every kind of four lanes the processor has end
/// with the bits of `alone`, their outcomes one at a time.
fn assert_lockstep_ends_as_alone<S>(
    problems: &[Problem<S>],
    guards: &Crossings<2>,
    options: Options,
    alone: &[Outcome],
) where
    S: LaneSystem<2, 3> + LaneSystem<2, 4> + Clone,
{
    assert_eq!(
        bits(&in_portable_lanes::<_, 3>(problems, guards, options)),
        bits(alone)
    );
    for numbers in LaneNumbers::every_available() {
        assert_eq!(
            bits(&in_lanes_of(numbers, problems, guards, options)),
            bits(alone),
            "{numbers:?}"
        );
    }
}

impl<const N: usize> Observer<N> for (usize, Recorder) {
    fn event(&mut self, hit: &EventHit<N>) {
        self.1.event(hit);
    }
}

/// The outcomes bit for bit (`{:?}` of an `f64` is the shortest text that reads back to it).
fn bits(outcomes: &[Outcome]) -> String {
    format!("{outcomes:?}")
}

#[test]
fn problems_in_lockstep_end_with_the_bits_they_end_with_alone() {
    // Springs of different stiffness with a recorded and a terminal crossing, some ending at
    // t_end first, one with t_end before t0 (an error) and one hitting the step limit: more
    // problems than lanes, so lanes are refilled; and fewer, so lanes idle.
    let guards = Crossings::falling_then_rising();
    let mut problems: Vec<Problem<Spring<f64>>> = (0..11)
        .map(|i| {
            let omega2 = 0.3 + 0.7 * i as f64;
            (
                Spring { omega2 },
                [1.0, 0.1 * i as f64],
                [30.0, 2.0, 0.5][i % 3],
            )
        })
        .collect();
    problems.push((Spring { omega2: 1.0 }, [1.0, 0.0], -1.0));
    problems.push((Spring { omega2: -1.0 }, [1.0, 0.0], 1e4));
    let options = Options::with_tolerance(1e-10)
        .unwrap()
        .with_max_steps(400)
        .unwrap();
    let alone = alone(&problems, &guards, options);
    assert!(matches!(alone[11].0, Err(OdeError::InvalidValue { .. })));
    assert!(matches!(alone[12].0, Err(OdeError::StepLimit { .. })));
    assert!(alone
        .iter()
        .any(|(s, _)| s.as_ref().is_ok_and(|s| s.terminal_event.is_none())));
    assert!(alone
        .iter()
        .any(|(s, _)| s.as_ref().is_ok_and(|s| s.terminal_event.is_some())));
    assert_lockstep_ends_as_alone(&problems, &guards, options, &alone);
    assert_lockstep_ends_as_alone(&problems[..2], &guards, options, &alone[..2]);
}

#[test]
fn a_lane_that_blows_up_ends_as_it_does_alone_beside_finite_lanes() {
    // y₀' = r y₀² from y₀ = 1 blows up at t = 1/r for r > 0. Steps accepted whatever their
    // error carry some of these past the pole to an infinite state (a `NonFinite` error);
    // others end with the step size underflowing; r ≤ 0 stays finite. Both kinds of blow-up
    // sit next to finite lanes, with more problems than lanes so that the lanes of problems
    // that failed are refilled.
    let guards = Crossings::falling_then_rising();
    let problems: Vec<Problem<Quadratic<f64>>> = [1.0, 0.0, -1.0, 0.25, 3.0, -0.5, 1.0, 0.0, 0.5]
        .into_iter()
        .map(|rate| (Quadratic { rate }, [1.0, 0.0], 4.0))
        .collect();
    for options in [
        Options {
            max_steps: 100,
            ..accept_everything(0.5)
        },
        Options {
            max_steps: 100,
            ..accept_everything(0.3)
        },
    ] {
        let alone = alone(&problems, &guards, options);
        let ended = |kind: fn(&Result<Solution<2>, OdeError>) -> bool| {
            alone.iter().filter(|(s, _)| kind(s)).count()
        };
        // Which problem ends which way depends on the first step; with either, some blow up
        // to an infinite state, some underflow their step size and some stay finite.
        assert!(
            ended(|s| matches!(s, Err(OdeError::NonFinite { .. }))) >= 1,
            "{alone:?}"
        );
        assert!(
            ended(|s| matches!(s, Err(OdeError::StepSizeUnderflow { .. }))) >= 1,
            "{alone:?}"
        );
        assert!(ended(Result::is_ok) >= 3, "{alone:?}");
        assert_lockstep_ends_as_alone(&problems, &guards, options, &alone);
    }
}
