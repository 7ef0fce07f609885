//! The explorer's HTTP API (`slipmap serve`), spoken to over loopback: status codes, the
//! library's validation messages, the server's limits, and answers equal to the library's.

use std::process::Command;

use serde_json::{json, Value};
use slipmap::apex_map::{apex_return_map, percentage_error};
use slipmap::neutral::neutral_angle;
use slipmap::simulate::{simulate, Controls};
use slipmap::stance::{ExactStance, Geyer};
use slipmap::{ApexState, SlipParams};

mod http_client;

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
