//! What `GET /metrics` reports, in the Prometheus/OpenMetrics text format.

use std::sync::atomic::{AtomicU64, Ordering};

use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::{Histogram, exponential_buckets};
use prometheus_client::registry::Registry;

type Labels = Vec<(String, String)>;

pub(crate) struct ServiceMetrics {
    registry: Registry,
    pub requests: Family<Labels, Counter>,
    pub render_seconds: Histogram,
    pub frames_rendered: Counter<u64, AtomicU64>,
    pub queue_depth: Gauge,
    pub in_flight: Gauge,
    pub cache_hits: Counter<u64, AtomicU64>,
    pub cache_misses: Counter<u64, AtomicU64>,
    pub rejected: Counter<u64, AtomicU64>,
    pub timeouts: Counter<u64, AtomicU64>,
    pub cache_bytes: Gauge,
    /// Render time in microseconds and renders, for the mean behind Retry-After.
    render_micros: AtomicU64,
    renders: AtomicU64,
}

impl ServiceMetrics {
    pub(crate) fn new() -> Self {
        let mut registry = Registry::with_prefix("rotviz");
        let requests = Family::<Labels, Counter>::default();
        // 5 ms … 41 s.
        let render_seconds = Histogram::new(exponential_buckets(0.005, 2.0, 14));
        let frames_rendered = Counter::default();
        let queue_depth = Gauge::default();
        let in_flight = Gauge::default();
        let cache_hits = Counter::default();
        let cache_misses = Counter::default();
        let rejected = Counter::default();
        let timeouts = Counter::default();
        let cache_bytes = Gauge::default();
        registry.register(
            "http_requests",
            "HTTP requests answered, by method, route and status",
            requests.clone(),
        );
        registry.register(
            "render_seconds",
            "Seconds a worker spent on one successful render",
            render_seconds.clone(),
        );
        registry.register(
            "frames_rendered",
            "Frames drawn by successful renders",
            frames_rendered.clone(),
        );
        registry.register(
            "queue_depth",
            "Renders waiting for a worker",
            queue_depth.clone(),
        );
        registry.register(
            "renders_in_flight",
            "Renders being drawn",
            in_flight.clone(),
        );
        registry.register(
            "cache_hits",
            "Renders answered from the cache",
            cache_hits.clone(),
        );
        registry.register(
            "cache_misses",
            "Renders not found in the cache",
            cache_misses.clone(),
        );
        registry.register(
            "rejected",
            "Renders refused because the queue was full (503)",
            rejected.clone(),
        );
        registry.register(
            "timeouts",
            "Renders stopped at the time limit",
            timeouts.clone(),
        );
        registry.register(
            "cache_bytes",
            "Bytes held by the result cache",
            cache_bytes.clone(),
        );
        Self {
            registry,
            requests,
            render_seconds,
            frames_rendered,
            queue_depth,
            in_flight,
            cache_hits,
            cache_misses,
            rejected,
            timeouts,
            cache_bytes,
            render_micros: AtomicU64::new(0),
            renders: AtomicU64::new(0),
        }
    }

    /// Records one successful render.
    pub(crate) fn rendered(&self, seconds: f64, frames: u64) {
        self.render_seconds.observe(seconds);
        self.frames_rendered.inc_by(frames);
        self.render_micros
            .fetch_add((seconds * 1e6) as u64, Ordering::Relaxed);
        self.renders.fetch_add(1, Ordering::Relaxed);
    }

    /// The mean seconds of a successful render so far.
    pub(crate) fn mean_render_seconds(&self) -> Option<f64> {
        let n = self.renders.load(Ordering::Relaxed);
        (n > 0).then(|| self.render_micros.load(Ordering::Relaxed) as f64 / 1e6 / n as f64)
    }

    pub(crate) fn count_request(&self, method: &str, route: &str, status: u16) {
        self.requests
            .get_or_create(&vec![
                ("method".into(), method.into()),
                ("route".into(), route.into()),
                ("status".into(), status.to_string()),
            ])
            .inc();
    }

    pub(crate) fn text(&self) -> String {
        let mut out = String::new();
        prometheus_client::encoding::text::encode(&mut out, &self.registry)
            .expect("writing to a String cannot fail");
        out
    }
}
