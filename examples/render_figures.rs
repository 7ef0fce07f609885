//! Renders the study figures from stand-in methods, for working on the figures while the
//! approximate maps are elsewhere: two loose-tolerance exact stances (small errors) and a
//! mirror map (exact only for symmetric stances).
//!
//! ```sh
//! cargo run --release --example render_figures -- /tmp/slipmap-figures
//! ```

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use slipmap::experiments::example::ExampleCondition;
use slipmap::experiments::figures::render_all;
use slipmap::experiments::grid::Grid;
use slipmap::experiments::stats::{Parameters, Summary};
use slipmap::experiments::study::{NamedMap, Study, Validity};
use slipmap::stance::{ExactStance, StanceMap, StanceResult};
use slipmap::{PolarState, SlipError, SlipParams};

/// Reflects the touchdown state: `θ_lo = −θ_td`, `ṙ_lo = −ṙ_td`, `θ̇_lo = θ̇_td`.
struct Mirror;

impl StanceMap for Mirror {
    fn name(&self) -> &str {
        "mirror"
    }
    fn reference(&self) -> &str {
        "a stand-in, exact only for symmetric stances"
    }
    fn liftoff(&self, _: &SlipParams, td: &PolarState) -> Result<StanceResult, SlipError> {
        let lo = PolarState {
            angle: -td.angle,
            length_rate: -td.length_rate,
            ..*td
        };
        Ok(StanceResult::lifted_off(lo, None, None))
    }
}

fn main() -> Result<(), SlipError> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or("/tmp/slipmap-figures".into()),
    );
    std::fs::create_dir_all(&out).map_err(|e| SlipError::Io {
        path: out.display().to_string(),
        message: e.to_string(),
    })?;
    let named = |key: &str, map: Box<dyn StanceMap>| NamedMap {
        key: key.into(),
        map,
    };
    let study = Study {
        grid: Grid::PAPER,
        mass: 1.0,
        leg_length: 1.0,
        gravity: 9.81,
        validity: Validity::default(),
        truth: Box::new(ExactStance::default()),
        methods: vec![
            named("exact-tol-1e-3", Box::new(ExactStance::new(1e-3)?)),
            named("exact-tol-1e-5", Box::new(ExactStance::new(1e-5)?)),
            named("mirror", Box::new(Mirror)),
        ],
    };
    let clock = Instant::now();
    let (conditions, _) = study.run(0..study.grid.len(), &|_| {})?;
    let parameters = Parameters {
        mass: study.mass,
        leg_length: study.leg_length,
        gravity: study.gravity,
        validity: study.validity,
    };
    let keys: Vec<String> = study.methods.iter().map(|m| m.key.clone()).collect();
    let summary =
        Summary::from_conditions(&study.grid, parameters, &keys, &conditions, BTreeMap::new());
    let example = study.stride_example(&ExampleCondition::default())?;
    println!("study: {:.2} s", clock.elapsed().as_secs_f64());
    let clock = Instant::now();
    let figures = render_all(&summary, example.as_ref(), &out)?;
    println!("figures: {:.3} s", clock.elapsed().as_secs_f64());
    for (stem, caption) in figures {
        println!("{}: {caption}", out.join(stem).display());
    }
    Ok(())
}
