//! The grids of the page's stable-region and viability picture, at the energy of the page's
//! apex: Seyfarth's stable region over leg stiffness and touchdown angle
//! ([`slipmap::analysis::stability`]) and Heim & Spröwitz's viability over normalised apex
//! height and touchdown angle ([`slipmap::analysis::viability`]). Both are bounded (cells per
//! axis and in all) and stop at the request's deadline; a clicked cell is a condition the page
//! can load.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use slipmap::analysis::{
    angle_of_attack_deg, kernel, touchdown_angle, EnergyLevel, Failure, FailureRule,
    FixedPointOptions, StabilityGrid, ViabilityGrid,
};
use slipmap::experiments::grid::Axis;

use super::{exact_name, ApiError, Deadline, Setup};

/// Most values on one axis of a grid.
pub const MAX_AXIS_COUNT: usize = 200;
/// Most cells of a stable-region grid (each a fixed-point search and a survival count).
pub const MAX_STABLE_REGION_CELLS: usize = 2_500;
/// Most cells of a viability grid (each one step).
pub const MAX_VIABILITY_CELLS: usize = 40_000;
/// Most strides counted by the survival criterion.
pub const MAX_SURVIVAL_LIMIT: usize = 100;
/// Strides counted when the request does not say (Seyfarth et al. 2002 counted 24).
const DEFAULT_SURVIVAL_LIMIT: usize = 24;

/// Checks an axis of a request, and that it holds at most [`MAX_AXIS_COUNT`] values.
fn values(name: &'static str, axis: &Axis) -> Result<Vec<f64>, ApiError> {
    axis.check(name)?;
    if axis.count > MAX_AXIS_COUNT {
        return Err(ApiError::invalid(
            name,
            format!("{} values", axis.count),
            format!("an axis holds at most {MAX_AXIS_COUNT} values (the server's limit)"),
        ));
    }
    Ok(axis.values())
}

/// Checks that `rows × columns` cells are within `max`.
fn cells(rows: usize, columns: usize, max: usize) -> Result<(), ApiError> {
    if rows * columns > max {
        return Err(ApiError::invalid(
            "grid",
            format!("{rows} × {columns} cells"),
            format!("must hold at most {max} cells (the server's limit)"),
        ));
    }
    Ok(())
}

/// Computes `cell(i)` for `i` in `0..count` in parallel, giving up at the deadline.
fn par_cells<T: Send>(
    count: usize,
    deadline: Deadline,
    cell: impl Fn(usize) -> Result<T, ApiError> + Sync,
) -> Result<Vec<T>, ApiError> {
    (0..count)
        .into_par_iter()
        .map(|i| {
            deadline.check()?;
            cell(i)
        })
        .collect()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StableRegionRequest {
    setup: Setup,
    #[serde(default = "exact_name")]
    method: String,
    /// Leg stiffness `k` (N/m).
    stiffness: Axis,
    /// Touchdown angle `θ_td` (rad from the vertical).
    touchdown_angle: Axis,
    #[serde(default = "default_survival_limit")]
    survival_limit: usize,
}

fn default_survival_limit() -> usize {
    DEFAULT_SURVIVAL_LIMIT
}

/// The self-stable gait of a cell.
#[derive(Serialize)]
struct StableGait {
    apex_height: f64,
    apex_speed: f64,
    /// `λ = dy'/dy`, `|λ| < 1`.
    multiplier: f64,
}

#[derive(Serialize)]
struct RegionCell {
    /// Periodic gaits found at this `(k, θ_td)`.
    gaits: usize,
    /// The lowest self-stable one.
    stable: Option<StableGait>,
    /// Strides survived from the setup's apex, at most the survival limit.
    survived_strides: usize,
}

#[derive(Serialize)]
pub(super) struct StableRegionAnswer {
    method: String,
    /// `E = m g y_a + m ẋ_a² / 2` of the setup's apex (J).
    energy: f64,
    survival_limit: usize,
    /// The rows: leg stiffness (N/m).
    stiffness: Vec<f64>,
    /// The columns: the touchdown angle each cell was computed at (rad from the vertical).
    touchdown_angle: Vec<f64>,
    /// The same columns as angles of attack `α0 = 90° − θ_td` (degrees from the horizontal).
    angle_of_attack_deg: Vec<f64>,
    /// `cells[row][column]`.
    cells: Vec<Vec<RegionCell>>,
    /// Cells holding a self-stable gait.
    stable_cells: usize,
}

pub(super) fn stable_region_of(
    req: StableRegionRequest,
    deadline: Deadline,
) -> Result<StableRegionAnswer, ApiError> {
    let (params, start, map) = req.setup.check_with_map(&req.method)?;
    let stiffness = values("stiffness", &req.stiffness)?;
    let angles = values("touchdown_angle", &req.touchdown_angle)?;
    cells(stiffness.len(), angles.len(), MAX_STABLE_REGION_CELLS)?;
    if !(1..=MAX_SURVIVAL_LIMIT).contains(&req.survival_limit) {
        return Err(ApiError::invalid(
            "survival_limit",
            req.survival_limit,
            format!("must be from 1 to {MAX_SURVIVAL_LIMIT} strides (the server's limit)"),
        ));
    }
    for &angle in &angles {
        slipmap::flight::check_touchdown_angle(angle)?;
    }
    for &k in &stiffness {
        params.with_stiffness(k)?;
    }
    // The library's grid is in angles of attack (Seyfarth's axis); each cell reports the
    // touchdown angle it used, which the page loads on a click.
    let grid = StabilityGrid {
        params,
        start,
        angle_of_attack_deg: angles.iter().map(|&a| angle_of_attack_deg(a)).collect(),
        stiffness,
        options: FixedPointOptions::default(),
        survival_limit: req.survival_limit,
        rule: FailureRule::default(),
    };
    let all = par_cells(grid.len(), deadline, |i| Ok(grid.cell(&*map, i)?))?;
    let touchdown_angle = grid
        .angle_of_attack_deg
        .iter()
        .map(|&a| touchdown_angle(a))
        .collect();
    let columns = grid.angle_of_attack_deg.len();
    let mut stable_cells = 0;
    let mut rows: Vec<Vec<RegionCell>> = Vec::with_capacity(grid.stiffness.len());
    for chunk in all.chunks(columns) {
        rows.push(
            chunk
                .iter()
                .map(|c| {
                    let stable = c.stable().and_then(|g| {
                        Some(StableGait {
                            apex_height: g.apex.height(),
                            apex_speed: g.apex.speed(),
                            multiplier: g.multiplier?.value,
                        })
                    });
                    stable_cells += usize::from(stable.is_some());
                    RegionCell {
                        gaits: c.fixed_points.len(),
                        stable,
                        survived_strides: c.survived_strides,
                    }
                })
                .collect(),
        );
    }
    Ok(StableRegionAnswer {
        method: req.method,
        energy: EnergyLevel::of_apex(params, &start)?.energy(),
        survival_limit: req.survival_limit,
        stiffness: grid.stiffness,
        touchdown_angle,
        angle_of_attack_deg: grid.angle_of_attack_deg,
        cells: rows,
        stable_cells,
    })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ViabilityRequest {
    setup: Setup,
    #[serde(default = "exact_name")]
    method: String,
    /// Normalised apex height `s = m g y_a / E`, in `(0, 1]`.
    state: Axis,
    /// Touchdown angle `θ_td` (rad from the vertical).
    touchdown_angle: Axis,
}

/// One (state, action) pair.
#[derive(Serialize)]
struct ViabilityCell {
    /// The pair keeps the runner in the viability kernel.
    viable: bool,
    /// Why the step fails, when it does (`None`: it reaches a next apex, viable or not).
    failure: Option<Failure>,
}

#[derive(Serialize)]
pub(super) struct ViabilityAnswer {
    method: String,
    /// `E` of the setup's apex (J).
    energy: f64,
    /// The rows: normalised apex heights `s`.
    state: Vec<f64>,
    /// The apex of each row on the energy level: its height (m) and speed (m/s).
    apex_height: Vec<f64>,
    apex_speed: Vec<f64>,
    /// The columns: touchdown angles (rad from the vertical).
    touchdown_angle: Vec<f64>,
    /// `cells[row][column]`.
    cells: Vec<Vec<ViabilityCell>>,
    /// Per row: some action keeps the runner viable (the viability kernel).
    viable_states: Vec<bool>,
    /// Per row: the fraction of actions that are viable.
    measure: Vec<f64>,
}

pub(super) fn viability_of(
    req: ViabilityRequest,
    deadline: Deadline,
) -> Result<ViabilityAnswer, ApiError> {
    let (params, apex, map) = req.setup.check_with_map(&req.method)?;
    let states = values("state", &req.state)?;
    let actions = values("touchdown_angle", &req.touchdown_angle)?;
    cells(states.len(), actions.len(), MAX_VIABILITY_CELLS)?;
    let level = EnergyLevel::of_apex(params, &apex)?;
    let grid = ViabilityGrid {
        level,
        states,
        actions,
        rule: FailureRule::default(),
    };
    grid.check()?;
    let rows = par_cells(grid.states.len(), deadline, |i| Ok(grid.row(&*map, i)?))?;
    let k = kernel(&grid.states, &rows);
    let starts = grid
        .states
        .iter()
        .map(|&s| level.apex(s * level.max_height()))
        .collect::<Result<Vec<_>, _>>()?;
    let cells = rows
        .iter()
        .zip(&k.viable)
        .map(|(row, viable)| {
            row.iter()
                .zip(viable)
                .map(|(t, &viable)| ViabilityCell {
                    viable,
                    failure: t.failure,
                })
                .collect()
        })
        .collect();
    Ok(ViabilityAnswer {
        method: req.method,
        energy: level.energy(),
        apex_height: starts.iter().map(|a| a.height()).collect(),
        apex_speed: starts.iter().map(|a| a.speed()).collect(),
        state: grid.states,
        touchdown_angle: grid.actions,
        cells,
        viable_states: k.viable_states,
        measure: k.measure,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    #[test]
    fn cells_stop_at_the_deadline() {
        let past = Deadline {
            started: Instant::now() - Duration::from_secs(2),
            limit: Duration::from_secs(1),
        };
        let e = par_cells(1000, past, |_| -> Result<(), ApiError> {
            panic!("no cell is computed after the deadline")
        })
        .unwrap_err();
        assert_eq!(e.status, axum::http::StatusCode::SERVICE_UNAVAILABLE);
        let future = Deadline {
            started: Instant::now(),
            limit: Duration::from_secs(3600),
        };
        assert_eq!(par_cells(4, future, Ok).unwrap(), vec![0, 1, 2, 3]);
    }
}
