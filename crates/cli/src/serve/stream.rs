//! Server-sent events for long jobs: `POST /api/plan/stream` answers with an event
//! stream — `progress` events while the planner runs (seconds so far and the collision
//! and motion checks made, read live from the problem's counters), then one `result`
//! event with the JSON `/api/plan` answers, or one `error` event.
//!
//! The job stays held while the stream is open; when the client goes away the stream is
//! dropped, which sets the job's cancel flag, and the planner stops at its next
//! termination check.

use super::Held;
use axum::response::sse::Event;
use futures_core::Stream;
use serde_json::Value;
use std::convert::Infallible;
use std::pin::Pin;
use std::task::{Context, Poll};
use std::time::Duration;
use tokio::sync::mpsc;

/// How often a running job reports its progress.
pub(crate) const PROGRESS_EVERY: Duration = Duration::from_millis(100);

/// The events of one job, in order; holds the job while open.
pub(crate) struct Events {
    rx: mpsc::Receiver<Event>,
    _held: Held,
}

impl Events {
    /// A stream over `rx`'s events that keeps `held` until it ends or is dropped.
    pub(crate) fn new(rx: mpsc::Receiver<Event>, held: Held) -> Self {
        Events { rx, _held: held }
    }
}

impl Stream for Events {
    type Item = Result<Event, Infallible>;
    fn poll_next(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<Option<Self::Item>> {
        self.rx.poll_recv(cx).map(|e| e.map(Ok))
    }
}

/// An event named `name` carrying `data` as JSON.
pub(crate) fn event(name: &str, data: &Value) -> Event {
    Event::default().event(name).data(data.to_string())
}

/// Sends a job's progress from a blocking thread: a full channel drops the report
/// (the next one catches up), a closed one means the client went away.
#[derive(Clone)]
pub(crate) struct Reporter(pub(crate) mpsc::Sender<Event>);

impl Reporter {
    /// Queues a `progress` event.
    pub(crate) fn progress(&self, data: &Value) {
        let _ = self.0.try_send(event("progress", data));
    }
}
