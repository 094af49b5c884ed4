//! Targets a structure can be built to: no two overlap, none lies inside a table or an
//! obstacle (or sinks into the floor), and each rests on something when it is laid:
//! the floor, a table or an obstacle's top, or another target's. A task author's slip
//! here makes a task no program can meet.

use super::Finding;
use crate::geometry::{Pose, Transform, Vec3};
use crate::sim::{World, box_bounds, boxes_overlap};
use crate::task::Task;

/// How far a target may sit above, or sink into, what holds it up and still rest on it,
/// metres.
const REST_TOLERANCE_M: f64 = 0.002;

/// One target as a box: its name for messages, its pose and half extents.
struct TargetBox {
    name: String,
    pose: Transform,
    half: Vec3,
}

/// Every problem of the task's targets.
pub(super) fn problems(task: &Task, world: &World) -> Vec<Finding> {
    let boxes: Vec<TargetBox> = task
        .file
        .targets
        .iter()
        .filter_map(|target| {
            let index = task.file.objects.iter().position(|o| o.name == target.object)?;
            Some(TargetBox {
                name: format!("target {} ({})", target.order, target.object),
                pose: Pose::from_array(target.pose).transform(),
                half: world.pieces.get(index)?.half_extents(),
            })
        })
        .collect();
    let mut findings = Vec::new();
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            if boxes_overlap(&a.pose, a.half, &b.pose, b.half) {
                findings.push(Finding { subject: format!("{} and {}", a.name, b.name), problem: "overlap".into() });
            }
        }
        if let Some(fixture) = world.fixtures.iter().find(|f| boxes_overlap(&a.pose, a.half, &f.pose, f.half_extents)) {
            findings.push(Finding { subject: a.name.clone(), problem: format!("lies inside {}", fixture.name) });
        } else if !rests(a, &boxes, world) {
            let (low, _) = box_bounds(&a.pose, a.half);
            findings.push(Finding {
                subject: a.name.clone(),
                problem: format!(
                    "floats: nothing holds it up (its underside at {:.3} m rests on no floor, table, obstacle or other target)",
                    low.z
                ),
            });
        }
    }
    findings
}

/// Whether something's top lies at the target's underside, under its footprint: the
/// floor, a fixture or another target.
fn rests(target: &TargetBox, all: &[TargetBox], world: &World) -> bool {
    let (low, high) = box_bounds(&target.pose, target.half);
    let under = |(bottom, top): (Vec3, Vec3)| {
        (top.z - low.z).abs() <= REST_TOLERANCE_M
            && bottom.x < high.x
            && top.x > low.x
            && bottom.y < high.y
            && top.y > low.y
    };
    let fixtures = world.fixtures.iter().map(|f| box_bounds(&f.pose, f.half_extents));
    let others = all.iter().filter(|other| !std::ptr::eq(*other, target)).map(|o| box_bounds(&o.pose, o.half));
    fixtures.chain(others).any(under)
}
