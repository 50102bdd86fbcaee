//! The render workers: a fixed number of threads, each with its own renderer on the one
//! device, fed by a bounded queue. A full queue is refused at once (the caller answers 503),
//! so memory stays bounded however many requests arrive.

use std::collections::HashMap;
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Instant;

use tokio::sync::oneshot;

use super::metrics::ServiceMetrics;
use super::{Failure, Rendered};
use rotviz_pipeline::{Adapter, Deadline, Pipeline, Plan, Sink};

/// One render to do, and where its answer goes.
pub(crate) struct Job {
    pub pipeline: Pipeline,
    pub plan: Plan,
    pub reply: oneshot::Sender<Result<Rendered, Failure>>,
}

/// No room in the queue.
#[derive(Debug)]
pub(crate) struct QueueFull;

pub(crate) struct Pool {
    sender: Option<SyncSender<Job>>,
    threads: Vec<JoinHandle<()>>,
    pub workers: usize,
}

impl Pool {
    /// Starts `workers` threads, each on a sibling of `renderer`, with room for `queue` waiting
    /// jobs; a job runs until `limit` (its seconds counted from the job's start, checked
    /// between frames, and its stop flag).
    pub(crate) fn start(
        adapter: &Adapter,
        workers: usize,
        queue: usize,
        limit: Deadline,
        metrics: Arc<ServiceMetrics>,
    ) -> Self {
        // Room for every admitted render: admission bounds them (workers + queue), and a job
        // sent while every worker is still picking up the one before must not be refused.
        let (sender, receiver) = sync_channel::<Job>(queue + workers);
        let receiver = Arc::new(Mutex::new(receiver));
        let threads = (0..workers)
            .map(|n| {
                let adapter = adapter.sibling();
                let receiver = receiver.clone();
                let metrics = metrics.clone();
                std::thread::Builder::new()
                    .name(format!("rotviz-render-{n}"))
                    .spawn(move || work(adapter, &receiver, limit, &metrics))
                    .expect("a render thread")
            })
            .collect();
        Self {
            sender: Some(sender),
            threads,
            workers,
        }
    }

    /// Queues `job`; `Err` when the queue is full (the job is dropped, its caller answers 503).
    pub(crate) fn try_submit(&self, job: Job, metrics: &ServiceMetrics) -> Result<(), QueueFull> {
        let sender = self.sender.as_ref().expect("the pool is running");
        // Counted before the send, so a worker that takes the job at once never sees -1.
        metrics.queue_depth.inc();
        match sender.try_send(job) {
            Ok(()) => Ok(()),
            Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) => {
                metrics.queue_depth.dec();
                Err(QueueFull)
            }
        }
    }

    /// Lets the workers finish what is queued, then joins them.
    pub(crate) fn stop(mut self) {
        self.sender.take();
        for thread in self.threads.drain(..) {
            let _ = thread.join();
        }
    }
}

fn work(base: Adapter, receiver: &Mutex<Receiver<Job>>, limit: Deadline, metrics: &ServiceMetrics) {
    // Pipelines for the other sample count are built on the same device when a scene asks.
    let mut adapters: HashMap<u32, Adapter> = HashMap::new();
    let base_samples = base.samples();
    adapters.insert(base_samples, base);
    loop {
        let next = receiver
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .recv();
        let Ok(job) = next else { return };
        metrics.queue_depth.dec();
        // The caller hung up while the job waited: nothing to do.
        if job.reply.is_closed() {
            continue;
        }
        metrics.in_flight.inc();
        let samples = job.plan.samples().unwrap_or(base_samples);
        if !adapters.contains_key(&samples) {
            let other = adapters[&base_samples].with_samples(samples);
            adapters.insert(samples, other);
        }
        let adapter = adapters.get_mut(&samples).expect("just made");
        let started = Instant::now();
        // A panic is a bug, not the client's fault: it answers 500 and the worker lives on.
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            render(&job, adapter, limit.restarted())
        }))
        .unwrap_or_else(|_| {
            Err(Failure::internal(
                "the renderer failed unexpectedly (a bug)",
            ))
        });
        let seconds = started.elapsed().as_secs_f64();
        metrics.in_flight.dec();
        if let Ok(rendered) = &outcome {
            metrics.rendered(seconds, rendered.manifest.frame_count);
        }
        if matches!(&outcome, Err(f) if f.timed_out) {
            metrics.timeouts.inc();
        }
        let _ = job.reply.send(outcome.map(|r| r.with_seconds(seconds)));
    }
}

fn render(job: &Job, adapter: &mut Adapter, deadline: Deadline) -> Result<Rendered, Failure> {
    let pipeline = &job.pipeline;
    pipeline.motion().map_err(|e| Failure::bad_scene(&e))?;
    // Building the motion (the heavy top's integration) counts against the time allowed.
    Deadline::check(Some(deadline), 0, job.plan.frames()).map_err(Failure::from_job)?;
    let rendered = pipeline
        .render_with(
            &job.plan,
            &Sink::Memory,
            Some(adapter),
            &mut |_, _| {},
            Some(deadline),
        )
        .map_err(Failure::from_job)?;
    let manifest = rendered.manifest.expect("a file's facts");
    Ok(Rendered::new(rendered.bytes, manifest))
}
