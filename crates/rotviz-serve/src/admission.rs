//! What the service lets in at once: renders by count and by work, and the requests being
//! answered (for the shutdown, which waits for requests rather than connections).

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use tokio::sync::Notify;

/// Renders admitted (drawn or waiting): at most `renders`, and at most `work` pixel-frames
/// together, though a render alone is always let in (a lone render never waits).
pub(crate) struct Admission {
    renders: usize,
    work: u64,
    held: Mutex<(usize, u64)>,
}

impl Admission {
    pub(crate) fn new(renders: usize, work: u64) -> Self {
        Self {
            renders,
            work,
            held: Mutex::new((0, 0)),
        }
    }

    /// A place for a render of `work` pixel-frames, or `None` when there is no room.
    pub(crate) fn try_admit(&self, work: u64) -> Option<Admitted<'_>> {
        let mut held = self.held.lock().unwrap_or_else(|p| p.into_inner());
        let (count, sum) = *held;
        let fits = count == 0 || (count < self.renders && sum.saturating_add(work) <= self.work);
        if !fits {
            return None;
        }
        *held = (count + 1, sum.saturating_add(work));
        Some(Admitted {
            admission: self,
            work,
        })
    }

    /// Renders admitted now and their pixel-frames.
    pub(crate) fn held(&self) -> (usize, u64) {
        *self.held.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// A render's place; given back when dropped.
pub(crate) struct Admitted<'a> {
    admission: &'a Admission,
    work: u64,
}

impl Drop for Admitted<'_> {
    fn drop(&mut self) {
        let mut held = self
            .admission
            .held
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        held.0 -= 1;
        held.1 -= self.work;
    }
}

/// Requests being answered.
#[derive(Default)]
pub(crate) struct InFlight {
    count: AtomicUsize,
    changed: Notify,
}

impl InFlight {
    pub(crate) fn enter(self: &std::sync::Arc<Self>) -> Answering {
        self.count.fetch_add(1, Ordering::SeqCst);
        Answering(self.clone())
    }

    pub(crate) fn count(&self) -> usize {
        self.count.load(Ordering::SeqCst)
    }

    /// Returns once no request is being answered.
    pub(crate) async fn idle(&self) {
        loop {
            // Registered before the check, so a request that ends in between still wakes it.
            let changed = self.changed.notified();
            if self.count() == 0 {
                return;
            }
            changed.await;
        }
    }
}

/// One request being answered; it ends when this is dropped (with the response's body).
pub(crate) struct Answering(std::sync::Arc<InFlight>);

impl Drop for Answering {
    fn drop(&mut self) {
        if self.0.count.fetch_sub(1, Ordering::SeqCst) == 1 {
            self.0.changed.notify_waiters();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn admits_by_count_and_work_and_always_one() {
        let a = Admission::new(3, 100);
        let first = a.try_admit(60).expect("room");
        let second = a.try_admit(40).expect("room");
        assert!(a.try_admit(1).is_none(), "work is full");
        drop(second);
        let small = a.try_admit(10).expect("room again");
        let tiny = a.try_admit(0).expect("count 3");
        assert!(a.try_admit(0).is_none(), "count is full");
        drop((first, small, tiny));
        assert_eq!(a.held(), (0, 0));
        let huge = a.try_admit(1_000).expect("alone it is let in");
        assert!(
            a.try_admit(0).is_none(),
            "nothing beside a render over the work"
        );
        drop(huge);
        assert_eq!(a.held(), (0, 0));
    }
}
