//! Finished renders by content: the same scene, query, rotviz and adapter give the same bytes
//! (the pipeline is deterministic), so a repeated request is answered from memory.

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use super::Rendered;

/// A cache bounded by the bytes it holds, dropping the least recently used first.
pub(crate) struct Cache {
    capacity: u64,
    used: u64,
    clock: u64,
    entries: HashMap<String, (Arc<Rendered>, u64)>,
    /// Last use → key, oldest first.
    by_use: BTreeMap<u64, String>,
}

impl Cache {
    pub(crate) fn new(capacity: u64) -> Self {
        Self {
            capacity,
            used: 0,
            clock: 0,
            entries: HashMap::new(),
            by_use: BTreeMap::new(),
        }
    }

    pub(crate) fn get(&mut self, key: &str) -> Option<Arc<Rendered>> {
        self.clock += 1;
        let (rendered, used_at) = self.entries.get_mut(key)?;
        self.by_use.remove(used_at);
        *used_at = self.clock;
        self.by_use.insert(self.clock, key.to_string());
        Some(rendered.clone())
    }

    /// Keeps `rendered` unless it alone is larger than the whole cache.
    pub(crate) fn insert(&mut self, key: String, rendered: Arc<Rendered>) {
        let size = rendered.bytes.len() as u64;
        if size > self.capacity || self.entries.contains_key(&key) {
            return;
        }
        while self.used + size > self.capacity {
            let Some((_, oldest)) = self.by_use.pop_first() else {
                break;
            };
            if let Some((gone, _)) = self.entries.remove(&oldest) {
                self.used -= gone.bytes.len() as u64;
            }
        }
        self.clock += 1;
        self.used += size;
        self.by_use.insert(self.clock, key.clone());
        self.entries.insert(key, (rendered, self.clock));
    }

    /// Bytes held.
    pub(crate) fn used(&self) -> u64 {
        self.used
    }

    pub(crate) fn len(&self) -> usize {
        self.entries.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rendered(bytes: usize) -> Arc<Rendered> {
        Arc::new(Rendered::for_test(vec![7; bytes]))
    }

    #[test]
    fn the_least_recently_used_goes_first_and_the_bound_holds() {
        let mut cache = Cache::new(100);
        cache.insert("a".into(), rendered(40));
        cache.insert("b".into(), rendered(40));
        assert!(cache.get("a").is_some()); // b is now the oldest
        cache.insert("c".into(), rendered(40));
        assert!(cache.get("b").is_none());
        assert!(cache.get("a").is_some() && cache.get("c").is_some());
        assert_eq!((cache.used(), cache.len()), (80, 2));
        // Larger than the whole cache: not kept, nothing evicted for it.
        cache.insert("huge".into(), rendered(101));
        assert_eq!((cache.used(), cache.len()), (80, 2));
        // Filling past the bound evicts as many as needed.
        cache.insert("d".into(), rendered(100));
        assert_eq!((cache.used(), cache.len()), (100, 1));
        assert!(cache.get("d").is_some());
    }
}
