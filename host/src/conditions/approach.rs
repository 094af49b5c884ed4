//! Safe approach and retreat: every grasp and release reached from, and left to, a point
//! straight above it. Judged on where the tool went, not on how the program cut its
//! motion up: a straight `move_to` from the point above, or a run of joint moves (a
//! played-back trajectory) whose every swept configuration keeps the tool on that
//! vertical line, are the same approach to the robot, and to the condition.

use crate::cell::Cell;
use crate::cell::trace::{Effect, TraceEntry};
use crate::geometry::{Pose, Vec3};

use super::{ConditionOutcome, handling_events, summarize, tool_points};
use crate::task::HandlingEvents;

/// What a safe approach keeps to (see `ConditionCheck::SafeApproachRetreat`).
pub(super) struct Rule {
    pub distance_m: f64,
    pub tolerance_m: f64,
    pub at: HandlingEvents,
    pub approach: bool,
    pub retreat: bool,
    pub below: bool,
    pub fitting_m: f64,
    pub up_to_z_m: Option<f64>,
}

/// Which way from a grasp or release the tool is followed.
#[derive(Clone, Copy, PartialEq)]
enum Way {
    /// Back to where the approach began.
    Approach,
    /// On to where the retreat ended.
    Retreat,
}

/// The vertical line a safe approach keeps to: from the grasp or release point up to
/// the point `distance_m` above it, with a tolerance.
struct Tube {
    bottom: Vec3,
    top: Vec3,
    tolerance_m: f64,
    /// Motions within this of the bottom, right before it, are part of the handling
    /// (a fit-in's drawing-out), not of the approach.
    fitting_m: f64,
    /// Whether the line goes on straight up past the top (a climb "up to" a height may
    /// go higher, still vertically).
    open_above: bool,
}

impl Tube {
    fn contains(&self, point: Vec3) -> bool {
        self.off_by(point) <= self.tolerance_m
    }

    /// How far `point` is from the line, metres.
    fn off_by(&self, point: Vec3) -> f64 {
        if self.open_above && point.z >= self.top.z {
            return (point - self.top).truncate().length();
        }
        let axis = self.top - self.bottom;
        let length_squared = axis.length_squared();
        let along =
            if length_squared > 0.0 { ((point - self.bottom).dot(axis) / length_squared).clamp(0.0, 1.0) } else { 0.0 };
        point.distance(self.bottom + axis * along)
    }

    /// Whether a motion stays within the fitting room around the bottom all along.
    fn fitting(&self, cell: &Cell, motion: &TraceEntry) -> bool {
        self.fitting_m > 0.0 && tool_points(cell, motion).all(|point| point.distance(self.bottom) <= self.fitting_m)
    }

    fn at_top(&self, point: Vec3) -> bool {
        if self.open_above && point.z >= self.top.z {
            return self.contains(point);
        }
        point.distance(self.top) <= self.tolerance_m
    }
}

/// How following the tool from a handling event ended.
enum Followed {
    /// It reached the point above along the line.
    Safe,
    /// It did not: `adjacent` is the motion next to the event (the one described),
    /// `fault` the one the verdict points at.
    Off { adjacent: usize, fault: usize },
    /// A motion that began and ended on the line left it between its ends, farthest
    /// at `point`.
    LeftBetween { motion: usize, point: Vec3 },
    /// No motion there at all (nothing before the event, or nothing after it).
    NoMotion,
}

pub(super) fn safe_approach_retreat(cell: &Cell, rule: &Rule) -> ConditionOutcome {
    let trace = cell.trace();
    let distance_m = rule.distance_m;
    let line = match rule.up_to_z_m {
        Some(z) => format!("vertically up to {z} m"),
        None if rule.below => format!("{distance_m} m straight below"),
        None => format!("{distance_m} m straight above"),
    };
    let mut problems = Vec::new();
    let mut unfinished = None;
    let mut first = None;
    let mut events = 0;
    for (index, what, object, at) in handling_events(trace).filter(|(_, what, ..)| rule.at.includes(what)) {
        events += 1;
        let top_z = match rule.up_to_z_m {
            _ if rule.below => at.z - distance_m,
            Some(z) => z.max(at.z + distance_m),
            None => at.z + distance_m,
        };
        let tube = Tube {
            bottom: at.position().to_vec(),
            top: Vec3::new(at.x, at.y, top_z),
            tolerance_m: rule.tolerance_m,
            fitting_m: if what == "release" { rule.fitting_m } else { 0.0 },
            open_above: rule.up_to_z_m.is_some() && !rule.below,
        };
        let approach = if rule.approach { follow(cell, trace, index, Way::Approach, &tube) } else { Followed::Safe };
        match approach {
            Followed::Safe => {}
            Followed::Off { adjacent, fault } => {
                first = first.or(Some(fault));
                problems.push(format!(
                    "the {what} of {object} (action {index}) was approached from {}, not {line}",
                    relative(&trace[adjacent], &trace[adjacent].tool_before, &at)
                ))
            }
            Followed::LeftBetween { motion, point } => {
                first = first.or(Some(motion));
                problems.push(format!(
                    "the {what} of {object} (action {index}) was approached by {}, which strays {:.3} m off the line {line}",
                    how(&trace[motion]),
                    tube.off_by(point)
                ))
            }
            Followed::NoMotion => {
                problems.push(format!("the {what} of {object} (action {index}) had no approach motion"))
            }
        }
        if !rule.retreat {
            continue;
        }
        match follow(cell, trace, index, Way::Retreat, &tube) {
            Followed::Safe => {}
            Followed::Off { adjacent, fault } => {
                first = first.or(Some(fault));
                problems.push(format!(
                    "after the {what} of {object} (action {index}) the tool left to {}, not {line}",
                    relative(&trace[adjacent], &trace[adjacent].tool_after, &at)
                ))
            }
            Followed::LeftBetween { motion, point } => {
                first = first.or(Some(motion));
                problems.push(format!(
                    "after the {what} of {object} (action {index}) the tool left by {}, which strays {:.3} m off the line {line}",
                    how(&trace[motion]),
                    tube.off_by(point)
                ))
            }
            Followed::NoMotion => {
                unfinished = Some(format!("after the {what} of {object} (action {index}) the tool did not move away"))
            }
        }
    }
    // A grasp must end in a release, with its own approach and retreat: a piece still
    // held at the end had its placement, and that placement's retreat, skipped.
    if let Some((index, "grasp", object, _)) = handling_events(trace).last()
        && rule.at.includes("release")
    {
        first = first.or(Some(index));
        problems.push(format!("{object} was grasped (action {index}) and never let go: its place was never left"));
    }
    match (problems.is_empty(), unfinished) {
        _ if events == 0 => ConditionOutcome::vacuous("nothing was grasped or released"),
        (true, None) => ConditionOutcome::met(format!(
            "{events} {}, each {} {line}",
            match rule.at {
                HandlingEvents::Both => "grasps and releases",
                HandlingEvents::Grasps => "grasps",
                HandlingEvents::Places => "releases",
            },
            match (rule.approach, rule.retreat) {
                (true, true) => "approached and left",
                (true, false) => "approached from",
                _ => "left to",
            }
        )),
        (true, Some(unfinished)) => ConditionOutcome::not_reached(unfinished),
        (false, _) => ConditionOutcome::violated(summarize(&problems)).at(first, trace),
    }
}

/// Follows the tool from the handling event at `event` through the motions on `way`,
/// as long as each keeps the tool inside `tube`, until one reaches its top. Actions
/// that move nothing (a query, a refused motion) are passed over; another grasp or
/// release ends the search.
///
/// Where it fails, the verdict points at the motion that ended where the run of
/// motions on the line began (the program's mistake is where it sent the tool first):
/// for an approach whose own motion is off the line, the motion before it; for a
/// retreat, the motion that left the line.
fn follow(cell: &Cell, trace: &[TraceEntry], event: usize, way: Way, tube: &Tube) -> Followed {
    let mut motions = motions_from(trace, event, way).peekable();
    if way == Way::Approach {
        while motions.next_if(|&i| tube.fitting(cell, &trace[i])).is_some() {}
    }
    let Some(adjacent) = motions.next() else {
        return Followed::NoMotion;
    };
    let mut last = adjacent;
    for i in std::iter::once(adjacent).chain(motions.by_ref()) {
        last = i;
        let entry = &trace[i];
        let far_end = match way {
            Way::Approach => entry.tool_before,
            Way::Retreat => entry.tool_after,
        };
        match keeps_to(cell, entry, tube) {
            Kept::Inside => {}
            // Both ends on the line, the way between them off it: the motion itself.
            Kept::LeftBetween(point) => return Followed::LeftBetween { motion: i, point },
            Kept::EndsOff => {
                let fault = match way {
                    Way::Approach if i == adjacent => motions.next().unwrap_or(i),
                    _ => i,
                };
                return Followed::Off { adjacent, fault };
            }
        }
        if tube.at_top(far_end.position().to_vec()) {
            return Followed::Safe;
        }
    }
    // Every motion kept to the line and none reached the top.
    Followed::Off { adjacent, fault: last }
}

/// The motions from `event` on `way`, nearest first, up to the next grasp or release.
fn motions_from(trace: &[TraceEntry], event: usize, way: Way) -> impl Iterator<Item = usize> + '_ {
    let indices: Box<dyn Iterator<Item = usize>> = match way {
        Way::Approach => Box::new((0..event).rev()),
        Way::Retreat => Box::new(event + 1..trace.len()),
    };
    indices
        .take_while(|&i| !matches!(trace[i].effect, Some(Effect::Grasped { .. }) | Some(Effect::Released { .. })))
        .filter(|&i| trace[i].is_motion())
}

/// How a motion kept to the tube.
enum Kept {
    Inside,
    /// It began or ended outside it.
    EndsOff,
    /// Both its ends are inside, the way between them is not: farthest at this point.
    LeftBetween(Vec3),
}

/// Whether `motion` keeps the tool inside `tube` all along: one straight line between
/// two points of the tube stays in it (the tube is convex); any other motion (a joint
/// move, or a Cartesian path of several straight segments, whose corners may lie
/// anywhere) is followed through every configuration the policy swept.
fn keeps_to(cell: &Cell, motion: &TraceEntry, tube: &Tube) -> Kept {
    let ends = [motion.tool_before, motion.tool_after];
    if !ends.iter().all(|pose| tube.contains(pose.position().to_vec())) {
        return Kept::EndsOff;
    }
    if motion.is_one_straight_line() {
        return Kept::Inside;
    }
    let farthest = tool_points(cell, motion)
        .filter(|&point| !tube.contains(point))
        .max_by(|a, b| tube.off_by(*a).total_cmp(&tube.off_by(*b)));
    farthest.map_or(Kept::Inside, Kept::LeftBetween)
}

/// Where a motion started or ended, relative to the point it led to or came from.
fn relative(motion: &TraceEntry, point: &Pose, at: &Pose) -> String {
    let (dx, dy, dz) = (point.x - at.x, point.y - at.y, point.z - at.z);
    format!("{dz:+.3} m vertically and {:.3} m sideways ({})", (dx * dx + dy * dy).sqrt(), how(motion))
}

/// What kind of motion this was, in words.
fn how(motion: &TraceEntry) -> &'static str {
    match motion.effect {
        Some(Effect::Executed { cartesian: true }) => "a Cartesian path",
        _ if motion.is_straight() => "a straight move",
        _ => "a joint move",
    }
}
