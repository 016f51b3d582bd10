//! Which part of a sweep this process runs: `--shard i/N`, or the array index a cluster
//! scheduler hands out (Slurm job arrays, Kubernetes Indexed Jobs).

use crate::error::{MimicError, Result};

/// The i-th of N disjoint parts of a sweep (0-based inside, `i/N` 1-based as users write it).
/// Teacher j of the sweep belongs to part `j mod N`: every part gets a mix of the sizes.
///
/// ```
/// use mimic::sweep::Shard;
/// let s: Shard = "2/4".parse().unwrap();
/// assert_eq!((s.index, s.count), (1, 4));
/// assert!(s.owns(5) && !s.owns(6));
/// assert!("0/4".parse::<Shard>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based part.
    pub index: usize,
    /// Number of parts.
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Self { index: 0, count: 1 }
    }
}

impl Shard {
    /// Whether teacher `job` (its 0-based place in the sweep's row order) is this part's.
    pub fn owns(&self, job: usize) -> bool {
        job % self.count == self.index
    }

    /// `i/N` as users write it (1-based).
    pub fn label(&self) -> String {
        format!("{}/{}", self.index + 1, self.count)
    }

    /// The part a cluster scheduler assigned through the environment, if any:
    /// Slurm's `SLURM_ARRAY_TASK_ID` and `SLURM_ARRAY_TASK_COUNT` (the index counted from
    /// `SLURM_ARRAY_TASK_MIN`, 0 when unset), or Kubernetes' `JOB_COMPLETION_INDEX` (0-based)
    /// with the number of parts from `shards` (`--shards`, the Job's `completions`).
    ///
    /// ```
    /// use mimic::sweep::Shard;
    /// let env = |k: &str| match k {
    ///     "SLURM_ARRAY_TASK_ID" => Some("3".to_string()),
    ///     "SLURM_ARRAY_TASK_COUNT" => Some("4".to_string()),
    ///     "SLURM_ARRAY_TASK_MIN" => Some("1".to_string()),
    ///     _ => None,
    /// };
    /// assert_eq!(Shard::from_env(env, None).unwrap(), Some(Shard { index: 2, count: 4 }));
    /// ```
    ///
    /// # Errors
    /// A variable that is not a number, an index outside its count, or
    /// `JOB_COMPLETION_INDEX` without `shards`.
    pub fn from_env(
        var: impl Fn(&str) -> Option<String>,
        shards: Option<usize>,
    ) -> Result<Option<Shard>> {
        let number = |name: &str| -> Result<Option<usize>> {
            var(name)
                .map(|v| {
                    v.trim().parse::<usize>().map_err(|_| MimicError::Flag {
                        flag: "--shard",
                        message: format!(
                            "the environment's {name}={v:?} is not a whole number ≥ 0"
                        ),
                    })
                })
                .transpose()
        };
        let shard = if let (Some(id), Some(count)) = (
            number("SLURM_ARRAY_TASK_ID")?,
            number("SLURM_ARRAY_TASK_COUNT")?,
        ) {
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            (
                id.checked_sub(min),
                count,
                "SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN",
            )
        } else if let Some(index) = number("JOB_COMPLETION_INDEX")? {
            let Some(count) = shards else {
                return Err(MimicError::Flag {
                    flag: "--shards",
                    message: format!(
                        "JOB_COMPLETION_INDEX={index} is set but not the number of parts: pass --shards N (the Job's completions)"
                    ),
                });
            };
            (Some(index), count, "JOB_COMPLETION_INDEX")
        } else {
            return Ok(None);
        };
        match shard {
            (Some(index), count, _) if count >= 1 && index < count => {
                Ok(Some(Shard { index, count }))
            }
            (index, count, what) => Err(MimicError::Flag {
                flag: "--shard",
                message: format!(
                    "the environment gives part {} of {count} ({what}): allowed 0 ≤ index < count",
                    index.map_or("below the array's first".to_string(), |i| i.to_string())
                ),
            }),
        }
    }
}

impl std::str::FromStr for Shard {
    type Err = MimicError;

    fn from_str(s: &str) -> Result<Self> {
        let bad = || MimicError::Flag {
            flag: "--shard",
            message: format!("{s:?} is not a part i/N: allowed 1 ≤ i ≤ N, e.g. 1/4"),
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (i, n): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if i == 0 || i > n {
            return Err(bad());
        }
        Ok(Shard {
            index: i - 1,
            count: n,
        })
    }
}
