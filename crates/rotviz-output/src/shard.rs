//! Which block of a sequence's frames one run writes (`--shard I/N`): shard I of N renders a
//! contiguous block into a folder the shards share, each with its own manifest part and lock.

use std::ops::Range;

/// Shard `index` (1-based, as cargo-nextest and Playwright count) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// Which shard, from 1.
    pub index: u64,
    /// Of how many.
    pub count: u64,
}

/// Most shards a run may be split into.
pub const MAX_SHARDS: u64 = 100_000;

impl Shard {
    /// `I/N` with 1 ≤ I ≤ N.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("{text:?}: expected I/N with 1 ≤ I ≤ N, e.g. 2/8, or auto");
        let (i, n) = text.trim().split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        Shard::new(index, count).ok_or_else(bad)
    }

    /// Shard `index` of `count`, if 1 ≤ index ≤ count ≤ [`MAX_SHARDS`].
    pub fn new(index: u64, count: u64) -> Option<Shard> {
        (index >= 1 && index <= count && count <= MAX_SHARDS).then_some(Shard { index, count })
    }

    /// A shard's text: `I/N`, or `auto` for the scheduler's variables (read by `var`).
    pub fn from_flag(text: &str, var: &dyn Fn(&str) -> Option<String>) -> Result<Shard, String> {
        match text {
            "auto" => Shard::from_env(var),
            text => Shard::parse(text),
        }
    }

    /// The shard the scheduler says this process is (`--shard auto`), from its variables:
    /// `ROTVIZ_SHARD=I/N`; Kubernetes' `JOB_COMPLETION_INDEX` (0-based) with the count in
    /// `ROTVIZ_SHARD_COUNT` (Kubernetes does not expose it); Slurm's `SLURM_ARRAY_TASK_ID`
    /// with `_MIN`, `_MAX`, `_STEP` and `_COUNT`. Where several are set they must agree.
    pub fn from_env(var: &dyn Fn(&str) -> Option<String>) -> Result<Shard, String> {
        let number = |name: &str| -> Result<Option<u64>, String> {
            match var(name) {
                None => Ok(None),
                Some(v) => v
                    .trim()
                    .parse::<u64>()
                    .map(Some)
                    .map_err(|_| format!("{name}={v:?} is not a whole number")),
            }
        };
        let mut found: Vec<(String, Shard)> = Vec::new();
        if let Some(text) = var("ROTVIZ_SHARD") {
            let shard = Shard::parse(&text).map_err(|e| format!("ROTVIZ_SHARD: {e}"))?;
            found.push(("ROTVIZ_SHARD".into(), shard));
        }
        if let Some(index) = number("JOB_COMPLETION_INDEX")? {
            let count = number("ROTVIZ_SHARD_COUNT")?.ok_or(
                "JOB_COMPLETION_INDEX is set but ROTVIZ_SHARD_COUNT is not: Kubernetes does not expose the number of completions, so set ROTVIZ_SHARD_COUNT to the Job's `completions`",
            )?;
            let shard = Shard::new(index + 1, count).ok_or_else(|| {
                format!("JOB_COMPLETION_INDEX={index} is not below ROTVIZ_SHARD_COUNT={count}")
            })?;
            found.push(("JOB_COMPLETION_INDEX".into(), shard));
        }
        if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
            let max = number("SLURM_ARRAY_TASK_MAX")?;
            let given_count = number("SLURM_ARRAY_TASK_COUNT")?;
            let count = match (max, given_count) {
                (Some(max), Some(count)) => {
                    let from_range = max.checked_sub(min).map(|d| d / step + 1);
                    if from_range != Some(count) {
                        return Err(format!(
                            "SLURM_ARRAY_TASK_COUNT={count} disagrees with MIN={min}, MAX={max}, STEP={step}"
                        ));
                    }
                    count
                }
                (Some(max), None) => max
                    .checked_sub(min)
                    .map(|d| d / step + 1)
                    .ok_or("SLURM_ARRAY_TASK_MAX is below SLURM_ARRAY_TASK_MIN")?,
                (None, Some(count)) => count,
                (None, None) => {
                    return Err(
                        "SLURM_ARRAY_TASK_ID is set without SLURM_ARRAY_TASK_COUNT or _MAX".into(),
                    );
                }
            };
            let offset = id
                .checked_sub(min)
                .filter(|d| d % step == 0)
                .ok_or_else(|| {
                    format!(
                        "SLURM_ARRAY_TASK_ID={id} is not MIN={min} plus a multiple of STEP={step}"
                    )
                })?;
            let shard = Shard::new(offset / step + 1, count).ok_or_else(|| {
                format!(
                    "SLURM_ARRAY_TASK_ID={id} is task {} of {count}",
                    offset / step + 1
                )
            })?;
            found.push(("SLURM_ARRAY_TASK_ID".into(), shard));
        }
        let Some((first_name, first)) = found.first().cloned() else {
            return Err("found no scheduler variables: set ROTVIZ_SHARD=I/N, JOB_COMPLETION_INDEX with ROTVIZ_SHARD_COUNT (Kubernetes), or run in a Slurm array".into());
        };
        for (name, shard) in &found[1..] {
            if *shard != first {
                return Err(format!(
                    "{first_name} says shard {}/{} but {name} says {}/{}",
                    first.index, first.count, shard.index, shard.count
                ));
            }
        }
        Ok(first)
    }

    /// The frames of `total` this shard renders: a contiguous block, the blocks of 1…N in
    /// order covering every frame once.
    pub fn frames(&self, total: u64) -> Range<u64> {
        let at = |i: u64| (i as u128 * total as u128 / self.count as u128) as u64;
        at(self.index - 1)..at(self.index)
    }

    /// The number of shards of another split whose manifest parts `dir` already holds, if
    /// any: a rerun of one failed task as a new one-task array (`sbatch --array=2`) makes the
    /// scheduler say "shard 1 of 1", which would re-render every frame into a folder split
    /// four ways.
    pub fn other_split(&self, dir: &std::path::Path) -> Option<u64> {
        let entries = std::fs::read_dir(dir).ok()?;
        entries
            .filter_map(|e| Shard::of_manifest_name(&e.ok()?.file_name().to_string_lossy()))
            .map(|shard| shard.count)
            .filter(|&count| count != self.count)
            .min()
    }

    /// The file of this shard's manifest part.
    pub fn manifest_name(&self) -> String {
        format!("manifest.shard-{}-of-{}.json", self.index, self.count)
    }

    /// The shard whose manifest part a file `name` is ([`Shard::manifest_name`] read back).
    pub fn of_manifest_name(name: &str) -> Option<Shard> {
        let spec = name
            .strip_prefix("manifest.shard-")?
            .strip_suffix(".json")?;
        let (index, count) = spec.split_once("-of-")?;
        Shard::new(index.parse().ok()?, count.parse().ok()?)
    }

    /// A lock file of this shard's own, so that shards share a folder but a shard never runs
    /// twice at once.
    pub fn lock_name(&self) -> String {
        format!(".rotviz-shard-{}-of-{}.lock", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(pairs: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |name| {
            pairs
                .iter()
                .find(|(k, _)| *k == name)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn flags_parse_and_refuse_nonsense() {
        assert_eq!(Shard::parse("2/8"), Ok(Shard { index: 2, count: 8 }));
        assert_eq!(Shard::parse(" 1 / 1 "), Ok(Shard { index: 1, count: 1 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", "-1/3", "1/1000000"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn blocks_cover_every_frame_once_in_order() {
        for total in [0u64, 1, 2, 29, 30, 31, 1000] {
            for count in [1u64, 2, 3, 7, 30, 64] {
                let mut next = 0;
                for index in 1..=count {
                    let r = Shard { index, count }.frames(total);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, total);
            }
        }
        assert_eq!(Shard { index: 3, count: 7 }.frames(30), 8..12);
    }

    #[test]
    fn scheduler_variables() {
        let kubernetes = [("JOB_COMPLETION_INDEX", "0"), ("ROTVIZ_SHARD_COUNT", "4")];
        assert_eq!(
            Shard::from_env(&env(&kubernetes)),
            Ok(Shard { index: 1, count: 4 })
        );
        assert!(
            Shard::from_env(&env(&[("JOB_COMPLETION_INDEX", "2")]))
                .unwrap_err()
                .contains("ROTVIZ_SHARD_COUNT")
        );
        assert!(
            Shard::from_env(&env(&[
                ("JOB_COMPLETION_INDEX", "4"),
                ("ROTVIZ_SHARD_COUNT", "4")
            ]))
            .is_err()
        );
        // Slurm: --array=10-30:10 is tasks 10, 20, 30.
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "20"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_MAX", "30"),
            ("SLURM_ARRAY_TASK_STEP", "10"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        assert_eq!(
            Shard::from_env(&env(&slurm)),
            Ok(Shard { index: 2, count: 3 })
        );
        let off_grid = [
            ("SLURM_ARRAY_TASK_ID", "15"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_MAX", "30"),
            ("SLURM_ARRAY_TASK_STEP", "10"),
        ];
        assert!(Shard::from_env(&env(&off_grid)).is_err());
        let disagreeing_count = [
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "5"),
        ];
        assert!(Shard::from_env(&env(&disagreeing_count)).is_err());
        assert_eq!(
            Shard::from_env(&env(&[("ROTVIZ_SHARD", "3/5")])),
            Ok(Shard { index: 3, count: 5 })
        );
        // Two sources that disagree are an error; that agree, fine.
        let both = [
            ("ROTVIZ_SHARD", "2/4"),
            ("JOB_COMPLETION_INDEX", "0"),
            ("ROTVIZ_SHARD_COUNT", "4"),
        ];
        assert!(Shard::from_env(&env(&both)).unwrap_err().contains("says"));
        let agreeing = [
            ("ROTVIZ_SHARD", "1/4"),
            ("JOB_COMPLETION_INDEX", "0"),
            ("ROTVIZ_SHARD_COUNT", "4"),
        ];
        assert_eq!(
            Shard::from_env(&env(&agreeing)),
            Ok(Shard { index: 1, count: 4 })
        );
        assert!(
            Shard::from_env(&env(&[]))
                .unwrap_err()
                .contains("no scheduler")
        );
    }
}
