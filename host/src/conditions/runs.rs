//! Motions that continue one another: a stated motion made as several commands of the
//! same mode, each one straight line, along one line in one direction and without
//! turning the tool, is one motion to the conditions that count motions (a 0.5 m pull
//! made as two of 0.25 m, a lift made as two lifts).

use super::motions::mode_of;
use crate::cell::trace::TraceEntry;
use crate::geometry::{Pose, Vec3};

/// Below this a motion has no direction, metres.
const MIN_TRAVEL_M: f64 = 0.001;
/// How far two motions' directions may differ and still be one line (cosine), and how
/// far a motion may turn the tool and still be a translation, degrees.
const SAME_DIRECTION_COS: f64 = 0.9999;
const NO_TURN_DEG: f64 = 0.5;

/// A run of motions, by their places in the trace, first and last.
#[derive(Clone, Copy, Debug)]
pub struct Run {
    pub first: usize,
    pub last: usize,
}

impl Run {
    pub fn start<'a>(&self, trace: &'a [TraceEntry]) -> &'a Pose {
        &trace[self.first].tool_before
    }

    pub fn end<'a>(&self, trace: &'a [TraceEntry]) -> &'a Pose {
        &trace[self.last].tool_after
    }

    /// The mode of its motions, as task files write it.
    pub fn mode(&self, trace: &[TraceEntry]) -> Option<&'static str> {
        mode_of(&trace[self.first].action)
    }

    /// Whether it is one straight line (one motion that is, or several that continue it).
    pub fn is_one_straight_line(&self, trace: &[TraceEntry]) -> bool {
        trace[self.first].is_one_straight_line()
    }
}

/// The runs of `motions` (places in the trace, in the order they were made).
pub fn runs(trace: &[TraceEntry], motions: &[usize]) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
    for &index in motions {
        match runs.last_mut() {
            Some(run) if continues(&trace[run.last], &trace[index]) => run.last = index,
            _ => runs.push(Run { first: index, last: index }),
        }
    }
    runs
}

/// Whether `next` goes on along `previous`'s line, in the same mode.
fn continues(previous: &TraceEntry, next: &TraceEntry) -> bool {
    let direction = |motion: &TraceEntry| -> Option<Vec3> {
        let travel = motion.tool_after.position().to_vec() - motion.tool_before.position().to_vec();
        let turned = motion.tool_before.rotation_angle_to(&motion.tool_after).to_degrees();
        (motion.is_one_straight_line() && travel.length() >= MIN_TRAVEL_M && turned <= NO_TURN_DEG)
            .then(|| travel.normalize())
    };
    mode_of(&previous.action) == mode_of(&next.action)
        && matches!((direction(previous), direction(next)), (Some(a), Some(b)) if a.dot(b) >= SAME_DIRECTION_COS)
}
