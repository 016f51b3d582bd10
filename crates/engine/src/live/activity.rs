//! An activity stream (`teacher.live = "activity"`): rows of x(t) as another program's network
//! (or a sensor of one) reports them, JSON `{"t": s, "x": [..]}` or CSV under `t,x1,…,xn`.
//! The learner watches the rows themselves; their winners' runs give the cycle seen.

use super::{ClassRuns, CycleTracker, LiveSensor, Refusal, Row, SeenCycle};
use crate::plugin::Listening;

/// Activities above this are not a WLC network's (whose x stays below about 1 + ε).
const MAX_ACTIVITY: f64 = 10.0;
/// A winner must hold this many rows to count.
const DWELL_ROWS: f64 = 3.0;

/// The reader of an activity stream of `n` motifs.
///
/// ```
/// use engine::live::{ActivitySensor, LiveSensor, Row};
/// let mut s = ActivitySensor::new(3);
/// let row = Row { t_s: 0.0, values: vec![("x".into(), vec![0.9, 0.05, 0.05])] };
/// s.row(0.0, &row).unwrap();
/// assert_eq!(s.frame(), Some(&[0.9, 0.05, 0.05][..]));
/// let short = Row { t_s: 0.1, values: vec![("x".into(), vec![0.9, 0.1])] };
/// assert!(s.row(0.1, &short).is_err());
/// ```
pub struct ActivitySensor {
    n: usize,
    x: Vec<f64>,
    seen: bool,
    last_t: Option<f64>,
    spacing: Option<f64>,
    runs: Option<ClassRuns>,
    tracker: CycleTracker,
}

impl ActivitySensor {
    /// A reader of rows of `n` activities.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            x: vec![0.0; n],
            seen: false,
            last_t: None,
            spacing: None,
            runs: None,
            tracker: CycleTracker::new((0..n).map(|m| vec![m]).collect()),
        }
    }
}

impl LiveSensor for ActivitySensor {
    fn row(&mut self, t_s: f64, row: &Row) -> Result<(), Refusal> {
        let columns: Vec<f64> = (1..=self.n)
            .map_while(|j| row.scalar(&format!("x{j}")))
            .collect();
        let x = match row.get("x") {
            Some(x) => x,
            None if columns.len() == self.n => &columns,
            None => {
                return Err(Refusal::Unusable(format!(
                    "an activity row needs x = [{} numbers] (JSON) or columns x1..x{} (CSV); it has {}",
                    self.n,
                    self.n,
                    row.values
                        .iter()
                        .map(|(k, v)| format!("{k} ({} values)", v.len()))
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
        };
        if x.len() != self.n {
            return Err(Refusal::Unusable(format!(
                "{} activities where the network has {} motifs",
                x.len(),
                self.n
            )));
        }
        if let Some((j, v)) = x
            .iter()
            .enumerate()
            .find(|(_, v)| !(**v >= -MAX_ACTIVITY && **v <= MAX_ACTIVITY))
        {
            return Err(Refusal::Unusable(format!(
                "x{} = {v} is no WLC activity (0 ≤ x ≲ 1): the stream is in other units",
                j + 1
            )));
        }
        self.x.copy_from_slice(x);
        self.seen = true;
        if let Some(last) = self.last_t
            && self.spacing.is_none()
        {
            let h = t_s - last;
            self.spacing = Some(h);
            self.runs = Some(ClassRuns::new(DWELL_ROWS * h));
        }
        self.last_t = Some(t_s);
        if let Some(runs) = self.runs.as_mut()
            && let Some(run) = runs.push(t_s, Some(wlc::argmax(&self.x)))
        {
            self.tracker.push(run);
        }
        Ok(())
    }

    fn frame(&self) -> Option<&[f64]> {
        self.seen.then_some(&self.x)
    }

    fn cycle(&self) -> Option<&SeenCycle> {
        self.tracker.seen()
    }

    fn listening(&self) -> Listening {
        Listening::Activity
    }

    fn reads(&self) -> String {
        format!(
            "activity rows: JSON lines {{\"t\": s, \"x\": [{} numbers]}} or CSV under t,x1,…,x{}",
            self.n, self.n
        )
    }
}
