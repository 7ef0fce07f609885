//! The explorer's JSON API: one stride with sampled paths, the neutral angle and a multi-stride
//! run, each for a condition the page sends. Every request is validated (the library's
//! messages come back as `{"error": …}` with a 4xx status), its work is bounded (samples,
//! strides, methods) and it runs on the blocking pool under a time limit and a cap on
//! concurrent computations, so no request can hang the server.
//!
//! | route | body | answer |
//! |---|---|---|
//! | `GET /api/info` | – | the methods and the limits |
//! | `POST /api/stride` | `condition`, `samples` (80) | the stride through the exact map and each method, with `PE_ap`, `PE_lov` |
//! | `POST /api/neutral` | `setup`, `method` (`exact`) | the map's neutral angle, or why there is none |
//! | `POST /api/simulate` | `condition`, `strides` | the strides of each map at that fixed touchdown angle and stiffness |
//! | `POST /api/stable-region` | `setup`, `method`, `stiffness`, `touchdown_angle` (axes), `survival_limit` | per (k, θ_td) at the setup's energy: the periodic gaits, the self-stable one and the strides survived from the setup's apex ([`region`]) |
//! | `POST /api/viability` | `setup`, `method`, `state`, `touchdown_angle` (axes) | per (s, θ_td) at the setup's energy and stiffness: the step's fate and the viability kernel ([`region`]) |
//!
//! A `condition` is `{"setup": {apex_height, apex_speed, stiffness, mass, leg_length,
//! gravity, damping | damping_ratio, energy_input, liftoff}, "touchdown_angle": θ,
//! "angle_from": "vertical" | "neutral", "methods": [names]}` (SI units, rad; the leg's
//! losses and actuation are optional, lossless by default); the exact map is always computed,
//! first. An approximate map that refuses the condition (one that does not model damping, say)
//! answers with its message in `refused` instead of a stride. An axis is `{min, max, count}`
//! (evenly spaced, both ends included).

mod region;

use std::sync::Arc;
use std::time::{Duration, Instant};

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde::{Deserialize, Serialize};
use slipmap::apex_map::{apex_return_map, NextApex};
use slipmap::experiments::example::{stride_paths, Curve, Path};
use slipmap::experiments::study::{NamedMap, Truth};
use slipmap::model::Losses;
use slipmap::neutral::{neutral_angle, Neutral};
use slipmap::simulate::{simulate, Controls};
use slipmap::stance::{ExactStance, MethodSpec, StanceMap};
use slipmap::{ApexState, LiftoffRule, Outcome, SlipError, SlipParams};
use tokio::sync::Semaphore;

/// Largest request body (bytes); larger ones are answered 413.
pub const MAX_BODY_BYTES: usize = 16 * 1024;
/// Most points per stance or flight path of a stride.
const MAX_SAMPLES: usize = 400;
/// Points per stance and flight path when the request does not say.
const DEFAULT_SAMPLES: usize = 80;
/// Most strides of a multi-stride run.
const MAX_STRIDES: usize = 50;
/// Most body positions returned per map of a multi-stride run.
const MAX_TRAJECTORY_POINTS: usize = 3000;
/// Samples of a multi-stride run's body path per estimated stride duration.
const POINTS_PER_STRIDE: f64 = 60.0;

/// What the handlers share: the time limit and the permits for concurrent computations.
pub struct State {
    time_limit: Duration,
    permits: Arc<Semaphore>,
}

impl State {
    /// `concurrent` computations at a time, each answered 503 after `time_limit`.
    pub fn new(time_limit: Duration, concurrent: usize) -> Self {
        State {
            time_limit,
            permits: Arc::new(Semaphore::new(concurrent.max(1))),
        }
    }

    /// Runs `work` on the blocking pool within the time limit (waiting for a permit included).
    /// A computation past the limit is answered 503 and finishes in the background, still
    /// holding its permit, so abandoned work cannot pile up beyond the cap; work that is long
    /// by nature (the grids) checks its [`Deadline`] and stops early.
    async fn compute<T, F>(&self, work: F) -> Result<Json<T>, ApiError>
    where
        T: Serialize + Send + 'static,
        F: FnOnce(Deadline) -> Result<T, ApiError> + Send + 'static,
    {
        let deadline = Deadline {
            started: Instant::now(),
            limit: self.time_limit,
        };
        let permits = Arc::clone(&self.permits);
        let run = async move {
            let permit = permits.acquire_owned().await;
            tokio::task::spawn_blocking(move || {
                let _permit = permit;
                work(deadline)
            })
            .await
        };
        let answer = tokio::time::timeout(self.time_limit, run).await;
        // The timer may fire late on a busy machine: a late answer is refused all the same.
        let answer = answer.ok().filter(|_| !deadline.passed());
        match answer {
            Some(Ok(result)) => result.map(Json),
            Some(Err(join)) => Err(ApiError::new(
                StatusCode::INTERNAL_SERVER_ERROR,
                format!("the computation failed: {join}"),
            )),
            None => Err(deadline.exceeded()),
        }
    }
}

/// When a request's computation must be done: its start and the server's time limit.
#[derive(Debug, Clone, Copy)]
struct Deadline {
    started: Instant,
    limit: Duration,
}

impl Deadline {
    fn passed(&self) -> bool {
        self.started.elapsed() > self.limit
    }

    /// `Err(503)` once the time is up.
    fn check(&self) -> Result<(), ApiError> {
        if self.passed() {
            Err(self.exceeded())
        } else {
            Ok(())
        }
    }

    fn exceeded(&self) -> ApiError {
        ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            format!(
                "the computation took longer than the server's limit of {} s (or the server is \
                 busy); try fewer strides, samples or grid cells",
                self.limit.as_secs_f64()
            ),
        )
    }
}

/// An answer other than 200: `{"error": message}`.
#[derive(Debug)]
pub struct ApiError {
    status: StatusCode,
    message: String,
}

impl ApiError {
    pub fn new(status: StatusCode, message: impl Into<String>) -> Self {
        ApiError {
            status,
            message: message.into(),
        }
    }

    /// A value that breaks a rule of the server's own (a limit), worded like the library's.
    fn invalid(name: &str, value: impl std::fmt::Display, rule: impl std::fmt::Display) -> Self {
        Self::new(
            StatusCode::UNPROCESSABLE_ENTITY,
            format!("invalid {name} = {value}: {rule}"),
        )
    }
}

impl From<SlipError> for ApiError {
    fn from(e: SlipError) -> Self {
        ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, e.to_string())
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (
            self.status,
            Json(serde_json::json!({ "error": self.message })),
        )
            .into_response()
    }
}

pub fn routes() -> Router<Arc<State>> {
    Router::new()
        .route("/api/info", get(info))
        .route("/api/stride", post(|s, b| endpoint(s, b, stride_of)))
        .route("/api/neutral", post(|s, b| endpoint(s, b, neutral_of)))
        .route("/api/simulate", post(|s, b| endpoint(s, b, simulate_of)))
        .route(
            "/api/stable-region",
            post(|s, b| endpoint(s, b, region::stable_region_of)),
        )
        .route(
            "/api/viability",
            post(|s, b| endpoint(s, b, region::viability_of)),
        )
}

/// A computing endpoint: parse the body, then run `work` under the limits.
async fn endpoint<Req, Ans>(
    axum::extract::State(state): axum::extract::State<Arc<State>>,
    body: Result<Bytes, BytesRejection>,
    work: fn(Req, Deadline) -> Result<Ans, ApiError>,
) -> Result<Json<Ans>, ApiError>
where
    Req: for<'de> Deserialize<'de> + Send + 'static,
    Ans: Serialize + Send + 'static,
{
    let req = parse(body)?;
    state.compute(move |deadline| work(req, deadline)).await
}

/// The body and the apex a request starts from, in SI units.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct Setup {
    apex_height: f64,
    apex_speed: f64,
    stiffness: f64,
    mass: f64,
    leg_length: f64,
    gravity: f64,
    /// Leg damping `c` (N·s/m); or `damping_ratio` `ζ`, not both (default none).
    #[serde(default)]
    damping: Option<f64>,
    #[serde(default)]
    damping_ratio: Option<f64>,
    /// Energy the leg adds per stance (J, default 0).
    #[serde(default)]
    energy_input: f64,
    #[serde(default)]
    liftoff: LiftoffRule,
}

impl Setup {
    /// The parameters and the apex, checked, and the map `method` names: the start of the
    /// requests that compute with one map.
    fn check_with_map(
        &self,
        method: &str,
    ) -> Result<(SlipParams, ApexState, Box<dyn StanceMap>), ApiError> {
        let (params, apex) = self.check()?;
        Ok((params, apex, MethodSpec::from_name(method)?.build()?))
    }

    fn check(&self) -> Result<(SlipParams, ApexState), ApiError> {
        let losses = Losses {
            damping: self.damping,
            damping_ratio: self.damping_ratio,
            energy_input: self.energy_input,
            liftoff: self.liftoff,
        };
        let builder = losses.apply(
            SlipParams::builder(self.stiffness)
                .mass(self.mass)
                .leg_length(self.leg_length)
                .gravity(self.gravity),
        )?;
        Ok((
            builder.build()?,
            ApexState::new(self.apex_height, self.apex_speed)?,
        ))
    }
}

/// What `touchdown_angle` is measured from.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum AngleFrom {
    /// From the vertical: `θ_td` itself.
    #[default]
    Vertical,
    /// From the true neutral angle: `θ_rel = θ_td − θ_n`.
    Neutral,
}

/// Parses a request body, refusing oversized, malformed and unknown input with 4xx.
fn parse<T: for<'de> Deserialize<'de>>(body: Result<Bytes, BytesRejection>) -> Result<T, ApiError> {
    let bytes = body.map_err(|rejection| {
        let status = rejection.status();
        if status == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::new(
                status,
                format!("the request is larger than the server's limit of {MAX_BODY_BYTES} bytes"),
            )
        } else {
            ApiError::new(status, rejection.body_text())
        }
    })?;
    serde_json::from_slice(&bytes)
        .map_err(|e| ApiError::new(StatusCode::BAD_REQUEST, format!("malformed request: {e}")))
}

/// The maps named in a request, each once, without `exact` (always drawn).
fn methods(names: &[String]) -> Result<Vec<NamedMap>, ApiError> {
    let mut maps: Vec<NamedMap> = Vec::with_capacity(names.len());
    for name in names {
        if name == "exact" || maps.iter().any(|m| &m.key == name) {
            return Err(ApiError::invalid(
                "methods",
                format!("{name:?}"),
                "each approximate map may be named once (the exact map is always included)",
            ));
        }
        maps.push(NamedMap {
            key: name.clone(),
            map: MethodSpec::from_name(name)?.build()?,
        });
    }
    Ok(maps)
}

/// The true neutral angle, and the absolute touchdown angle the request means.
fn touchdown_angle(
    params: &SlipParams,
    apex: &ApexState,
    angle: f64,
    from: AngleFrom,
) -> Result<(NeutralAnswer, f64), ApiError> {
    let neutral = NeutralAnswer::from(neutral_angle(&ExactStance::default(), params, apex)?);
    let absolute = match (from, neutral.angle) {
        (AngleFrom::Vertical, _) => angle,
        (AngleFrom::Neutral, Some(n)) => n + angle,
        (AngleFrom::Neutral, None) => {
            return Err(ApiError::new(
                StatusCode::UNPROCESSABLE_ENTITY,
                format!(
                    "no true neutral angle for this apex and body ({}); give the touchdown \
                     angle from the vertical instead",
                    neutral.reason.unwrap_or_default()
                ),
            ))
        }
    };
    Ok((neutral, absolute))
}

/// A map's outcome in words, for the page.
fn outcome_words(outcome: Outcome) -> &'static str {
    match outcome {
        Outcome::Ok => "lifts off rising and reaches a next apex",
        Outcome::Reverses => "bounces backwards: the next apex runs backwards, where a run ends",
        Outcome::DescendingLiftoff => "lifts off moving down: no next apex",
        Outcome::Falls => "falls: the body reaches the ground or the leg never extends again",
        Outcome::NoStance => "no stance: the leg is not compressing at touchdown",
        Outcome::NoSolution => "no solution: the map has no real answer here",
    }
}

#[derive(Serialize)]
struct Info {
    methods: Vec<&'static str>,
    max_samples: usize,
    default_samples: usize,
    max_strides: usize,
    max_body_bytes: usize,
    time_limit_s: f64,
    max_axis_count: usize,
    max_stable_region_cells: usize,
    max_viability_cells: usize,
    max_survival_limit: usize,
}

async fn info(axum::extract::State(state): axum::extract::State<Arc<State>>) -> Json<Info> {
    Json(Info {
        methods: MethodSpec::NAMES
            .into_iter()
            .filter(|&n| n != "exact")
            .collect(),
        max_samples: MAX_SAMPLES,
        default_samples: DEFAULT_SAMPLES,
        max_strides: MAX_STRIDES,
        max_body_bytes: MAX_BODY_BYTES,
        time_limit_s: state.time_limit.as_secs_f64(),
        max_axis_count: region::MAX_AXIS_COUNT,
        max_stable_region_cells: region::MAX_STABLE_REGION_CELLS,
        max_viability_cells: region::MAX_VIABILITY_CELLS,
        max_survival_limit: region::MAX_SURVIVAL_LIMIT,
    })
}

#[derive(Serialize)]
struct NeutralAnswer {
    /// `θ_n` (rad), when it exists.
    angle: Option<f64>,
    /// Why there is none.
    reason: Option<String>,
}

impl From<Neutral> for NeutralAnswer {
    fn from(n: Neutral) -> Self {
        match n {
            Neutral::Angle(a) => NeutralAnswer {
                angle: Some(a),
                reason: None,
            },
            Neutral::None(reason) => NeutralAnswer {
                angle: None,
                reason: Some(reason),
            },
        }
    }
}

/// What the stride and the run share: the body, the apex, the touchdown angle and the maps.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Condition {
    setup: Setup,
    touchdown_angle: f64,
    #[serde(default)]
    angle_from: AngleFrom,
    #[serde(default)]
    methods: Vec<String>,
}

/// A [`Condition`] checked: the parameters, the apex, the maps, the true neutral angle and the
/// absolute touchdown angle.
struct Checked {
    params: SlipParams,
    apex: ApexState,
    maps: Vec<NamedMap>,
    neutral: NeutralAnswer,
    touchdown_angle: f64,
}

impl Condition {
    fn check(&self) -> Result<Checked, ApiError> {
        let (params, apex) = self.setup.check()?;
        let maps = methods(&self.methods)?;
        let (neutral, touchdown_angle) =
            touchdown_angle(&params, &apex, self.touchdown_angle, self.angle_from)?;
        Ok(Checked {
            params,
            apex,
            maps,
            neutral,
            touchdown_angle,
        })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StrideRequest {
    condition: Condition,
    #[serde(default)]
    samples: Option<usize>,
}

/// One map's stride, positions in the world frame with the apex at `x = 0`; or, for a map that
/// refuses the condition, its message in `refused` and nothing else.
#[derive(Serialize)]
struct MapStride {
    key: String,
    refused: Option<String>,
    outcome: Option<Outcome>,
    outcome_words: Option<&'static str>,
    stance: Path,
    liftoff: Option<(f64, f64)>,
    flight: Path,
    next_apex: Option<NextApex>,
    liftoff_velocity: Option<(f64, f64)>,
    stance_time: Option<f64>,
    max_compression: Option<f64>,
    /// `(PE_ap, PE_lov)` (%) against the exact map; `None` for the exact map itself.
    pe_ap: Option<f64>,
    pe_lov: Option<f64>,
}

impl MapStride {
    fn new(c: Curve, truth: Option<&Truth>) -> Self {
        let (pe_ap, pe_lov) = truth.map_or((None, None), |t| t.errors(&c.step));
        MapStride {
            outcome_words: Some(outcome_words(c.outcome)),
            key: c.key,
            refused: None,
            outcome: Some(c.outcome),
            stance: c.stance,
            liftoff: c.liftoff,
            flight: c.flight,
            next_apex: c.step.next_apex,
            liftoff_velocity: c.step.liftoff_velocity,
            stance_time: c.step.stance.stance_time(),
            max_compression: c.step.stance.max_compression(),
            pe_ap,
            pe_lov,
        }
    }

    fn refused(key: &str, message: String) -> Self {
        MapStride {
            key: key.to_string(),
            refused: Some(message),
            outcome: None,
            outcome_words: None,
            stance: Vec::new(),
            liftoff: None,
            flight: Vec::new(),
            next_apex: None,
            liftoff_velocity: None,
            stance_time: None,
            max_compression: None,
            pe_ap: None,
            pe_lov: None,
        }
    }
}

/// The library's message when `map` refuses the condition (a map that does not model the
/// leg's losses, say), from one step of it.
fn refusal(
    map: &dyn StanceMap,
    params: &SlipParams,
    apex: &ApexState,
    angle: f64,
) -> Option<String> {
    apex_return_map(map, params, apex, angle)
        .err()
        .map(|e| e.to_string())
}

#[derive(Serialize)]
struct StrideAnswer {
    neutral: NeutralAnswer,
    /// `θ_td` (rad, from the vertical).
    touchdown_angle: f64,
    /// `θ_td − θ_n` (rad), when the neutral angle exists.
    relative_angle: Option<f64>,
    leg_length: f64,
    toe_x: f64,
    approach: Path,
    touchdown: (f64, f64),
    /// The exact map first, then the requested methods in their order.
    maps: Vec<MapStride>,
}

fn stride_of(req: StrideRequest, _: Deadline) -> Result<StrideAnswer, ApiError> {
    let samples = req.samples.unwrap_or(DEFAULT_SAMPLES);
    if samples > MAX_SAMPLES {
        return Err(ApiError::invalid(
            "samples",
            samples,
            format!("must be at most {MAX_SAMPLES} (the server's limit)"),
        ));
    }
    let Checked {
        params,
        apex,
        maps,
        neutral,
        touchdown_angle: angle,
    } = req.condition.check()?;
    let refusals: Vec<Option<String>> = maps
        .iter()
        .map(|m| refusal(&*m.map, &params, &apex, angle))
        .collect();
    let named: Vec<(&str, &dyn StanceMap)> = maps
        .iter()
        .zip(&refusals)
        .filter(|(_, r)| r.is_none())
        .map(|(m, _)| (m.key.as_str(), &*m.map))
        .collect();
    let s = stride_paths(
        &ExactStance::default(),
        &named,
        &params,
        &apex,
        angle,
        samples,
    )?;
    let truth = Truth::of(&s.truth.step);
    let mut answers = vec![MapStride::new(s.truth, None)];
    let mut curves = s.methods.into_iter();
    for (m, refused) in maps.iter().zip(refusals) {
        answers.push(match refused {
            Some(message) => MapStride::refused(&m.key, message),
            None => MapStride::new(
                curves.next().expect("a curve per map that does not refuse"),
                Some(&truth),
            ),
        });
    }
    Ok(StrideAnswer {
        relative_angle: neutral.angle.map(|n| angle - n),
        neutral,
        touchdown_angle: angle,
        leg_length: s.leg_length,
        toe_x: s.toe_x,
        approach: s.approach,
        touchdown: s.touchdown,
        maps: answers,
    })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NeutralRequest {
    setup: Setup,
    #[serde(default = "exact_name")]
    method: String,
}

fn exact_name() -> String {
    "exact".to_string()
}

fn neutral_of(req: NeutralRequest, _: Deadline) -> Result<NeutralAnswer, ApiError> {
    let (params, apex, map) = req.setup.check_with_map(&req.method)?;
    Ok(neutral_angle(&*map, &params, &apex)?.into())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SimulateRequest {
    condition: Condition,
    strides: usize,
}

/// One map's run: the apex before each stride and after the last one reached; or, for a map
/// that refuses the condition, its message in `refused` and no strides.
#[derive(Serialize)]
struct Run {
    key: String,
    refused: Option<String>,
    /// `(x, y_a, ẋ_a)` of each apex reached, the starting one first (the last may have
    /// `ẋ_a < 0`: the body bounced back, and the run ends there).
    apexes: Vec<(f64, f64, f64)>,
    /// Outcome of the last stride run.
    outcome: Option<Outcome>,
    outcome_words: Option<&'static str>,
    /// Body positions `(x, y)` along the run (flight and stance).
    path: Path,
}

#[derive(Serialize)]
struct SimulateAnswer {
    touchdown_angle: f64,
    strides: usize,
    /// The exact map first, then the requested methods in their order.
    runs: Vec<Run>,
}

fn run_of(
    key: &str,
    map: &dyn StanceMap,
    params: &SlipParams,
    apex: &ApexState,
    controls: &[Controls],
) -> Result<Run, ApiError> {
    // The body path's sampling step from a generous stride duration: two falls from the
    // highest apex the energy allows and a half spring period.
    let g = params.gravity();
    let top = apex.height() + apex.speed() * apex.speed() / (2.0 * g);
    let stride_time = 2.0 * (2.0 * top / g).sqrt()
        + std::f64::consts::PI * (params.mass() / params.stiffness()).sqrt();
    let sim = simulate(
        map,
        params,
        apex,
        controls,
        Some(stride_time / POINTS_PER_STRIDE),
    )?;
    // The strides' apexes and the last one's next apex, also when it runs backwards.
    let apexes = sim
        .strides
        .iter()
        .map(|s| s.start)
        .chain(sim.final_apex)
        .map(|a| (a.x, a.height, a.speed))
        .collect();
    let keep = sim.trajectory.len().div_ceil(MAX_TRAJECTORY_POINTS).max(1);
    let path = sim
        .trajectory
        .iter()
        .step_by(keep)
        .map(|p| (p.body.x, p.body.y))
        .collect();
    Ok(Run {
        key: key.to_string(),
        refused: None,
        apexes,
        outcome: Some(sim.outcome()),
        outcome_words: Some(outcome_words(sim.outcome())),
        path,
    })
}

fn simulate_of(req: SimulateRequest, _: Deadline) -> Result<SimulateAnswer, ApiError> {
    if !(1..=MAX_STRIDES).contains(&req.strides) {
        return Err(ApiError::invalid(
            "strides",
            req.strides,
            format!("must be from 1 to {MAX_STRIDES} (the server's limit)"),
        ));
    }
    let Checked {
        params,
        apex,
        maps,
        touchdown_angle: angle,
        ..
    } = req.condition.check()?;
    let controls = vec![
        Controls {
            touchdown_angle: angle,
            stiffness: None,
            energy_input: None,
        };
        req.strides
    ];
    let exact = ExactStance::default();
    let mut runs = vec![run_of("exact", &exact, &params, &apex, &controls)?];
    for m in &maps {
        runs.push(match refusal(&*m.map, &params, &apex, angle) {
            Some(message) => Run {
                key: m.key.clone(),
                refused: Some(message),
                apexes: Vec::new(),
                outcome: None,
                outcome_words: None,
                path: Vec::new(),
            },
            None => run_of(&m.key, &*m.map, &params, &apex, &controls)?,
        });
    }
    Ok(SimulateAnswer {
        touchdown_angle: angle,
        strides: req.strides,
        runs,
    })
}
