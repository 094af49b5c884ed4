//! Where the base stands to handle pieces: each grasp, and each release, made with the
//! mobile base's centre inside one of the task's floor areas whose name the task gives
//! (by its start: "storage_station" names storage_station_1 to _9 alike).

use super::{ConditionOutcome, handling_events, over_events};
use crate::cell::Cell;
use crate::task::TaskFile;

/// Every grasp from an area named `grasps_at…`, every release from one named `places_at…`.
pub(super) fn handled_from_areas(task: &TaskFile, cell: &Cell, grasps_at: &str, places_at: &str) -> ConditionOutcome {
    let trace = cell.trace();
    let (mut seen, mut problems, mut first) = (0, Vec::new(), None);
    for (index, what, object, _) in handling_events(trace) {
        seen += 1;
        let prefix = if what == "grasp" { grasps_at } else { places_at };
        let base = trace[index].robot_after.config.base;
        let at_one = task.areas.iter().any(|area| {
            let [x, y, _] = area.center;
            let [width, depth] = area.size;
            area.name.starts_with(prefix) && (base.x - x).abs() <= width / 2.0 && (base.y - y).abs() <= depth / 2.0
        });
        if !at_one {
            first = first.or(Some(index));
            problems.push(format!(
                "the {what} of {object} (action {index}) was made with the base at [{:.3}, {:.3}], inside no {prefix} area",
                base.x, base.y
            ));
        }
    }
    let met = format!("{seen} grasps and releases, each from its station");
    over_events(seen, "nothing was handled", met, &problems, first, trace)
}
