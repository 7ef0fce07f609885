//! Accuracy of the gravity-averaged map against the exact stance, on a grid of its
//! own: the paper's ranges, offset from the default grid's nodes so that none is shared.
//!
//! The bounds are the claims of `docs/improved-map.md` with sampling margin, not fitted to
//! pass: on the default 25 500-condition grid the map has mean PE_ap 0.105 %, max 2.09 %,
//! mean PE_lov 0.149 % and no failures, against 2.19 %, 14.3 % and 2.35 % for the paper's
//! gravity correction.

use slipmap::experiments::config::{ConfigFile, StudyConfig};
use slipmap::experiments::stats::Moments;

const STUDY: &str = r#"
[grid]
apex_height = { min = 1.15, max = 1.45, count = 4 }
apex_speed = { min = 0.25, max = 7.75, count = 7 }
stiffness = { min = 150.0, max = 950.0, count = 6 }
relative_angle = { min = -0.37, max = 0.37, count = 8 }

[[methods]]
name = "gravity-corrected"
method = "gravity-corrected"

[[methods]]
name = "gravity-averaged"
method = "gravity-averaged"
"#;

struct Errors {
    pe_ap: Vec<f64>,
    pe_lov: Vec<f64>,
    failures: usize,
}

impl Errors {
    fn mean_ap(&self) -> f64 {
        Moments::of(&self.pe_ap).mean.unwrap()
    }
    fn max_ap(&self) -> f64 {
        Moments::of(&self.pe_ap).max.unwrap()
    }
    fn mean_lov(&self) -> f64 {
        Moments::of(&self.pe_lov).mean.unwrap()
    }
}

#[test]
fn more_accurate_than_the_paper_on_an_offset_grid() {
    let study = StudyConfig::from_toml(STUDY).unwrap().study().unwrap();
    let (conditions, _) = study.run(0..study.grid.len(), &|_| {}).unwrap();
    let valid: Vec<_> = conditions.iter().filter(|c| c.is_valid()).collect();
    let errors = |m: usize| {
        let mut e = Errors {
            pe_ap: vec![],
            pe_lov: vec![],
            failures: 0,
        };
        for c in &valid {
            match c.methods[m].and_then(|r| r.pe_ap.zip(r.pe_lov)) {
                Some((ap, lov)) => {
                    e.pe_ap.push(ap);
                    e.pe_lov.push(lov);
                }
                None => e.failures += 1,
            }
        }
        e
    };
    let (paper, averaged) = (errors(0), errors(1));
    eprintln!(
        "{} valid; paper {:.3} {:.3} {:.3}; averaged {:.3} {:.3} {:.3}",
        valid.len(),
        paper.mean_ap(),
        paper.max_ap(),
        paper.mean_lov(),
        averaged.mean_ap(),
        averaged.max_ap(),
        averaged.mean_lov()
    );
    assert!(valid.len() > 300, "{} valid conditions", valid.len());
    assert_eq!(averaged.failures, 0);
    // Measured on this grid: 648 valid; mean PE_ap 0.106 %, max 1.58 %, mean PE_lov 0.148 %
    // (paper: 2.18 %, 12.3 %, 2.35 %). Bounds: the full-grid means with about 40 % margin for
    // the smaller sample, the full-grid maximum (2.09 %) with 19 %; all far below the map's design
    // targets (0.35 %, 4 %, 0.6 %) and the paper.
    assert!(
        averaged.mean_ap() < 0.15,
        "mean PE_ap {}",
        averaged.mean_ap()
    );
    assert!(averaged.max_ap() < 2.5, "max PE_ap {}", averaged.max_ap());
    assert!(
        averaged.mean_lov() < 0.2,
        "mean PE_lov {}",
        averaged.mean_lov()
    );
    assert!(averaged.mean_ap() * 10.0 < paper.mean_ap());
    assert!(averaged.mean_lov() * 10.0 < paper.mean_lov());
    // Better than the paper's map in every relative-angle bin (Figs. 5 and 6).
    for bin in 0..study.grid.relative_angle.count {
        let in_bin = |c: &&&slipmap::experiments::study::Condition| {
            c.index % study.grid.relative_angle.count == bin
        };
        let mean = |m: usize, lov: bool| {
            let v: Vec<f64> = valid
                .iter()
                .filter(in_bin)
                .filter_map(|c| c.methods[m].and_then(|r| if lov { r.pe_lov } else { r.pe_ap }))
                .collect();
            Moments::of(&v).mean.unwrap_or(f64::NAN) // NaN: no value in this bin
        };
        for lov in [false, true] {
            let (p, a) = (mean(0, lov), mean(1, lov));
            assert!(
                a < p || p.is_nan(),
                "bin {bin} (lov: {lov}): {a} vs paper {p}"
            );
        }
    }
}
