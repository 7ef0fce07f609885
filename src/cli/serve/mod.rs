//! `slipmap serve`: the browser explorer. An HTTP server on loopback with an embedded page and
//! a JSON API over the library ([`api`]). Nothing is read from disk by URL: the page's files
//! are compiled into the binary.

mod api;

use std::net::{IpAddr, SocketAddr};
use std::sync::Arc;
use std::time::Duration;

use anyhow::{Context, Result};
use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::serve::ListenerExt;
use axum::Router;
use clap::Args;

pub const EXAMPLE: &str = "Example:
  slipmap serve --open
  slipmap serve --port 0          # any free port; the address is printed

The explorer draws one stride through the exact map and the chosen approximations, a table of
their next apex, PE_ap and PE_lov, and a multi-stride run. The page's state is in its URL.";

#[derive(Args)]
pub struct ServeArgs {
    /// TCP port (0: any free port).
    #[arg(long, default_value_t = 8017)]
    port: u16,
    /// Address to listen on. Anything but loopback lets other machines use the explorer.
    #[arg(long, default_value = "127.0.0.1")]
    bind: IpAddr,
    /// Open the page in the default browser.
    #[arg(long)]
    open: bool,
    /// Seconds one request may compute before it is answered 503.
    #[arg(long, default_value_t = 5.0)]
    time_limit: f64,
}

pub fn run(args: ServeArgs) -> Result<()> {
    anyhow::ensure!(
        args.time_limit.is_finite() && args.time_limit > 0.0 && args.time_limit <= 3600.0,
        "--time-limit must be in (0, 3600] s, got {}",
        args.time_limit
    );
    if !args.bind.is_loopback() {
        eprintln!(
            "warning: listening on {}: anyone who can reach this address can use the explorer \
             (there is no authentication)",
            args.bind
        );
    }
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get());
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(workers)
        // Computations hold a permit of `api::Limits::concurrent`; a few spare threads let a
        // request that timed out finish in the background without starving new ones.
        .max_blocking_threads(2 * workers + 2)
        .enable_io()
        .enable_time()
        .build()
        .context("starting the server's runtime")?;
    runtime.block_on(serve(args, workers))
}

async fn serve(args: ServeArgs, workers: usize) -> Result<()> {
    let address = SocketAddr::new(args.bind, args.port);
    let listener = tokio::net::TcpListener::bind(address)
        .await
        .with_context(|| format!("listening on {address}"))?;
    let local = listener.local_addr()?;
    let url = format!("http://{local}/");
    println!("slipmap explorer at {url} (Ctrl-C stops it)");
    use std::io::Write;
    std::io::stdout().flush()?;
    if args.open {
        open_browser(&url);
    }
    let state = Arc::new(api::State::new(
        Duration::from_secs_f64(args.time_limit),
        workers,
    ));
    // Answers are small and whole: send them at once rather than wait for the client's ACK.
    let listener = listener.tap_io(|tcp| {
        let _ = tcp.set_nodelay(true);
    });
    axum::serve(listener, router(state))
        .await
        .context("serving")
}

fn router(state: Arc<api::State>) -> Router {
    Router::new()
        .route("/", get(|| page("text/html; charset=utf-8", INDEX)))
        .route(
            "/app.js",
            get(|| page("text/javascript; charset=utf-8", APP)),
        )
        .route("/style.css", get(|| page("text/css; charset=utf-8", STYLE)))
        .merge(api::routes())
        .fallback(|uri: axum::http::Uri| async move {
            api::ApiError::new(
                StatusCode::NOT_FOUND,
                format!("no such page: {}", uri.path()),
            )
        })
        .layer(axum::extract::DefaultBodyLimit::max(api::MAX_BODY_BYTES))
        .with_state(state)
}

const INDEX: &str = include_str!("page/index.html");
const APP: &str = include_str!("page/app.js");
const STYLE: &str = include_str!("page/style.css");

async fn page(content_type: &'static str, body: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, HeaderValue::from_static(content_type)),
            (
                header::CONTENT_SECURITY_POLICY,
                HeaderValue::from_static("default-src 'self'; img-src 'self' data:"),
            ),
            (
                header::X_CONTENT_TYPE_OPTIONS,
                HeaderValue::from_static("nosniff"),
            ),
        ],
        body,
    )
        .into_response()
}

/// Best effort: the page's address is printed either way.
fn open_browser(url: &str) {
    let command = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(windows) {
        "explorer"
    } else {
        "xdg-open"
    };
    if let Err(e) = std::process::Command::new(command).arg(url).spawn() {
        eprintln!("warning: could not open a browser ({command}: {e}); open {url} by hand");
    }
}
