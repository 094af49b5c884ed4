//! Where the base stands to handle pieces: each grasp, and each release, made with the
//! mobile base parked at one of the task's floor areas whose name the task gives (by
//! its start: "storage_station" names storage_station_1 to _9 alike).

use super::{ConditionOutcome, handling_events, over_events};
use crate::cell::Cell;

/// How far from an area's centre the base may stand and still be at it, metres.
const AT_AREA_M: f64 = 0.05;

/// Every grasp from an area named `grasps_at…`, every release from one named `places_at…`.
pub(super) fn handled_from_areas(cell: &Cell, grasps_at: &str, places_at: &str) -> ConditionOutcome {
    let trace = cell.trace();
    let (mut seen, mut problems, mut first) = (0, Vec::new(), None);
    for (index, what, object, _) in handling_events(trace) {
        seen += 1;
        let prefix = if what == "grasp" { grasps_at } else { places_at };
        let base = trace[index].robot_after.config.base;
        let at_one = cell.world.areas.iter().any(|area| {
            area.name.starts_with(prefix) && (area.center.x - base.x).hypot(area.center.y - base.y) <= AT_AREA_M
        });
        if !at_one {
            first = first.or(Some(index));
            problems.push(format!(
                "the {what} of {object} (action {index}) was made with the base at [{:.3}, {:.3}], at no {prefix} area",
                base.x, base.y
            ));
        }
    }
    let met = format!("{seen} grasps and releases, each from its station");
    over_events(seen, "nothing was handled", met, &problems, first, trace)
}
