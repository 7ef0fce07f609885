//! The explorer's HTTP API (`slipmap serve`), spoken to over loopback: status codes, the
//! library's validation messages, the server's limits, and answers equal to the library's.

use std::process::Command;

use serde_json::{json, Value};
use slipmap::analysis::{
    angle_of_attack_deg, kernel, touchdown_angle, EnergyLevel, FailureRule, FixedPointOptions,
    StabilityGrid, ViabilityGrid,
};
use slipmap::apex_map::{apex_return_map, percentage_error};
use slipmap::experiments::grid::Axis;
use slipmap::neutral::neutral_angle;
use slipmap::simulate::{simulate, Controls};
use slipmap::stance::{ExactStance, Geyer};
use slipmap::{ApexState, LiftoffRule, SlipParams};

use crate::http_client;

use http_client::Server;

fn start(extra: &[&str]) -> Server {
    Server::start(env!("CARGO_BIN_EXE_slipmap"), extra)
}

fn post(server: &Server, path: &str, body: &Value) -> (u16, Value) {
    let (status, text) = server.request("POST", path, body.to_string().as_bytes());
    let value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
    (status, value)
}

fn setup() -> Value {
    json!({"apex_height": 1.2, "apex_speed": 3.0, "stiffness": 500.0,
           "mass": 1.0, "leg_length": 1.0, "gravity": 9.81})
}

fn error_of(answer: &Value) -> &str {
    answer["error"]
        .as_str()
        .unwrap_or_else(|| panic!("{answer}"))
}

#[test]
fn the_page_is_served_from_the_binary_and_nothing_else_is() {
    let server = start(&[]);
    let (status, page) = server.request("GET", "/", b"");
    assert_eq!(status, 200);
    assert!(page.contains("slipmap explorer") && page.contains("/app.js"));
    assert_eq!(server.request("GET", "/app.js", b"").0, 200);
    assert_eq!(server.request("GET", "/style.css", b"").0, 200);
    for path in [
        "/Cargo.toml",
        "/../Cargo.toml",
        "/src/main.rs",
        "/%2e%2e/Cargo.toml",
    ] {
        let (status, body) = server.request("GET", path, b"");
        assert_eq!(status, 404, "{path}: {body}");
    }
    let (status, info) = server.request("GET", "/api/info", b"");
    assert_eq!(status, 200);
    let info: Value = serde_json::from_str(&info).unwrap();
    assert!(info["methods"]
        .as_array()
        .unwrap()
        .contains(&json!("gravity-averaged")));
}

#[test]
fn a_stride_equals_the_library_step_and_its_errors() {
    let server = start(&[]);
    let angle = 0.25;
    let (status, answer) = post(
        &server,
        "/api/stride",
        &json!({"condition": {"setup": setup(), "touchdown_angle": angle,
                "angle_from": "vertical", "methods": ["geyer"]}, "samples": 50}),
    );
    assert_eq!(status, 200, "{answer}");
    let params = SlipParams::paper(500.0).unwrap();
    let apex = ApexState::new(1.2, 3.0).unwrap();
    let truth = apex_return_map(&ExactStance::default(), &params, &apex, angle).unwrap();
    let geyer = apex_return_map(&Geyer::new(), &params, &apex, angle).unwrap();
    let maps = answer["maps"].as_array().unwrap();
    assert_eq!(maps.len(), 2);
    for (map, step) in maps.iter().zip([&truth, &geyer]) {
        let next = step.next_apex.unwrap();
        assert_eq!(map["outcome"], "ok");
        assert_eq!(map["next_apex"]["x"].as_f64(), Some(next.x));
        assert_eq!(map["next_apex"]["height"].as_f64(), Some(next.height));
        assert_eq!(map["next_apex"]["speed"].as_f64(), Some(next.speed));
        // The stance path runs from the touchdown to the liftoff the step reports.
        let stance = map["stance"].as_array().unwrap();
        assert!((50..=51).contains(&stance.len()), "{}", stance.len());
        let point = |p: &Value| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        let (first, last) = (point(&stance[0]), point(stance.last().unwrap()));
        let td = point(&answer["touchdown"]);
        assert!((first.0 - td.0).abs() < 1e-12 && (first.1 - td.1).abs() < 1e-12);
        let lo = point(&map["liftoff"]);
        assert!((last.0 - lo.0).abs() < 1e-9 && (last.1 - lo.1).abs() < 1e-9);
    }
    let (t, g) = (truth.next_apex.unwrap(), geyer.next_apex.unwrap());
    let pe_ap = percentage_error((t.x, t.height), (g.x, g.height));
    let pe_lov = percentage_error(
        truth.liftoff_velocity.unwrap(),
        geyer.liftoff_velocity.unwrap(),
    );
    assert_eq!(maps[1]["pe_ap"].as_f64(), Some(pe_ap));
    assert_eq!(maps[1]["pe_lov"].as_f64(), Some(pe_lov));
    assert!(maps[0]["pe_ap"].is_null());
    // The leg at touchdown: the body one leg length from the toe.
    let (toe, td) = (
        answer["toe_x"].as_f64().unwrap(),
        &answer["touchdown"].as_array().unwrap(),
    );
    let length = (td[0].as_f64().unwrap() - toe).hypot(td[1].as_f64().unwrap());
    assert!((length - 1.0).abs() < 1e-12, "{length}");
}

#[test]
fn angles_from_the_neutral_add_the_library_neutral_angle() {
    let server = start(&[]);
    let params = SlipParams::paper(500.0).unwrap();
    let apex = ApexState::new(1.2, 3.0).unwrap();
    let neutral = neutral_angle(&ExactStance::default(), &params, &apex)
        .unwrap()
        .angle()
        .unwrap();
    let (status, answer) = post(&server, "/api/neutral", &json!({"setup": setup()}));
    assert_eq!(status, 200, "{answer}");
    assert_eq!(answer["angle"].as_f64(), Some(neutral));
    let (status, answer) = post(
        &server,
        "/api/stride",
        &json!({"condition": {"setup": setup(), "touchdown_angle": 0.1, "angle_from": "neutral"}}),
    );
    assert_eq!(status, 200, "{answer}");
    assert_eq!(answer["touchdown_angle"].as_f64(), Some(neutral + 0.1));
    assert_eq!(answer["neutral"]["angle"].as_f64(), Some(neutral));
}

#[test]
fn a_run_equals_the_library_simulation() {
    let server = start(&[]);
    let (status, answer) = post(
        &server,
        "/api/simulate",
        &json!({"condition": {"setup": setup(), "touchdown_angle": 0.3, "methods": ["schwind"]},
                "strides": 6}),
    );
    assert_eq!(status, 200, "{answer}");
    let params = SlipParams::paper(500.0).unwrap();
    let apex = ApexState::new(1.2, 3.0).unwrap();
    let controls = [Controls {
        touchdown_angle: 0.3,
        stiffness: None,
        energy_input: None,
    }; 6];
    let sim = simulate(&ExactStance::default(), &params, &apex, &controls, None).unwrap();
    let exact = &answer["runs"][0];
    assert_eq!(exact["key"], "exact");
    // Each stride's starting apex, then the last stride's next apex when it has one.
    let apexes = exact["apexes"].as_array().unwrap();
    assert_eq!(
        apexes.len(),
        sim.strides.len() + usize::from(sim.final_apex.is_some())
    );
    assert!(apexes.len() > 2, "{apexes:?}");
    for (a, s) in apexes.iter().zip(&sim.strides) {
        assert_eq!(a[0].as_f64(), Some(s.start.x));
        assert_eq!(a[1].as_f64(), Some(s.start.height));
        assert_eq!(a[2].as_f64(), Some(s.start.speed));
    }
    if let Some(end) = sim.final_apex {
        let a = apexes.last().unwrap();
        assert_eq!(a[0].as_f64(), Some(end.x));
        assert_eq!(a[1].as_f64(), Some(end.height));
        assert_eq!(a[2].as_f64(), Some(end.speed));
    }
    assert_eq!(exact["outcome"], sim.outcome().as_str());
    assert_eq!(answer["runs"][1]["key"], "schwind");
    assert!(exact["path"].as_array().unwrap().len() > 6 * 20);
}

#[test]
fn bad_requests_get_4xx_with_the_message_and_the_server_keeps_serving() {
    let server = start(&[]);
    // A stride request with `extra` fields in its condition (or, for `samples`, beside it).
    let stride = |setup: Value, extra: Value| {
        let mut condition = json!({"setup": setup, "touchdown_angle": 0.2});
        let mut body = json!({});
        for (key, value) in extra.as_object().unwrap() {
            let into = if key == "samples" {
                &mut body
            } else {
                &mut condition
            };
            into[key] = value.clone();
        }
        body["condition"] = condition;
        post(&server, "/api/stride", &body)
    };
    let mut negative_mass = setup();
    negative_mass["mass"] = json!(-1.0);
    let (status, answer) = stride(negative_mass, json!({}));
    assert_eq!(status, 422);
    assert!(error_of(&answer).contains("mass = -1"), "{answer}");
    let (status, answer) = stride(setup(), json!({"touchdown_angle": 2.0}));
    assert_eq!(status, 422);
    assert!(
        error_of(&answer).contains("touchdown_angle = 2"),
        "{answer}"
    );
    let (status, answer) = stride(setup(), json!({"methods": ["rk4"]}));
    assert_eq!(status, 422);
    assert!(error_of(&answer).contains("\"rk4\""), "{answer}");
    let (status, answer) = stride(setup(), json!({"methods": ["geyer", "geyer"]}));
    assert_eq!(status, 422);
    assert!(error_of(&answer).contains("once"), "{answer}");
    let (status, answer) = stride(setup(), json!({"samples": 100000}));
    assert_eq!(status, 422);
    assert!(error_of(&answer).contains("samples = 100000"), "{answer}");
    let (status, answer) = stride(setup(), json!({"samples": 1}));
    assert_eq!(status, 422);
    assert!(error_of(&answer).contains("samples = 1"), "{answer}");
    let (status, answer) = stride(setup(), json!({"angle_from": "horizon"}));
    assert_eq!(status, 400);
    assert!(error_of(&answer).contains("horizon"), "{answer}");
    let (status, answer) = stride(setup(), json!({"stifness": 3}));
    assert_eq!(status, 400);
    assert!(error_of(&answer).contains("stifness"), "{answer}");
    for strides in [0, 51] {
        let (status, answer) = post(
            &server,
            "/api/simulate",
            &json!({"condition": {"setup": setup(), "touchdown_angle": 0.2}, "strides": strides}),
        );
        assert_eq!(status, 422);
        assert!(
            error_of(&answer).contains(&format!("strides = {strides}")),
            "{answer}"
        );
    }
    let (status, text) = server.request("POST", "/api/stride", b"{\"setup\": ");
    assert_eq!(status, 400, "{text}");
    assert!(text.contains("malformed request"), "{text}");
    let huge = format!("{{\"pad\": \"{}\"}}", "x".repeat(64 * 1024));
    let (status, text) = server.request("POST", "/api/stride", huge.as_bytes());
    assert_eq!(status, 413, "{text}");
    assert!(text.contains("16384 bytes"), "{text}");
    assert_eq!(server.request("GET", "/api/stride", b"").0, 405);
    let (status, answer) = stride(setup(), json!({}));
    assert_eq!(status, 200, "{answer}");
}

#[test]
fn a_computation_past_the_time_limit_is_answered_503() {
    let server = start(&["--time-limit", "1e-6"]);
    let (status, answer) = post(
        &server,
        "/api/simulate",
        &json!({"condition": {"setup": setup(), "touchdown_angle": 0.0, "angle_from": "neutral",
                "methods": ["geyer", "gravity-corrected", "schwind", "gravity-averaged"]},
                "strides": 50}),
    );
    assert_eq!(status, 503, "{answer}");
    assert!(
        error_of(&answer).contains("limit of 0.000001 s"),
        "{answer}"
    );
    assert_eq!(server.request("GET", "/api/info", b"").0, 200);
}

#[test]
fn the_time_limit_is_checked() {
    let output = Command::new(env!("CARGO_BIN_EXE_slipmap"))
        .args(["serve", "--port", "0", "--time-limit", "0"])
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("--time-limit"), "{stderr}");
}

/// Seyfarth et al.'s runner (80 kg, 20 kN/m, 1 m) at the apex (1 m, 5 m/s).
fn runner() -> Value {
    json!({"apex_height": 1.0, "apex_speed": 5.0, "stiffness": 20_000.0,
           "mass": 80.0, "leg_length": 1.0, "gravity": 9.81})
}

/// The body of [`runner`] as the library's parameters.
fn runner_params() -> SlipParams {
    SlipParams::builder(20_000.0)
        .mass(80.0)
        .leg_length(1.0)
        .gravity(9.81)
        .build()
        .unwrap()
}

#[test]
fn a_stable_region_equals_the_library_grid() {
    let server = start(&[]);
    // Angles of attack 85° and 68°: no stable gait, and the library's own stable example.
    let angles = [touchdown_angle(85.0), touchdown_angle(68.0)];
    let (status, answer) = post(
        &server,
        "/api/stable-region",
        &json!({"setup": runner(), "stiffness": {"min": 15_000.0, "max": 20_000.0, "count": 2},
                "touchdown_angle": {"min": angles[0], "max": angles[1], "count": 2},
                "survival_limit": 24}),
    );
    assert_eq!(status, 200, "{answer}");
    let params = runner_params();
    let start = ApexState::new(1.0, 5.0).unwrap();
    let grid = StabilityGrid {
        params,
        start,
        stiffness: vec![15_000.0, 20_000.0],
        angle_of_attack_deg: angles.iter().map(|&a| angle_of_attack_deg(a)).collect(),
        options: FixedPointOptions::default(),
        survival_limit: 24,
        rule: FailureRule::default(),
    };
    let cells = grid.cells(&ExactStance::default(), 0..4, &|_| {}).unwrap();
    assert_eq!(answer["method"], "exact");
    assert_eq!(answer["survival_limit"], 24);
    assert_eq!(answer["energy"].as_f64(), Some(80.0 * 9.81 + 40.0 * 25.0));
    for (j, &angle) in angles.iter().enumerate() {
        let column = answer["touchdown_angle"][j].as_f64().unwrap();
        assert_eq!(column, cells[j].touchdown_angle);
        assert!((column - angle).abs() < 1e-15, "{column} vs {angle}");
    }
    for (index, cell) in cells.iter().enumerate() {
        let got = &answer["cells"][index / 2][index % 2];
        assert_eq!(got["gaits"], cell.fixed_points.len(), "{got}");
        assert_eq!(got["survived_strides"], cell.survived_strides, "{got}");
        match cell.stable() {
            Some(g) => {
                assert_eq!(got["stable"]["apex_height"].as_f64(), Some(g.apex.height()));
                assert_eq!(got["stable"]["apex_speed"].as_f64(), Some(g.apex.speed()));
                let multiplier = got["stable"]["multiplier"].as_f64().unwrap();
                assert_eq!(Some(multiplier), g.multiplier.map(|m| m.value));
                assert!(multiplier.abs() < 1.0);
            }
            None => assert!(got["stable"].is_null(), "{got}"),
        }
    }
    // The library's reference: at 20 kN/m and 68° a self-stable gait that survives all 24
    // strides; at 85° none, and the runner fails sooner.
    assert!(!answer["cells"][1][1]["stable"].is_null());
    assert_eq!(answer["cells"][1][1]["survived_strides"], 24);
    assert!(answer["cells"][1][0]["stable"].is_null());
    assert_eq!(
        answer["stable_cells"].as_u64().unwrap() as usize,
        cells.iter().filter(|c| c.stable().is_some()).count()
    );
}

#[test]
fn a_viability_grid_equals_the_library_kernel() {
    let server = start(&[]);
    let (status, answer) = post(
        &server,
        "/api/viability",
        &json!({"setup": runner(), "method": "geyer",
                "state": {"min": 0.1, "max": 0.99, "count": 12},
                "touchdown_angle": {"min": -0.1, "max": 0.9, "count": 15}}),
    );
    assert_eq!(status, 200, "{answer}");
    let params = runner_params();
    let level = EnergyLevel::of_apex(params, &ApexState::new(1.0, 5.0).unwrap()).unwrap();
    let grid = ViabilityGrid {
        level,
        states: Axis::new(0.1, 0.99, 12).values(),
        actions: Axis::new(-0.1, 0.9, 15).values(),
        rule: FailureRule::default(),
    };
    let rows = grid.rows(&Geyer::new(), 0..12, &|_| {}).unwrap();
    let k = kernel(&grid.states, &rows);
    assert_eq!(answer["method"], "geyer");
    assert_eq!(answer["energy"].as_f64(), Some(level.energy()));
    assert_eq!(answer["viable_states"], json!(k.viable_states));
    assert_eq!(answer["measure"], json!(k.measure));
    for (i, row) in rows.iter().enumerate() {
        let apex = level.apex(grid.states[i] * level.max_height()).unwrap();
        assert_eq!(answer["apex_height"][i].as_f64(), Some(apex.height()));
        assert_eq!(answer["apex_speed"][i].as_f64(), Some(apex.speed()));
        for (j, t) in row.iter().enumerate() {
            let got = &answer["cells"][i][j];
            assert_eq!(got["viable"], k.viable[i][j], "{got}");
            assert_eq!(got["failure"], json!(t.failure), "{got}");
        }
    }
    // The grid is not trivial: some apexes are viable and some pairs fail.
    assert!(k.viable_states.iter().any(|&v| v), "{answer}");
    assert!(rows.iter().flatten().any(|t| t.failure.is_some()));
}

#[test]
fn bad_grids_get_4xx_with_the_message_and_the_server_keeps_serving() {
    let server = start(&[]);
    let axis = |min: f64, max: f64, count: usize| json!({"min": min, "max": max, "count": count});
    let region = |extra: Value| {
        let mut body = json!({"setup": setup(), "stiffness": axis(200.0, 2000.0, 4),
                              "touchdown_angle": axis(0.1, 0.5, 5)});
        for (key, value) in extra.as_object().unwrap() {
            body[key] = value.clone();
        }
        post(&server, "/api/stable-region", &body)
    };
    let viability = |extra: Value| {
        let mut body = json!({"setup": setup(), "state": axis(0.2, 0.9, 4),
                              "touchdown_angle": axis(0.1, 0.5, 5)});
        for (key, value) in extra.as_object().unwrap() {
            body[key] = value.clone();
        }
        post(&server, "/api/viability", &body)
    };
    let refused = |(status, answer): (u16, Value), code: u16, part: &str| {
        assert_eq!(status, code, "{answer}");
        assert!(error_of(&answer).contains(part), "{part}: {answer}");
    };
    refused(
        region(json!({"stiffness": axis(200.0, 2000.0, 201)})),
        422,
        "invalid stiffness = 201 values: an axis holds at most 200 values",
    );
    refused(
        region(json!({"stiffness": axis(200.0, 2000.0, 60),
                      "touchdown_angle": axis(0.1, 0.5, 60)})),
        422,
        "invalid grid = 60 × 60 cells: must hold at most 2500 cells",
    );
    refused(
        viability(json!({"state": axis(0.1, 0.9, 200), "touchdown_angle": axis(0.1, 0.5, 201)})),
        422,
        "touchdown_angle = 201 values",
    );
    refused(
        region(json!({"stiffness": axis(2000.0, 200.0, 3)})),
        422,
        "max must not be below min = 2000",
    );
    refused(
        region(json!({"stiffness": axis(-5.0, 200.0, 3)})),
        422,
        "stiffness = -5",
    );
    refused(
        region(json!({"touchdown_angle": axis(0.1, 2.0, 3)})),
        422,
        "touchdown_angle = 2",
    );
    refused(
        region(json!({"survival_limit": 0})),
        422,
        "survival_limit = 0: must be from 1 to 100",
    );
    refused(region(json!({"method": "rk4"})), 422, "\"rk4\"");
    refused(
        viability(json!({"state": axis(0.5, 1.5, 3)})),
        422,
        "state = 1.5: must be in (0, 1]",
    );
    refused(
        viability(json!({"state": axis(0.5, 0.5, 0)})),
        422,
        "count must be at least 1",
    );
    refused(viability(json!({"states": 3})), 400, "states");
    refused(
        viability(json!({"state": {"min": 0.1, "max": 0.9}})),
        400,
        "count",
    );
    let (status, answer) = region(json!({}));
    assert_eq!(status, 200, "{answer}");
    let (status, answer) = viability(json!({}));
    assert_eq!(status, 200, "{answer}");
}

#[test]
fn a_grid_past_the_time_limit_is_answered_503() {
    let server = start(&["--time-limit", "0.05"]);
    let body = json!({"setup": setup(), "stiffness": {"min": 200.0, "max": 2000.0, "count": 50},
                      "touchdown_angle": {"min": 0.0, "max": 0.7, "count": 50}});
    let (status, answer) = post(&server, "/api/stable-region", &body);
    assert_eq!(status, 503, "{answer}");
    assert!(error_of(&answer).contains("limit of 0.05 s"), "{answer}");
    let (status, answer) = post(&server, "/api/neutral", &json!({"setup": setup()}));
    assert_eq!(status, 200, "{answer}");
}

#[test]
fn the_leg_losses_reach_the_maps_and_a_map_that_refuses_them_says_why_in_its_row() {
    let server = start(&[]);
    let mut lossy = setup();
    lossy["damping_ratio"] = json!(0.05);
    lossy["energy_input"] = json!(0.2);
    lossy["liftoff"] = json!("zero-force");
    let params = SlipParams::builder(500.0)
        .damping_ratio(0.05)
        .energy_input(0.2)
        .liftoff(LiftoffRule::ZeroForce)
        .build()
        .unwrap();
    let apex = ApexState::new(1.2, 3.0).unwrap();
    let angle = 0.25;
    let methods = ["geyer", "schwind"];
    let body = json!({"condition": {"setup": lossy, "touchdown_angle": angle,
                      "angle_from": "vertical", "methods": methods}});
    let (status, answer) = post(&server, "/api/stride", &body);
    let (run_status, run) = post(
        &server,
        "/api/simulate",
        &json!({"condition": body["condition"], "strides": 3}),
    );
    assert_eq!((status, run_status), (200, 200), "{answer} {run}");
    // The exact map models the losses: the library's step and run.
    let step = apex_return_map(&ExactStance::default(), &params, &apex, angle).unwrap();
    let next = step.next_apex.unwrap();
    assert_eq!(answer["maps"][0]["outcome"], step.outcome.as_str());
    assert_eq!(answer["maps"][0]["next_apex"]["x"].as_f64(), Some(next.x));
    assert_eq!(
        answer["maps"][0]["next_apex"]["height"].as_f64(),
        Some(next.height)
    );
    assert_eq!(
        answer["maps"][0]["next_apex"]["speed"].as_f64(),
        Some(next.speed)
    );
    let controls = [Controls {
        touchdown_angle: angle,
        stiffness: None,
        energy_input: None,
    }; 3];
    let sim = simulate(&ExactStance::default(), &params, &apex, &controls, None).unwrap();
    assert_eq!(run["runs"][0]["outcome"], sim.outcome().as_str());
    assert_eq!(
        run["runs"][0]["apexes"][1][1].as_f64(),
        Some(sim.strides[1].start.height)
    );
    // The approximations do not: each row and run holds the library's refusal instead.
    for (i, name) in methods.iter().enumerate() {
        let map = slipmap::stance::MethodSpec::from_name(name)
            .unwrap()
            .build()
            .unwrap();
        let refusal = apex_return_map(&*map, &params, &apex, angle)
            .unwrap_err()
            .to_string();
        assert!(refusal.contains("does not model"), "{refusal}");
        let (row, stride) = (&answer["maps"][i + 1], &run["runs"][i + 1]);
        assert_eq!(row["key"], *name);
        assert_eq!(row["refused"].as_str(), Some(refusal.as_str()));
        assert!(
            row["next_apex"].is_null() && row["outcome"].is_null(),
            "{row}"
        );
        assert_eq!(stride["refused"].as_str(), Some(refusal.as_str()));
        assert!(stride["apexes"].as_array().unwrap().is_empty());
    }
    // Damping is given one way, and by the library's rules.
    let mut both = setup();
    both["damping"] = json!(1.0);
    both["damping_ratio"] = json!(0.1);
    let (status, answer) = post(&server, "/api/neutral", &json!({"setup": both}));
    assert_eq!(status, 422);
    assert!(
        error_of(&answer).contains("invalid damping_ratio = 0.1: give the damping as"),
        "{answer}"
    );
    let mut negative = setup();
    negative["damping_ratio"] = json!(-0.1);
    let (status, answer) = post(&server, "/api/neutral", &json!({"setup": negative}));
    assert_eq!(status, 422);
    assert_eq!(
        error_of(&answer),
        "invalid damping_ratio = -0.1: must not be negative"
    );
    let mut rule = setup();
    rule["liftoff"] = json!("never");
    let (status, answer) = post(&server, "/api/neutral", &json!({"setup": rule}));
    assert_eq!(status, 400);
    assert!(error_of(&answer).contains("never"), "{answer}");
    // Zero losses are the lossless SLIP: every map draws its stride.
    let mut zero = setup();
    zero["damping_ratio"] = json!(0.0);
    zero["energy_input"] = json!(0.0);
    let (status, answer) = post(
        &server,
        "/api/stride",
        &json!({"condition": {"setup": zero, "touchdown_angle": angle, "methods": methods}}),
    );
    assert_eq!(status, 200, "{answer}");
    assert!(answer["maps"]
        .as_array()
        .unwrap()
        .iter()
        .all(|m| m["refused"].is_null() && m["outcome"] == "ok"));
}
